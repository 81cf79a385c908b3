// The sweep on worker processes (map/process_sweep.h): the threaded sweep's cells, a resume, a
// stop, and a worker that dies.
#include "map/process_sweep.h"

#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <thread>

#include "tests/map/small_sweep.h"

namespace gaitopt {
namespace {

// A small sweep (small_sweep.h) in pieces of 2.
SweepSpec SmallSweep(const std::string& name, std::vector<double> speeds, std::vector<double> steps) {
  SweepSpec spec =
      gaitopt::SmallSweep("gaitopt_process_sweep_test", name, std::move(speeds), std::move(steps));
  spec.piece_length = 2;
  return spec;
}

void ExpectSameCells(const std::vector<SweepCell>& a, const std::vector<SweepCell>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) ExpectSameCell(a[k], b[k]);
}

// The first child process of this thread, from /proc (0 where there is none).
pid_t FirstChild() {
  std::ifstream in("/proc/self/task/" + std::to_string(syscall(SYS_gettid)) + "/children");
  pid_t pid = 0;
  in >> pid;
  return pid;
}

TEST(ProcessSweepTest, OnlyAProcessWithOneThreadMayFork) {
  EXPECT_TRUE(CanForkWorkers());
  std::promise<void> release;
  std::thread other([ready = release.get_future()]() mutable { ready.wait(); });
  EXPECT_FALSE(CanForkWorkers());
  release.set_value();
  other.join();
}

// Two sweeps on 3 workers, the second resumed from a file that holds two of its cells: every cell
// is the threaded sweep's, the loads add up to the cells solved, and each file holds each cell once.
TEST(ProcessSweepTest, CellsAreTheThreadedSweepsAndResume) {
  const std::vector<double> speeds = {0.3, 0.4, 0.5, 0.6, 0.7};
  std::vector<SweepSpec> sweeps = {SmallSweep("map", speeds, {0.5, 0.8}),
                                   SmallSweep("curves", speeds, {1.1})};
  const SweepSpec threaded_map = SmallSweep("threaded_map", speeds, {0.5, 0.8});
  const SweepSpec threaded_curves = SmallSweep("threaded_curves", speeds, {1.1});
  const std::vector<SweepCell> map = RunSweep(threaded_map, nullptr);
  const std::vector<SweepCell> curves = RunSweep(threaded_curves, nullptr);
  {
    std::ifstream in(threaded_curves.cells_path);
    std::ofstream out(sweeps[1].cells_path);
    std::string line;
    for (int k = 0; k < 3 && std::getline(in, line); ++k) out << line << "\n";  // header, 2 cells
  }
  int resumed = -1;
  std::vector<std::vector<WorkerLoad>> load;
  const auto cells =
      RunSweepsOnProcesses(sweeps, {nullptr, [&](const SweepProgress& p) { resumed = p.resumed; }}, 3, &load);
  ASSERT_EQ(cells.size(), 2u);
  ExpectSameCells(cells[0], map);
  ExpectSameCells(cells[1], curves);
  EXPECT_EQ(resumed, 2);
  ASSERT_EQ(load.size(), 2u);
  int solved[2] = {0, 0};
  for (int s = 0; s < 2; ++s)
    for (const WorkerLoad& l : load[s]) solved[s] += l.cells;
  EXPECT_EQ(solved[0], 10);
  EXPECT_EQ(solved[1], 3);
  EXPECT_EQ(ReadSweepCells(sweeps[0]).size(), 10u);
  std::ifstream in(sweeps[1].cells_path);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 6);  // the header and 5 cells, none twice
}

// The stop flag set after the first cell: the workers are stopped, Interrupted is thrown, and the
// cells on file resume to the uninterrupted sweep.
TEST(ProcessSweepTest, AStopEndsTheWorkersAndTheSweepResumes) {
  const std::vector<double> speeds = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  const std::vector<SweepCell> whole = RunSweep(SmallSweep("unstopped", speeds, {0.5, 0.9}), nullptr);
  std::atomic<bool> stop{false};
  std::vector<SweepSpec> sweeps = {SmallSweep("stopped", speeds, {0.5, 0.9})};
  sweeps[0].solve.stop = &stop;
  EXPECT_THROW(RunSweepsOnProcesses(sweeps, {[&](const SweepProgress&) { stop = true; }}, 2, nullptr),
               Interrupted);
  EXPECT_EQ(FirstChild(), 0) << "a worker outlived the sweep";
  EXPECT_LT(ReadSweepCells(sweeps[0]).size(), whole.size());
  stop = false;
  ExpectSameCells(RunSweepsOnProcesses(sweeps, {nullptr}, 2, nullptr)[0], whole);
}

// A worker killed while it solves: the sweep names it and how it ended, after the other worker
// has finished; the cells that arrived are on file.
TEST(ProcessSweepTest, AWorkerThatDiesIsNamed) {
  std::vector<SweepSpec> sweeps = {SmallSweep("killed", {0.3, 0.4, 0.5, 0.6, 0.7, 0.8}, {0.5, 0.9})};
  bool killed = false;
  const auto kill_one = [&](const SweepProgress&) {
    if (!killed) killed = kill(FirstChild(), SIGKILL) == 0;
  };
  try {
    RunSweepsOnProcesses(sweeps, {kill_one}, 2, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("was killed by signal 9 while solving a piece"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(killed);
  EXPECT_EQ(FirstChild(), 0) << "a worker outlived the sweep";
  EXPECT_GE(ReadSweepCells(sweeps[0]).size(), 1u);
}

}  // namespace
}  // namespace gaitopt
