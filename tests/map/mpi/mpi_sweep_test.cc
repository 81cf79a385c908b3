// RunSweepsOnRanks (map/mpi/mpi_sweep.h), run by ctest under `mpirun -np 2`: the cells of two sweeps
// scheduled together are each threaded sweep's, pieces included, and a cell whose solver throws on any rank
// comes back as a failed cell with its error while the job goes on.
#include "map/mpi/mpi_sweep.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace gaitopt::mpi {
namespace {

namespace fs = std::filesystem;

// Small cells (N = 8, one seeded start); speed -1 is refused by ValidateProblem inside the solve.
SweepSpec SmallSweep(const std::string& name) {
  SweepSpec spec;
  spec.speeds = {0.4, -1.0, 0.5, 0.6, 0.7};
  spec.steps = {0.5, 0.7, 0.9};
  spec.solve.intervals = {8};
  spec.solve.starts = 1;
  spec.solve.starts_on_every_grid = false;
  spec.piece_length = 3;
  const fs::path dir = fs::path(testing::TempDir()) / "gaitopt_mpi_sweep_test";
  if (Rank() == 0) {
    fs::create_directories(dir);
    fs::remove(dir / (name + ".jsonl"));
  }
  spec.cells_path = (dir / (name + ".jsonl")).string();
  return spec;
}

TEST(MpiSweepTest, SameCellsAsTheThreadedSweepAndAThrowingCellFails) {
  ASSERT_GE(Size(), 2) << "run under mpirun -np 2 or more";
  const SweepSpec spec = SmallSweep("ranks");
  SweepSpec second = SmallSweep("ranks_second");
  second.steps = {0.6};
  std::vector<std::vector<WorkerLoad>> load;
  const std::vector<std::vector<SweepCell>> both = RunSweepsOnRanks({spec, second}, {}, &load);
  if (Rank() != 0) {
    EXPECT_TRUE(both.empty());
    return;
  }
  ASSERT_EQ(both.size(), 2u);
  ASSERT_EQ(load.size(), 2u);
  ASSERT_EQ(load[0].size(), static_cast<size_t>(Size()));
  int solved = 0;
  for (const WorkerLoad& l : load[0]) solved += l.cells;
  EXPECT_EQ(solved, 15);
  // The second sweep, scheduled with the first, is its own threaded sweep.
  const SweepSpec second_threaded = [&] {
    SweepSpec s = SmallSweep("threaded_second");
    s.steps = {0.6};
    return s;
  }();
  const std::vector<SweepCell> second_expected = RunSweep(second_threaded, nullptr);
  ASSERT_EQ(both[1].size(), second_expected.size());
  for (size_t k = 0; k < both[1].size(); ++k) {
    EXPECT_EQ(both[1][k].cost, second_expected[k].cost);
    EXPECT_EQ(both[1][k].decision, second_expected[k].decision);
  }
  const std::vector<SweepCell>& cells = both[0];

  const SweepSpec threaded = SmallSweep("threaded");
  const std::vector<SweepCell> expected = RunSweep(threaded, nullptr);
  ASSERT_EQ(cells.size(), expected.size());
  for (size_t k = 0; k < cells.size(); ++k) {
    SCOPED_TRACE("cell " + std::to_string(k));
    EXPECT_EQ(cells[k].chain, expected[k].chain);
    EXPECT_EQ(cells[k].speed_index, expected[k].speed_index);
    EXPECT_EQ(cells[k].status, expected[k].status);
    EXPECT_EQ(cells[k].cost, expected[k].cost);
    EXPECT_EQ(cells[k].error, expected[k].error);
    EXPECT_EQ(cells[k].decision, expected[k].decision);
    if (cells[k].speed_index == 1) {
      EXPECT_EQ(cells[k].status, SolveStatus::kFailed);
      EXPECT_NE(cells[k].error.find("speed = -1"), std::string::npos) << cells[k].error;
    } else {
      EXPECT_EQ(cells[k].status, SolveStatus::kConverged);
    }
  }
}

}  // namespace
}  // namespace gaitopt::mpi

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  gaitopt::mpi::Session session(&argc, &argv);
  // Only rank 0 prints, so that ctest shows one report.
  if (session.rank() != 0)
    delete testing::UnitTest::GetInstance()->listeners().Release(
        testing::UnitTest::GetInstance()->listeners().default_result_printer());
  return RUN_ALL_TESTS();
}
