// The map's summary statistics on hand-made cells whose answers are known independently.
#include "map/map_summary.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic/collisional.h"

namespace gaitopt {
namespace {

// The cheapest feasible member of the pendular family at (V, D), found here by a scan of 4000
// angles over [0, asin(D/2)] and a golden-section search around the best: independent of
// OptimalPendularRun's 48 samples and Brent's method.
double PendularOptimumByScan(double speed, double step) {
  const double top = std::asin(0.5 * step);
  const auto cost = [&](double phi) {
    const PendularRun r = PendularRunAt(speed, step, phi);
    return r.feasible ? r.cost : INFINITY;
  };
  constexpr int kSamples = 4000;
  int best = 0;
  for (int i = 1; i <= kSamples; ++i) {
    if (cost(top * i / kSamples) < cost(top * best / kSamples)) best = i;
  }
  double a = top * std::max(best - 1, 0) / kSamples, b = top * std::min(best + 1, kSamples) / kSamples;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int k = 0; k < 80; ++k) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (cost(c) < cost(d)) {
      b = d;
    } else {
      a = c;
    }
  }
  return std::min({cost(0.5 * (a + b)), cost(0.0), cost(top)});
}

SweepCell Cell(int chain, int speed_index, double speed, double step, GaitLabel gait,
               std::optional<double> linear, std::optional<double> quadratic,
               SolveStatus status = SolveStatus::kConverged) {
  SweepCell c;
  c.chain = chain;
  c.speed_index = speed_index;
  c.speed = speed;
  c.step = step;
  c.gait = gait;
  c.status = status;
  c.cost_extrapolated = linear;
  c.cost_extrapolated_quadratic = quadratic;
  return c;
}

TEST(MapSummaryTest, ThePendularOptimumByScanIsTheFamilysMinimum) {
  // The scan's optimum lies strictly inside the family at (0.7, 1.0), below both of its ends:
  // walking (0.120578) and impulsive running (0.255102, README "Convergence").
  const double c = PendularOptimumByScan(0.7, 1.0);
  EXPECT_NEAR(c, 0.104372, 1e-6);
  EXPECT_LT(c, InvertedPendulumWalk(0.7, 1.0).cost);
  EXPECT_LT(c, ImpulsiveRunCost(0.7, 1.0));
}

TEST(MapSummaryTest, CostsAreComparedWithTheOptimalCollisionalGait) {
  // A pendular cell 5e-4 above the pendular optimum (2e-3 below in the linear fit), a walking
  // cell 2e-5 below the walk (3e-4 above), and an impulsive cell, which is not compared. Against
  // the walking cost instead, the pendular cell would be 13 % off.
  const double pendular = PendularOptimumByScan(0.7, 1.0);
  const double walk = InvertedPendulumWalk(0.5, 0.5).cost;
  const std::vector<SweepCell> cells = {
      Cell(0, 0, 0.5, 0.5, GaitLabel::kWalking, walk * (1 + 3e-4), walk * (1 - 2e-5)),
      Cell(1, 0, 0.7, 1.0, GaitLabel::kPendularRunning, pendular * (1 - 2e-3), pendular * (1 + 5e-4)),
      Cell(1, 1, 1.5, 1.0, GaitLabel::kImpulsiveRunning, 1.0, 1.0),
  };
  const std::vector<CollisionalGaits> analytic = {Collisional(0.5, 0.5), Collisional(0.7, 1.0),
                                                  Collisional(1.5, 1.0)};
  ASSERT_EQ(analytic[2].optimal, GaitLabel::kImpulsiveRunning);
  const MapSummary s = SummarizeMap(cells, analytic);
  EXPECT_EQ(s.cells, 3);
  EXPECT_EQ(s.converged, 3);
  EXPECT_EQ(s.agree, 3);
  EXPECT_DOUBLE_EQ(s.label_agreement, 1.0);
  EXPECT_TRUE(s.disagreements.empty());
  EXPECT_EQ(s.cost_cells_compared, 2);
  EXPECT_NEAR(s.worst_quadratic, 5e-4, 1e-8);
  EXPECT_NEAR(s.worst_linear, 2e-3, 1e-8);
  EXPECT_EQ(s.worst_quadratic_speed, 0.7);
  EXPECT_EQ(s.worst_quadratic_step, 1.0);
  ASSERT_TRUE(s.median_quadratic.has_value());
  EXPECT_NEAR(*s.median_quadratic, 0.5 * (5e-4 + 2e-5), 1e-8);  // an even count: the mean of the middle two
  EXPECT_EQ(s.within, 2);
  // At a tolerance between the two errors, one is within; so at the fixed 1e-4 of the goal.
  EXPECT_EQ(SummarizeMap(cells, analytic, 1e-4).within, 1);
  EXPECT_EQ(s.within_1e4, 1);
  // Row by row, slowest first: the walk at V = 0.5 within 1e-4, the pendular run at 0.7 not.
  ASSERT_EQ(s.by_speed.size(), 2u);
  EXPECT_EQ(s.by_speed[0].speed, 0.5);
  EXPECT_EQ(s.by_speed[0].within_1e4, 1);
  EXPECT_NEAR(s.by_speed[0].worst_quadratic, 2e-5, 1e-8);
  EXPECT_EQ(s.by_speed[1].speed, 0.7);
  EXPECT_EQ(s.by_speed[1].cells, 1);
  EXPECT_EQ(s.by_speed[1].within, 1);
  EXPECT_EQ(s.by_speed[1].within_1e4, 0);
  // A cell without the quadratic fit (two grids) is not compared.
  std::vector<SweepCell> two_grids = cells;
  two_grids[1].cost_extrapolated_quadratic.reset();
  const MapSummary t = SummarizeMap(two_grids, analytic);
  EXPECT_EQ(t.cost_cells_compared, 1);
  EXPECT_NEAR(*t.median_quadratic, 2e-5, 1e-9);
  EXPECT_EQ(t.worst_quadratic_speed, 0.5);
}

TEST(MapSummaryTest, TheAnswerIsComparedAndItsErrorJudged) {
  // A walk whose answer is 5e-5 high with an error of 1e-4 (covered), a pendular run 2e-4 high
  // with 1e-4 (not covered, not within 1e-4), a walk 1e-6 low with 1e-5 (covered), an exact walk
  // with no error (not covered: no error to cover it), and an impulsive run 3e-6 high, whose excess
  // is reported apart. The fits are left empty: the answer alone is judged.
  const double walk = InvertedPendulumWalk(0.5, 0.5).cost;
  const double pendular = PendularOptimumByScan(0.7, 1.0);
  const double impulsive = ImpulsiveRunCost(1.5, 1.0);
  std::vector<SweepCell> cells = {
      Cell(0, 0, 0.5, 0.5, GaitLabel::kWalking, std::nullopt, std::nullopt),
      Cell(1, 0, 0.7, 1.0, GaitLabel::kPendularRunning, std::nullopt, std::nullopt),
      Cell(0, 1, 0.5, 0.5, GaitLabel::kWalking, std::nullopt, std::nullopt),
      Cell(2, 0, 0.5, 0.5, GaitLabel::kWalking, std::nullopt, std::nullopt),
      Cell(1, 1, 1.5, 1.0, GaitLabel::kImpulsiveRunning, std::nullopt, std::nullopt),
  };
  cells[0].answer = walk * (1 + 5e-5);
  cells[0].answer_error = 1e-4 * walk;
  cells[1].answer = pendular * (1 + 2e-4);
  cells[1].answer_error = 1e-4 * pendular;
  cells[2].answer = walk * (1 - 1e-6);
  cells[2].answer_error = 1e-5 * walk;
  cells[3].answer = walk;
  cells[4].answer = impulsive * (1 + 3e-6);
  const std::vector<CollisionalGaits> analytic = {Collisional(0.5, 0.5), Collisional(0.7, 1.0),
                                                  Collisional(0.5, 0.5), Collisional(0.5, 0.5),
                                                  Collisional(1.5, 1.0)};
  const MapSummary s = SummarizeMap(cells, analytic);
  EXPECT_EQ(s.cost_cells_compared, 0);
  EXPECT_EQ(s.answer_compared, 4);
  EXPECT_EQ(s.answer_within_1e4, 3);
  EXPECT_EQ(s.error_covered, 2);
  EXPECT_NEAR(s.worst_answer, 2e-4, 1e-9);
  EXPECT_EQ(s.worst_answer_speed, 0.7);
  ASSERT_TRUE(s.median_answer.has_value());
  EXPECT_NEAR(*s.median_answer, 0.5 * (1e-6 + 5e-5), 1e-9);  // of 0, 1e-6, 5e-5, 2e-4
  EXPECT_EQ(s.impulsive_compared, 1);
  EXPECT_NEAR(s.worst_impulsive_answer, 3e-6, 1e-9);
}

TEST(MapSummaryTest, ACellAtTheSlopesLowerBoundIsJudgedByItsAnswer) {
  // Where the optimum is the lower bound max(0, sin G), the label is left out and the answer must
  // lie within the tolerance of the bound, relative to max(C_opt, |sin G|).
  const double slope = -0.1, bound = 0.0;
  CollisionalGaits a;
  a.optimal = GaitLabel::kWalking;
  a.optimal_cost = bound;
  a.optimum_at_lower_bound = true;
  std::vector<SweepCell> cells = {Cell(0, 0, 0.3, 0.5, GaitLabel::kWalking, std::nullopt, std::nullopt),
                                  Cell(0, 1, 0.4, 0.5, GaitLabel::kWalking, std::nullopt, std::nullopt)};
  cells[0].answer = bound + 0.5e-3 * std::sin(0.1);
  cells[1].answer = bound + 2e-3 * std::sin(0.1);
  const MapSummary s = SummarizeMap(cells, {a, a}, 1e-3, slope);
  EXPECT_EQ(s.labels_undetermined, 2);
  EXPECT_EQ(s.at_lower_bound, 2);
  EXPECT_EQ(s.at_lower_bound_converged, 2);
  EXPECT_EQ(s.at_lower_bound_within, 1);
}

TEST(MapSummaryTest, DisagreementsAreNextToABoundaryWhenANeighbourHasAnotherAnalyticLabel) {
  // A 3 x 3 grid (chains = steps, speed indices) of hand-set analytic labels: walking everywhere
  // but the corner (2, 2). A disagreement in the middle (1, 1) touches the corner diagonally; one
  // at (0, 0) does not; a failed solve at (0, 2) neighbours only walking cells.
  std::vector<SweepCell> cells;
  std::vector<CollisionalGaits> analytic;
  for (int chain = 0; chain < 3; ++chain) {
    for (int i = 0; i < 3; ++i) {
      CollisionalGaits a;
      a.optimal = chain == 2 && i == 2 ? GaitLabel::kPendularRunning : GaitLabel::kWalking;
      a.optimal_cost = 0.1;
      analytic.push_back(a);
      cells.push_back(
          Cell(chain, i, 0.3 + 0.1 * i, 0.3 + 0.1 * chain, a.optimal, std::nullopt, std::nullopt));
    }
  }
  cells[4].gait = GaitLabel::kPendularRunning;  // (1, 1)
  cells[0].gait = GaitLabel::kOther;            // (0, 0)
  cells[2].status = SolveStatus::kFailed;       // (0, 2)
  const MapSummary s = SummarizeMap(cells, analytic);
  EXPECT_EQ(s.cells, 9);
  EXPECT_EQ(s.converged, 8);
  EXPECT_EQ(s.agree, 6);
  EXPECT_DOUBLE_EQ(s.label_agreement, 6.0 / 9);
  ASSERT_EQ(s.disagreements.size(), 3u);
  EXPECT_EQ(s.disagreements_not_next_to_boundary, 2);
  EXPECT_EQ(s.disagreements[0].direct, "other");
  EXPECT_FALSE(s.disagreements[0].next_to_boundary);
  EXPECT_EQ(s.disagreements[1].direct, "failed");
  EXPECT_FALSE(s.disagreements[1].next_to_boundary);
  EXPECT_EQ(s.disagreements[2].direct, "pendular_running");
  EXPECT_EQ(s.disagreements[2].analytic, GaitLabel::kWalking);
  EXPECT_TRUE(s.disagreements[2].next_to_boundary);
  EXPECT_EQ(s.cost_cells_compared, 0);
  EXPECT_FALSE(s.median_quadratic.has_value());
  // The corner itself disagreeing is next to a boundary (all its neighbours are walking), whatever
  // the order of the cells.
  std::swap(cells[8], cells[0]);
  std::swap(analytic[8], analytic[0]);
  cells[0].gait = GaitLabel::kWalking;
  const MapSummary r = SummarizeMap(cells, analytic);
  ASSERT_EQ(r.disagreements.size(), 4u);
  EXPECT_EQ(r.disagreements[0].speed, 0.5);
  EXPECT_TRUE(r.disagreements[0].next_to_boundary);
  EXPECT_EQ(r.disagreements_not_next_to_boundary, 2);
}

TEST(MapSummaryTest, TheJsonCarriesTheNumbers) {
  const double walk = InvertedPendulumWalk(0.5, 0.5).cost;
  const MapSummary s =
      SummarizeMap({Cell(0, 0, 0.5, 0.5, GaitLabel::kWalking, walk * (1 + 1e-3), walk * (1 + 1e-5))},
                   {Collisional(0.5, 0.5)});
  const nlohmann::json j = MapSummaryJson(s);
  EXPECT_EQ(j["cells"], 1);
  EXPECT_EQ(j["label_agreement"], 1.0);
  EXPECT_NEAR(j["worst_relative_cost_error_quadratic"].get<double>(), 1e-5, 1e-10);
  EXPECT_NEAR(j["median_relative_cost_error_quadratic"].get<double>(), 1e-5, 1e-10);
  EXPECT_NEAR(j["worst_relative_cost_error_linear"].get<double>(), 1e-3, 1e-10);
  EXPECT_EQ(j["worst_cell_quadratic"]["speed"], 0.5);
  EXPECT_EQ(j["cost_cells_within_1e-3_quadratic"], 1);
  EXPECT_EQ(j["cost_cells_within_1e-4_quadratic"], 1);
  EXPECT_EQ(j["cost_by_speed"].at(0)["within_1e-4"], 1);
  EXPECT_TRUE(j["disagreements"].empty());
  EXPECT_THROW(SummarizeMap({}, {Collisional(0.5, 0.5)}), std::invalid_argument);
}

}  // namespace
}  // namespace gaitopt
