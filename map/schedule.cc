#include "map/schedule.h"

#include <algorithm>
#include <map>
#include <string>

namespace gaitopt {

using nlohmann::json;

SweepSchedule::SweepSchedule(const std::vector<SweepSpec>& sweeps, int workers, const Progress& progress)
    : progress_(progress), loads_(sweeps.size(), std::vector<WorkerLoad>(workers)) {
  std::vector<Work> todo;
  for (size_t s = 0; s < sweeps.size(); ++s) {
    ledgers_.emplace_back(sweeps[s]);
    for (const SweepPiece& piece : ledgers_[s].PendingPieces()) todo.push_back({s, piece});
    for (int w = 0; w < workers; ++w) loads_[s][w].worker = w;
  }
  // Slowest speeds first across the sweeps too (SweepPieces orders each one so); stable, so within
  // a speed the sweeps keep their order.
  std::stable_sort(todo.begin(), todo.end(),
                   [](const Work& a, const Work& b) { return a.piece.first < b.piece.first; });
  pending_.assign(todo.begin(), todo.end());
  started_.assign(sweeps.size(), 0);
}

json SweepSchedule::NextWork() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (pending_.empty()) return {{"done", true}};
  const Work work = pending_.front();
  pending_.pop_front();
  if (!started_[work.sweep]) ledgers_[work.sweep].RestartClock();
  started_[work.sweep] = 1;
  const SweepPiece& piece = work.piece;
  json finished = json::array();
  for (const auto& [index, cell] : ledgers_[work.sweep].Finished(piece))
    finished.push_back(SweepCellJson(cell));
  return {{"sweep", work.sweep}, {"piece", {piece.chain, piece.first, piece.end}}, {"finished", finished}};
}

void SweepSchedule::AddCell(size_t s, const json& line, int worker) {
  const SweepCell cell = SweepCellFromJson(line);
  const std::string text = line.dump();
  const std::lock_guard<std::mutex> lock(mutex_);
  const SweepProgress& state = ledgers_.at(s).Add(cell, text);
  ++loads_[s][worker].cells;
  loads_[s][worker].core_seconds += cell.core_seconds;
  if (s < progress_.size() && progress_[s]) progress_[s](state);
}

void SweepSchedule::Fail(std::exception_ptr error) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!error_) error_ = error;
}

std::exception_ptr SweepSchedule::error() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::vector<std::vector<SweepCell>> SweepSchedule::TakeCells() {
  std::vector<std::vector<SweepCell>> cells;
  for (SweepLedger& ledger : ledgers_) cells.push_back(ledger.TakeCells());
  return cells;
}

void SolveWork(const std::vector<SweepSpec>& sweeps, const json& work,
               const std::function<void(const SweepCell&)>& on_cell) {
  const SweepPiece piece{work["piece"][0].get<int>(), work["piece"][1].get<int>(),
                         work["piece"][2].get<int>()};
  std::map<int, SweepCell> finished;
  for (const json& c : work["finished"]) {
    SweepCell cell = SweepCellFromJson(c);
    finished.emplace(cell.speed_index, std::move(cell));
  }
  SolvePiece(sweeps.at(work["sweep"].get<size_t>()), piece, finished, on_cell);
}

}  // namespace gaitopt
