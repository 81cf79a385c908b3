// A sweep of the optimiser over a grid of (V, D): parallel over pieces of its chains in speed,
// resumable from a JSON Lines file in which every finished cell is written at once.
#ifndef GAITOPT_MAP_SWEEP_H_
#define GAITOPT_MAP_SWEEP_H_

#include <chrono>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt {

// What to sweep. Each step length is a chain solved in increasing speed, every cell also started
// from its slower neighbour's solution (scaled to the new speed). A chain may be cut into pieces of
// piece_length speeds, each piece's first cell started without a neighbour, so that more threads or
// ranks than step lengths share the work. A cell depends only on its predecessors in its piece, so
// the sweep depends on piece_length but never on the number of threads or ranks, nor on the order
// in which pieces are solved.
struct SweepSpec {
  std::vector<double> speeds;
  std::vector<double> steps;
  GaitProblem base;        // bounds; speed, step and N are set per cell
  SolveOptions solve;      // grids and starts of each cell
  int piece_length = 0;    // speeds per piece; 0: each chain is one piece
  int jobs = 1;            // worker threads
  std::string cells_path;  // JSON Lines file: read to resume, appended as cells finish
};

// The cells [first, end) in speed of one step length's chain, solved in order by one thread.
struct SweepPiece {
  int chain = 0;  // index into steps
  int first = 0, end = 0;
};

// One finished cell.
struct SweepCell {
  int chain = 0;        // index into steps
  int speed_index = 0;  // index into speeds
  double speed = 0, step = 0;
  GaitLabel gait = GaitLabel::kOther;
  SolveStatus status = SolveStatus::kFailed;
  double cost = 0;  // exact C at the finest N (meaningful only when converged)
  std::optional<double> cost_extrapolated;
  std::optional<double> cost_extrapolated_quadratic;
  std::optional<double> observed_order;
  // The answer (OptimizeResult::answer, docs/optimizing.md, "The answer and its error"): its
  // value, which fit or grid gave it, and its estimated error (empty where it has none).
  double answer = 0;
  std::string answer_source;
  std::optional<double> answer_error;
  std::vector<int> knots;  // the grids solved: the sweep's, and any added by refinement
  std::vector<std::optional<double>> grid_costs;  // exact C of the best converged solve per grid
  double max_violation = 0;
  int iterations = 0;        // objective evaluations, all solves of the cell
  double seconds = 0;        // wall-clock seconds of the cell's solves
  double core_seconds = 0;   // CPU seconds of the thread that solved the cell (the sweep's solves are
                             // single-threaded, so this is the cell's cost on one core)
  std::string error;         // why the solver threw, for a failed cell; empty otherwise
  Eigen::VectorXd decision;  // finest-grid z
  std::vector<MassState> segment_starts;  // its segment starts, if it was judged with them
};

struct SweepProgress {
  int done = 0, total = 0, failed = 0;  // failed: not converged
  int resumed = 0;                      // cells read back from cells_path
  double seconds = 0;                   // since this run started
};

// One cell: the optimiser at (speeds[speed_index], steps[chain]) with the cell's own seed and, if
// given, `neighbour` (its piece's last converged cell before it) scaled to its speed as an extra
// start. It depends on nothing else, so a cell is the same whichever thread or process solves it.
// A solver that throws gives a failed cell whose `error` says why; the sweep goes on. Throws
// Interrupted where spec.solve.stop was set.
SweepCell SolveCell(const SweepSpec& spec, int chain, int speed_index,
                    const std::optional<SweepCell>& neighbour);

// The sweep's pieces in the order they are handed out: the slowest speeds' pieces of every chain
// first, then the next speeds' (whole chains: chain by chain).
std::vector<SweepPiece> SweepPieces(const SweepSpec& spec);

// Solves the cells of `piece` that are not in `finished` (keyed by speed index), in increasing
// speed, each from the piece's last converged cell before it; `on_cell` gets each new cell as it
// finishes.
void SolvePiece(const SweepSpec& spec, const SweepPiece& piece, const std::map<int, SweepCell>& finished,
                const std::function<void(const SweepCell&)>& on_cell);

// A line of the cells file: one finished cell, with round-trip precision, and back. And the cells
// a file of `spec` holds (a last line cut short by a kill is dropped and cut from the file); throws
// std::runtime_error for a file whose first line (every option a cell depends on) is not spec's,
// or one damaged elsewhere.
nlohmann::json SweepCellJson(const SweepCell& cell);
SweepCell SweepCellFromJson(const nlohmann::json& json);
std::map<std::pair<int, int>, SweepCell> ReadSweepCells(const SweepSpec& spec);

// The first line of a cells file: everything a cell's result depends on (the grid, the solver's
// options, the bounds, the slope, the piece length), so that a file written under other options is
// never resumed.
nlohmann::json SweepHeader(const SweepSpec& spec);

// The keys in which two headers differ, each "NAME: X there, Y here" joined by "; ", NAME the
// key as `name` gives it (the caller's flag; the key itself where `name` is null).
std::string SweepHeaderDifferences(const nlohmann::json& found, const nlohmann::json& expected,
                                   const std::function<std::string(const std::string&)>& name);

// A sweep's record, on disk and in memory: its cells file read back (a resume) and open for
// appending, the finished cells and the progress. The threaded and the MPI sweeps keep one each.
// Not thread-safe: its owner serialises the calls. Keeps a reference to its spec.
class SweepLedger {
 public:
  // Reads spec.cells_path as ReadSweepCells does and opens it for appending, with the header
  // first in a new file; the clock of the progress starts here. Throws std::runtime_error as
  // ReadSweepCells, or where the file cannot be written; std::invalid_argument for a spec with no
  // cells or a negative piece length.
  explicit SweepLedger(const SweepSpec& spec);
  // The pieces with a cell still to solve, in SweepPieces' order.
  std::vector<SweepPiece> PendingPieces() const;
  // The finished cells of `piece`, keyed by speed index.
  std::map<int, SweepCell> Finished(const SweepPiece& piece) const;
  // Records a new cell: appends `line` (its SweepCellJson text) to the file, flushed at once.
  // Returns the progress after it.
  const SweepProgress& Add(const SweepCell& cell, const std::string& line);
  const SweepProgress& progress() const { return progress_; }
  // Starts the progress's clock again: for a sweep whose first piece is handed out after another
  // sweep's (SweepSchedule), so that its pace, and the ETA from it, are its own.
  void RestartClock() { start_ = std::chrono::steady_clock::now(); }
  // Every cell, ordered by chain then speed; the ledger is empty afterwards.
  std::vector<SweepCell> TakeCells();

 private:
  const SweepSpec& spec_;
  std::map<std::pair<int, int>, SweepCell> done_;
  std::ofstream out_;
  SweepProgress progress_;
  std::chrono::steady_clock::time_point start_;
};

// Runs (or resumes) the sweep; returns every cell, ordered by chain then speed. `progress` is
// called after each cell, from worker threads but never concurrently. Throws std::runtime_error
// if cells_path holds a sweep of other options or is damaged other than in its last line, and
// Interrupted where spec.solve.stop was set: the cells finished by then are in cells_path, so the
// sweep resumes from there.
std::vector<SweepCell> RunSweep(const SweepSpec& spec,
                                const std::function<void(const SweepProgress&)>& progress);

}  // namespace gaitopt

#endif  // GAITOPT_MAP_SWEEP_H_
