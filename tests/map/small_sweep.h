// Test helpers of the sweep's tests (sweep_test.cc, process_sweep_test.cc): a sweep of small cells
// and the comparison of two cells.
#ifndef GAITOPT_TESTS_MAP_SMALL_SWEEP_H_
#define GAITOPT_TESTS_MAP_SMALL_SWEEP_H_

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "map/sweep.h"

namespace gaitopt {

// A sweep of small cells (N = 8, one seeded start, no refinement: ~10 ms each), its cells file
// `name`.jsonl new in the folder `folder` of the test's temporary directory.
inline SweepSpec SmallSweep(const std::string& folder, const std::string& name, std::vector<double> speeds,
                            std::vector<double> steps) {
  SweepSpec spec;
  spec.speeds = std::move(speeds);
  spec.steps = std::move(steps);
  spec.solve.intervals = {8};
  spec.solve.starts = 1;
  spec.solve.starts_on_every_grid = false;
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / folder;
  std::filesystem::create_directories(dir);
  spec.cells_path = (dir / (name + ".jsonl")).string();
  std::filesystem::remove(spec.cells_path);
  return spec;
}

// Everything of a cell but its seconds, exactly.
inline void ExpectSameCell(const SweepCell& a, const SweepCell& b) {
  SCOPED_TRACE("cell (" + std::to_string(a.chain) + ", " + std::to_string(a.speed_index) + ")");
  EXPECT_EQ(a.chain, b.chain);
  EXPECT_EQ(a.speed_index, b.speed_index);
  EXPECT_EQ(a.gait, b.gait);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.knots, b.knots);
  EXPECT_EQ(a.grid_costs, b.grid_costs);
  EXPECT_EQ(a.max_violation, b.max_violation);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.error, b.error);
  EXPECT_EQ(a.decision, b.decision);
  EXPECT_EQ(a.answer, b.answer);
  EXPECT_EQ(a.answer_source, b.answer_source);
  EXPECT_EQ(a.answer_error, b.answer_error);
}

}  // namespace gaitopt

#endif  // GAITOPT_TESTS_MAP_SMALL_SWEEP_H_
