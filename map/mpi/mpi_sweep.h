// gaitopt map across processes under MPI (Open MPI): one rank schedules, every rank
// solves, and the cells are exactly those of the threaded sweep (map/sweep.h).
#ifndef GAITOPT_MAP_MPI_MPI_SWEEP_H_
#define GAITOPT_MAP_MPI_MPI_SWEEP_H_

#include <functional>
#include <string>
#include <vector>

#include "map/schedule.h"
#include "map/sweep.h"

namespace gaitopt::mpi {

// True when this process was started by mpirun (Open MPI) or srun (PMI/PMIx): only then is MPI
// initialised, so that a plain `gaitopt map` works exactly as without MPI.
bool LaunchedByMpi();

// MPI for the life of the process, with MPI_THREAD_MULTIPLE (every solving thread talks to the
// scheduling rank itself). Throws std::runtime_error if MPI cannot give that.
class Session {
 public:
  Session(int* argc, char*** argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ends every process of the job with `status` (after an error on one rank, so none waits).
  [[noreturn]] static void Abort(int status);

 private:
  int rank_ = 0, size_ = 1;
};

// This process's rank and the job's size; 0 and 1 where MPI was not initialised (no Session).
int Rank();
int Size();

// RunSweep over all ranks of MPI_COMM_WORLD for several sweeps at once (the map and Fig. 4's
// curves), spec.jobs solving threads on each rank (the first sweep's). Rank 0 reads and appends
// each sweep's cells_path (resuming whatever K wrote it), hands out the pieces of all sweeps, in
// one list slowest speeds first (SweepPieces), one at a time as threads ask for them (fast and
// slow pieces balance, and the second sweep fills the first one's tail), calls progress[s] as
// sweep s's cells arrive, and returns every sweep's cells, ordered as RunSweep's, and each rank's
// load per sweep (WorkerLoad::worker is the rank). Other ranks write nothing and return an empty
// list. Every rank must call it with the same sweeps.
std::vector<std::vector<SweepCell>> RunSweepsOnRanks(
    const std::vector<SweepSpec>& sweeps,
    const std::vector<std::function<void(const SweepProgress&)>>& progress,
    std::vector<std::vector<WorkerLoad>>* load);

// Calls task(k) for every k in [0, count) spread over all ranks (rank r takes k = r, r + K, ...),
// on `jobs` threads per rank, and returns the results on rank 0 in order of k; other ranks get an
// empty list. Collective: every rank calls it with the same count. For independent work with
// small text results, such as the map's analytic side. Rethrows the first exception of a task
// (the caller then ends the job: the other ranks would wait for this one).
std::vector<std::string> ShareOnRanks(int count, int jobs, const std::function<std::string(int)>& task);

}  // namespace gaitopt::mpi

#endif  // GAITOPT_MAP_MPI_MPI_SWEEP_H_
