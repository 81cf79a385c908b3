#include "map/mpi/mpi_sweep.h"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

#include "map/schedule.h"
#include "util/parallel.h"

namespace gaitopt::mpi {
namespace {

using nlohmann::json;

// Messages, all JSON text. To rank 0, on one tag so that a thread's messages arrive in the order
// it sent them (MPI keeps that order only within a tag): {"request": thread} asks for work, and
// {"sweep": s, "cell": line} brings each cell a thread finishes, at once, as a cells-file line.
// Rank 0 answers a request on kWork + thread with {"sweep": s, "piece": [chain, first, end],
// "finished": [cells]} or {"done": true}. Several sweeps (the map and Fig. 4's curves) share one
// schedule, so that the second fills the first one's tail.
constexpr int kToRoot = 1, kWork = 2;
constexpr int kRoot = 0;

void Send(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// Waits for a message by polling, sleeping between looks: Open MPI's blocking probe spins and
// would take a core from the solvers.
std::string Receive(int from, int tag, MPI_Status* status) {
  MPI_Status probe;
  for (int arrived = 0; MPI_Iprobe(from, tag, MPI_COMM_WORLD, &arrived, &probe), !arrived;)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  int count = 0;
  MPI_Get_count(&probe, MPI_CHAR, &count);
  std::string text(count, '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, status);
  return text;
}

// One solving thread on any rank but 0: pieces from rank 0 until it says done.
void Solver(const std::vector<SweepSpec>& sweeps, int thread) {
  while (true) {
    Send(json{{"request", thread}}.dump(), kRoot, kToRoot);
    const json work = json::parse(Receive(kRoot, kWork + thread, MPI_STATUS_IGNORE));
    if (work.contains("done")) return;
    SolveWork(sweeps, work, [&](const SweepCell& cell) {
      Send(json{{"sweep", work["sweep"]}, {"cell", SweepCellJson(cell)}}.dump(), kRoot, kToRoot);
    });
  }
}

// One solving thread on rank 0: pieces from the schedule, in process, until it is empty.
void RootSolver(const std::vector<SweepSpec>& sweeps, SweepSchedule& schedule) {
  try {
    for (json work = schedule.NextWork(); !work.contains("done"); work = schedule.NextWork()) {
      const size_t s = work["sweep"].get<size_t>();
      SolveWork(sweeps, work,
                [&](const SweepCell& cell) { schedule.AddCell(s, SweepCellJson(cell), kRoot); });
    }
  } catch (...) {
    schedule.Fail(std::current_exception());
  }
}

// Rank 0's thread for the other ranks: answers each request with the next piece and records each
// cell, until every solving thread of theirs has been told done.
void ServeRanks(SweepSchedule& schedule, int solving_threads) {
  int finished_threads = 0;
  while (finished_threads < solving_threads) {
    MPI_Status status;
    const json message = json::parse(Receive(MPI_ANY_SOURCE, kToRoot, &status));
    const int source = status.MPI_SOURCE;
    if (message.contains("request")) {
      const json work = schedule.NextWork();
      finished_threads += work.contains("done");
      Send(work.dump(), source, kWork + message["request"].get<int>());
    } else {
      schedule.AddCell(message["sweep"].get<size_t>(), message["cell"], source);
    }
  }
}

}  // namespace

bool LaunchedByMpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
}

int Rank() {
  int initialised = 0, rank = 0;
  MPI_Initialized(&initialised);
  if (initialised) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int Size() {
  int initialised = 0, size = 1;
  MPI_Initialized(&initialised);
  if (initialised) MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

Session::Session(int* argc, char*** argv) {
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided);
  if (provided < MPI_THREAD_MULTIPLE) {
    MPI_Finalize();
    throw std::runtime_error("MPI does not provide MPI_THREAD_MULTIPLE, which gaitopt map needs");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  // A rank done before rank 0 (which writes the outputs and figures) waits here with the polling
  // barrier, not in MPI_Finalize's, which spins.
  MPI_Request barrier;
  MPI_Ibarrier(MPI_COMM_WORLD, &barrier);
  for (int done = 0; MPI_Test(&barrier, &done, MPI_STATUS_IGNORE), !done;)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  MPI_Finalize();
}

void Session::Abort(int status) {
  MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

std::vector<std::vector<SweepCell>> RunSweepsOnRanks(
    const std::vector<SweepSpec>& sweeps,
    const std::vector<std::function<void(const SweepProgress&)>>& progress,
    std::vector<std::vector<WorkerLoad>>* load) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int threads_per_rank = std::max(1, sweeps.empty() ? 1 : sweeps[0].jobs);
  std::vector<std::thread> solvers;
  if (rank != kRoot) {
    for (int t = 0; t < threads_per_rank; ++t) solvers.emplace_back(Solver, std::cref(sweeps), t);
    for (std::thread& t : solvers) t.join();
    return {};
  }
  SweepSchedule schedule(sweeps, size, progress);
  for (int t = 0; t < threads_per_rank; ++t)
    solvers.emplace_back(RootSolver, std::cref(sweeps), std::ref(schedule));
  ServeRanks(schedule, (size - 1) * threads_per_rank);
  for (std::thread& t : solvers) t.join();
  if (schedule.error()) std::rethrow_exception(schedule.error());
  if (load) *load = schedule.loads();
  return schedule.TakeCells();
}

std::vector<std::string> ShareOnRanks(int count, int jobs, const std::function<std::string(int)>& task) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // This rank's items, k = rank + j size, on its threads.
  const int mine = count > rank ? (count - rank + size - 1) / size : 0;
  std::vector<std::string> results(mine);
  ParallelFor(mine, std::max(1, jobs), [&](int j) { results[j] = task(rank + j * size); });

  // Gathered on rank 0 as one JSON array of texts per rank.
  const std::string text = json(results).dump();
  const int length = static_cast<int>(text.size());
  std::vector<int> lengths(rank == kRoot ? size : 0), offsets(rank == kRoot ? size : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, kRoot, MPI_COMM_WORLD);
  std::string all;
  if (rank == kRoot) {
    for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
    all.resize(offsets[size - 1] + lengths[size - 1]);
  }
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, kRoot,
              MPI_COMM_WORLD);
  if (rank != kRoot) return {};
  std::vector<std::string> out(count);
  for (int r = 0; r < size; ++r) {
    const json part = json::parse(all.substr(offsets[r], lengths[r]));
    for (size_t j = 0; j < part.size(); ++j) out[r + j * size] = part[j].get<std::string>();
  }
  return out;
}

}  // namespace gaitopt::mpi
