// The schedule of several sweeps solved together by workers that are not the caller's threads (MPI
// ranks, worker processes): one ledger per sweep, the pieces still to solve in one list, and the
// messages that carry a piece out and its cells back. Shared by map/mpi/ and map/process_sweep.
// Thread safety: SweepSchedule's members may be called from any thread (one lock); SolveWork is a
// pure function of its arguments.
#ifndef GAITOPT_MAP_SCHEDULE_H_
#define GAITOPT_MAP_SCHEDULE_H_

#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "map/sweep.h"

namespace gaitopt {

// What each worker solved in a sweep: cells, and the CPU seconds those cells' solves took.
struct WorkerLoad {
  int worker = 0;  // the MPI rank or the worker process's index
  int cells = 0;
  double core_seconds = 0;
};

// The work messages, all JSON: a piece goes out as {"sweep": s, "piece": [chain, first, end],
// "finished": [cells]} (the cells a previous run finished, as cells-file lines), or {"done": true}
// where nothing is left; each cell comes back as the caller frames it, from SweepCellJson.
class SweepSchedule {
 public:
  using Progress = std::vector<std::function<void(const SweepProgress&)>>;

  // A ledger per sweep (each cells file read back and opened for appending, SweepLedger) and the
  // pending pieces of all sweeps, the slowest speeds first across them, so that the second sweep
  // (Fig. 4's curves) fills the first one's tail. Keeps references to sweeps and progress.
  SweepSchedule(const std::vector<SweepSpec>& sweeps, int workers, const Progress& progress);

  // The next piece as its message, or {"done": true}.
  nlohmann::json NextWork();
  // Records a cell of sweep s, as its cells-file line, solved by `worker`; calls progress[s].
  void AddCell(size_t s, const nlohmann::json& line, int worker);
  // Keeps the first of the workers' errors.
  void Fail(std::exception_ptr error);
  std::exception_ptr error() const;

  const std::vector<std::vector<WorkerLoad>>& loads() const { return loads_; }
  // Every sweep's cells, each ordered as RunSweep's; the ledgers are empty afterwards.
  std::vector<std::vector<SweepCell>> TakeCells();

 private:
  struct Work {
    size_t sweep;
    SweepPiece piece;
  };
  mutable std::mutex mutex_;
  const Progress& progress_;
  std::deque<SweepLedger> ledgers_;
  std::vector<std::vector<WorkerLoad>> loads_;
  std::deque<Work> pending_;
  std::vector<char> started_;  // per sweep: a piece of it handed out (its clock restarted then)
  std::exception_ptr error_;
};

// Solves the piece a NextWork message describes, passing each new cell to `on_cell`.
void SolveWork(const std::vector<SweepSpec>& sweeps, const nlohmann::json& work,
               const std::function<void(const SweepCell&)>& on_cell);

}  // namespace gaitopt

#endif  // GAITOPT_MAP_SCHEDULE_H_
