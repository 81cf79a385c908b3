// RunSweepOnRanks (mpi/mpi_sweep.h), run by ctest under `mpirun -np 2`: the cells are the threaded
// sweep's, pieces included, and a cell whose solver throws on any rank comes back as a failed
// cell with its error while the job goes on.
#include "mpi/mpi_sweep.h"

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
  std::vector<RankLoad> load;
  const std::vector<SweepCell> cells = RunSweepOnRanks(spec, nullptr, &load);
  if (Rank() != 0) {
    EXPECT_TRUE(cells.empty());
    return;
  }
  ASSERT_EQ(load.size(), static_cast<size_t>(Size()));
  int solved = 0;
  for (const RankLoad& l : load) solved += l.cells;
  EXPECT_EQ(solved, 15);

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
