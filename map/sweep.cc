#include "map/sweep.h"

#include <time.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <thread>

#include "optimize/optimize.h"
#include "util/parallel.h"

namespace gaitopt {
namespace {

using nlohmann::json;

json OptionalJson(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}
std::optional<double> OptionalFrom(const json& j) {
  return j.is_null() ? std::nullopt : std::optional<double>(j.get<double>());
}

}  // namespace

json SweepHeader(const SweepSpec& s) {
  json header = {{"sweep", "gaitopt.sweep/1"},
                 {"speeds", s.speeds},
                 {"steps", s.steps},
                 {"knots", s.solve.intervals},
                 {"starts", s.solve.starts},
                 {"seed", s.solve.seed},
                 {"starts_on_every_grid", s.solve.starts_on_every_grid},
                 {"refine_tol", s.solve.refine_tol},
                 {"max_intervals", s.solve.max_intervals},
                 {"force_max", s.base.force_max},
                 {"force_min", s.base.force_min},
                 {"min_stance", s.base.min_stance},
                 {"smoothing", s.base.smoothing},
                 {"smoothing_speed", s.base.smoothing_speed},
                 {"end_refinement", s.base.end_refinement}};
  // Only where chains are cut: files written before pieces resume.
  if (s.piece_length > 0) header["piece_length"] = s.piece_length;
  // Only off level ground: files written before slopes resume.
  if (s.base.slope != 0) header["slope"] = s.base.slope;
  // Only with a series tendon: files of the rigid leg (all before the tendon) resume.
  if (!s.base.rigid_tendon()) header["tendon_stiffness"] = s.base.tendon_stiffness;
  // Only where it is not the paper's SLSQP: files written before the second solver resume.
  if (s.solve.solver) {
    header["solver"] = s.solve.solver->name;
    for (const auto& [name, value] : s.solve.solver->user_options) header["solver_options"][name] = value;
  }
  return header;
}

std::string SweepHeaderDifferences(const json& found, const json& expected,
                                   const std::function<std::string(const std::string&)>& name) {
  std::set<std::string> keys;
  for (const auto& item : found.items()) keys.insert(item.key());
  for (const auto& item : expected.items()) keys.insert(item.key());
  const auto shown = [](const json& v) { return v.is_null() ? std::string("unset") : v.dump(); };
  std::string out;
  for (const std::string& key : keys) {
    const json there = found.value(key, json()), here = expected.value(key, json());
    if (there == here) continue;
    out += (out.empty() ? "" : "; ") + (name ? name(key) : key) + ": " + shown(there) + " there, " +
           shown(here) + " here";
  }
  return out;
}

namespace {

json StatesJson(const std::vector<MassState>& states) {
  json out = json::array();
  for (const MassState& s : states) out.push_back({s.x, s.y, s.xdot, s.ydot});
  return out;
}

json GridCostsJson(const std::vector<std::optional<double>>& costs) {
  json out = json::array();
  for (const std::optional<double>& c : costs) out.push_back(OptionalJson(c));
  return out;
}

json CellJson(const SweepCell& c) {
  json j = {{"chain", c.chain},
            {"speed_index", c.speed_index},
            {"speed", c.speed},
            {"step", c.step},
            {"gait", GaitLabelName(c.gait)},
            {"status", SolveStatusName(c.status)},
            {"cost", c.cost},
            {"cost_extrapolated", OptionalJson(c.cost_extrapolated)},
            {"cost_extrapolated_quadratic", OptionalJson(c.cost_extrapolated_quadratic)},
            {"observed_order", OptionalJson(c.observed_order)},
            {"answer", c.answer},
            {"answer_source", c.answer_source},
            {"answer_error", OptionalJson(c.answer_error)},
            {"knots", c.knots},
            {"grid_costs", GridCostsJson(c.grid_costs)},
            {"max_violation", c.max_violation},
            {"iterations", c.iterations},
            {"seconds", c.seconds},
            {"core_seconds", c.core_seconds},
            {"decision", std::vector<double>(c.decision.data(), c.decision.data() + c.decision.size())},
            {"segment_starts", StatesJson(c.segment_starts)}};
  if (!c.error.empty()) j["error"] = c.error;
  return j;
}

SweepCell CellFrom(const json& j) {
  SweepCell c;
  c.chain = j.at("chain").get<int>();
  c.speed_index = j.at("speed_index").get<int>();
  c.speed = j.at("speed").get<double>();
  c.step = j.at("step").get<double>();
  c.gait = ParseGaitLabel(j.at("gait").get<std::string>()).value_or(GaitLabel::kOther);
  c.status = ParseSolveStatus(j.at("status").get<std::string>()).value_or(SolveStatus::kFailed);
  c.cost = j.at("cost").get<double>();
  c.cost_extrapolated = OptionalFrom(j.at("cost_extrapolated"));
  c.cost_extrapolated_quadratic = OptionalFrom(j.at("cost_extrapolated_quadratic"));
  c.observed_order = OptionalFrom(j.value("observed_order", json()));
  // Files of before the answer: the rule of AnswerCost, with no error.
  c.answer = j.value("answer", AnswerCost(c.cost, c.cost_extrapolated, c.cost_extrapolated_quadratic).value);
  c.answer_source = j.value("answer_source", "");
  c.answer_error = OptionalFrom(j.value("answer_error", json()));
  c.knots = j.at("knots").get<std::vector<int>>();
  for (const json& g : j.at("grid_costs")) c.grid_costs.push_back(OptionalFrom(g));
  c.max_violation = j.at("max_violation").get<double>();
  c.iterations = j.at("iterations").get<int>();
  c.seconds = j.at("seconds").get<double>();
  c.core_seconds = j.value("core_seconds", c.seconds);  // files of before it: one thread per cell
  c.error = j.value("error", "");
  const std::vector<double> z = j.at("decision").get<std::vector<double>>();
  c.decision = Eigen::Map<const Eigen::VectorXd>(z.data(), z.size());
  for (const json& s : j.value("segment_starts", json::array())) {
    const std::vector<double> u = s.get<std::vector<double>>();
    if (u.size() != 4) throw json::other_error::create(501, "segment start is not (x, y, xdot, ydot)", &s);
    c.segment_starts.push_back({u[0], u[1], u[2], u[3]});
  }
  return c;
}

// Reads the finished cells of a previous run. A last line cut short by a kill is dropped (and cut
// from the file, so that appending starts on a fresh line); damage anywhere else is an error.
std::map<std::pair<int, int>, SweepCell> ReadCells(const SweepSpec& spec) {
  std::map<std::pair<int, int>, SweepCell> cells;
  std::ifstream in(spec.cells_path);
  if (!in) return cells;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  in.close();
  if (lines.empty()) return cells;
  const auto fail = [&](const std::string& what) { throw std::runtime_error(spec.cells_path + ": " + what); };
  json header;
  try {
    header = json::parse(lines[0]);
  } catch (const json::exception&) {
    fail("first line is not a sweep header");
  }
  if (const json expected = SweepHeader(spec); header != expected)
    fail("holds a sweep of other options (" + SweepHeaderDifferences(header, expected, nullptr) + ")");
  std::uintmax_t good_bytes = lines[0].size() + 1;
  for (size_t i = 1; i < lines.size(); ++i) {
    try {
      const SweepCell c = CellFrom(json::parse(lines[i]));
      if (c.chain < 0 || c.chain >= static_cast<int>(spec.steps.size()) || c.speed_index < 0 ||
          c.speed_index >= static_cast<int>(spec.speeds.size())) {
        fail("line " + std::to_string(i + 1) + " names a cell outside the grid");
      }
      cells.emplace(std::make_pair(c.chain, c.speed_index), c);
      good_bytes += lines[i].size() + 1;
    } catch (const json::exception&) {
      if (i + 1 != lines.size()) fail("line " + std::to_string(i + 1) + " is damaged");
      std::filesystem::resize_file(spec.cells_path, good_bytes);
    }
  }
  return cells;
}

// A neighbour's solved gait (at the speed of `neighbour`) as a start at speed `to`: the stance keeps its
// share of the period and the velocities scale with the speed (exact for the kinematics of a time-scaled
// copy; gravity makes it only a guess).
StartPoint ScaleToSpeed(const GaitProblem& neighbour, const SweepCell& cell, double to) {
  const Eigen::VectorXd& z = cell.decision;
  StartPoint start = SolvedStart(neighbour, z, cell.segment_starts);
  const double ratio = to / neighbour.speed;
  const int n = static_cast<int>(z.size()) - 6;
  start.z[DecisionLayout::stance_time(n)] /= ratio;
  start.z[DecisionLayout::kXdot0] *= ratio;
  start.z[DecisionLayout::kYdot0] *= ratio;
  for (MassState& s : start.knot_states) s.xdot *= ratio, s.ydot *= ratio;
  return start;
}

// CPU seconds of the calling thread so far.
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

}  // namespace

SweepCell SolveCell(const SweepSpec& spec, int chain, int speed_index,
                    const std::optional<SweepCell>& neighbour) {
  GaitProblem p = spec.base;
  p.speed = spec.speeds[speed_index];
  p.step_length = spec.steps[chain];
  SolveOptions o = spec.solve;
  // Cell seeds differ, and depend only on the cell.
  o.seed = spec.solve.seed * 1000003u + static_cast<std::uint64_t>(chain) * 1009u + speed_index;
  if (neighbour) {
    GaitProblem neighbour_problem = p;
    neighbour_problem.speed = neighbour->speed;
    neighbour_problem.intervals = static_cast<int>(neighbour->decision.size()) - 6;
    o.extra_starts.push_back(ScaleToSpeed(neighbour_problem, *neighbour, p.speed));
  }
  SweepCell cell;
  cell.chain = chain;
  cell.speed_index = speed_index;
  cell.speed = p.speed;
  cell.step = p.step_length;
  const double cpu0 = ThreadSeconds();
  OptimizeResult r;
  try {
    r = Optimize(p, o);
  } catch (const Interrupted&) {
    throw;  // abandoned, not failed: no cell
  } catch (const std::exception& e) {
    cell.status = SolveStatus::kFailed;
    cell.error = e.what();
    cell.core_seconds = ThreadSeconds() - cpu0;
    return cell;
  }
  cell.core_seconds = ThreadSeconds() - cpu0;
  cell.gait = r.features.label;
  cell.status = r.status;
  cell.cost = r.trajectory.cost;
  cell.cost_extrapolated = r.cost_extrapolated;
  cell.cost_extrapolated_quadratic = r.cost_extrapolated_quadratic;
  cell.observed_order = r.observed_order;
  if (r.answer) {
    cell.answer = r.answer->value;
    cell.answer_source = r.answer->source;
    cell.answer_error = r.answer->estimated_error;
  }
  cell.knots = r.options.intervals;
  for (const int best : r.best_per_grid)
    cell.grid_costs.push_back(best >= 0 ? std::optional<double>(r.solves[best].cost) : std::nullopt);
  cell.max_violation = r.max_violation;
  for (const SolveRecord& s : r.solves) cell.iterations += s.evaluations;
  cell.seconds = r.seconds;
  cell.decision = r.z;
  cell.segment_starts = r.segment_starts;
  return cell;
}

std::vector<SweepPiece> SweepPieces(const SweepSpec& spec) {
  const int speeds = static_cast<int>(spec.speeds.size());
  const int length = spec.piece_length > 0 ? spec.piece_length : speeds;
  // Slowest speeds first: their cells cost the most (long periods, an unstable stance, refinement;
  // ~8 times the mean on the 96 x 96 map, docs/gait-map.md), so the cheap ones fill the end of the
  // schedule. The order changes no cell: pieces are independent.
  std::vector<SweepPiece> pieces;
  for (int first = 0; first < speeds; first += length)
    for (int chain = 0; chain < static_cast<int>(spec.steps.size()); ++chain)
      pieces.push_back({chain, first, std::min(first + length, speeds)});
  return pieces;
}

void SolvePiece(const SweepSpec& spec, const SweepPiece& piece, const std::map<int, SweepCell>& finished,
                const std::function<void(const SweepCell&)>& on_cell) {
  std::optional<SweepCell> neighbour;  // the piece's last converged cell so far
  for (int i = piece.first; i < piece.end; ++i) {
    const auto it = finished.find(i);
    SweepCell cell = it != finished.end() ? it->second : SolveCell(spec, piece.chain, i, neighbour);
    if (it == finished.end()) on_cell(cell);
    if (cell.status == SolveStatus::kConverged) neighbour = std::move(cell);
  }
}

nlohmann::json SweepCellJson(const SweepCell& cell) {
  return CellJson(cell);
}
SweepCell SweepCellFromJson(const nlohmann::json& json) {
  return CellFrom(json);
}
std::map<std::pair<int, int>, SweepCell> ReadSweepCells(const SweepSpec& spec) {
  return ReadCells(spec);
}

SweepLedger::SweepLedger(const SweepSpec& spec) : spec_(spec), start_(std::chrono::steady_clock::now()) {
  if (spec.speeds.empty() || spec.steps.empty()) throw std::invalid_argument("sweep: no cells");
  if (spec.piece_length < 0) throw std::invalid_argument("sweep: piece_length < 0");
  done_ = ReadCells(spec);
  out_.open(spec.cells_path, std::ios::app);
  if (!out_) throw std::runtime_error(spec.cells_path + ": cannot write");
  if (std::filesystem::file_size(spec.cells_path) == 0)
    out_ << SweepHeader(spec).dump() << "\n" << std::flush;
  progress_.total = static_cast<int>(spec.steps.size() * spec.speeds.size());
  progress_.done = progress_.resumed = static_cast<int>(done_.size());
  for (const auto& [key, c] : done_) progress_.failed += c.status != SolveStatus::kConverged;
}

std::vector<SweepPiece> SweepLedger::PendingPieces() const {
  std::vector<SweepPiece> pending;
  for (const SweepPiece& piece : SweepPieces(spec_))
    if (static_cast<int>(Finished(piece).size()) < piece.end - piece.first) pending.push_back(piece);
  return pending;
}

std::map<int, SweepCell> SweepLedger::Finished(const SweepPiece& piece) const {
  std::map<int, SweepCell> finished;
  for (auto it = done_.lower_bound({piece.chain, piece.first});
       it != done_.end() && it->first.first == piece.chain && it->first.second < piece.end; ++it)
    finished.emplace(it->first.second, it->second);
  return finished;
}

const SweepProgress& SweepLedger::Add(const SweepCell& cell, const std::string& line) {
  out_ << line << "\n" << std::flush;
  if (!out_) throw std::runtime_error(spec_.cells_path + ": write failed");
  done_.emplace(std::make_pair(cell.chain, cell.speed_index), cell);
  ++progress_.done;
  progress_.failed += cell.status != SolveStatus::kConverged;
  progress_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return progress_;
}

std::vector<SweepCell> SweepLedger::TakeCells() {
  std::vector<SweepCell> cells;
  for (auto& [key, c] : done_) cells.push_back(std::move(c));
  done_.clear();
  return cells;
}

std::vector<SweepCell> RunSweep(const SweepSpec& spec,
                                const std::function<void(const SweepProgress&)>& progress) {
  SweepLedger ledger(spec);
  const std::vector<SweepPiece> pieces = ledger.PendingPieces();
  const int piece_count = static_cast<int>(pieces.size());
  // The ledger (the cells file and the progress) is shared: every access under one lock.
  std::mutex mutex;
  ParallelFor(piece_count, std::max(1, spec.jobs), [&](int k) {
    std::map<int, SweepCell> finished;
    {
      const std::lock_guard<std::mutex> lock(mutex);
      finished = ledger.Finished(pieces[k]);
    }
    SolvePiece(spec, pieces[k], finished, [&](const SweepCell& cell) {
      const std::string line = CellJson(cell).dump();
      const std::lock_guard<std::mutex> lock(mutex);
      const SweepProgress& state = ledger.Add(cell, line);
      if (progress) progress(state);
    });
  });
  return ledger.TakeCells();
}

}  // namespace gaitopt
