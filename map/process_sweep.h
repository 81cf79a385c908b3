// The sweep on worker processes: the map's pieces solved by forked copies of this process, one
// piece at a time each, while this process schedules and writes. IPOPT's linear solver (MUMPS) is
// not thread-safe, so IPOPT solves on threads take turns under one lock; processes share nothing
// and use every core. The cells are exactly those of the threaded sweep (map/sweep.h).
// Thread safety: call from a process with one thread (CanForkWorkers).
#ifndef GAITOPT_MAP_PROCESS_SWEEP_H_
#define GAITOPT_MAP_PROCESS_SWEEP_H_

#include <functional>
#include <vector>

#include "map/schedule.h"
#include "map/sweep.h"

namespace gaitopt {

// Whether this process may fork workers: it runs one thread. (A fork copies only the calling
// thread, and a lock another thread held, such as malloc's, would stay locked in the child.)
bool CanForkWorkers();

// RunSweep for several sweeps at once (the map and Fig. 4's curves) on `processes` forked workers:
// this process reads and appends each sweep's cells_path (resuming whatever wrote it), hands out
// the pieces of all sweeps in one list, slowest speeds first, one at a time as workers finish
// theirs, calls progress[s] as sweep s's cells arrive, and returns every sweep's cells, ordered as
// RunSweep's, and in `load` (if not null) each worker's load per sweep. A worker ends with this
// process (PR_SET_PDEATHSIG). Throws Interrupted where sweeps[0].solve.stop was set (the workers
// are stopped; the finished cells are on file) and std::runtime_error where a worker failed or
// died, after the other workers have finished their pieces.
std::vector<std::vector<SweepCell>> RunSweepsOnProcesses(
    const std::vector<SweepSpec>& sweeps,
    const std::vector<std::function<void(const SweepProgress&)>>& progress, int processes,
    std::vector<std::vector<WorkerLoad>>* load);

}  // namespace gaitopt

#endif  // GAITOPT_MAP_PROCESS_SWEEP_H_
