// ClassifyGait: each label, each threshold of optimize/classify.cc from both sides, on
// trajectories built by hand, and one optimised gait of each kind against its analytic features.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

// A problem whose step period D/V is `period` (V = 1), with minimum stance `min_stance`.
GaitProblem Problem(double period, double min_stance = 1e-3) {
  GaitProblem p;
  p.speed = 1.0;
  p.step_length = period;
  p.min_stance = min_stance;
  return p;
}

// A trajectory with only what ClassifyGait reads: stance and flight times, knot times evenly
// spread over the stance, the leg speeds L' and forces F at the knots.
GaitTrajectory Trajectory(const GaitProblem& p, double stance_time, const std::vector<double>& leg_speed,
                          const std::vector<double>& leg_force) {
  GaitTrajectory g;
  const int intervals = static_cast<int>(leg_speed.size()) - 1;
  for (int i = 0; i <= intervals; ++i) g.time.push_back(stance_time * i / intervals);
  g.leg_speed = leg_speed;
  g.leg_force = leg_force;
  g.stance_time = stance_time;
  g.flight_time = p.step_time() - stance_time;
  return g;
}

// Eight intervals whose leg speeds are all far from an arc, with one force pulse.
const std::vector<double> kSpring = {-0.5, -0.4, -0.3, -0.1, 0.1, 0.3, 0.4, 0.5, 0.6};
const std::vector<double> kOnePulse = {0.0, 1.0, 2.0, 3.0, 4.0, 3.0, 2.0, 1.0, 0.0};

TEST(ClassifyTest, FlightBelowOneThousandthOfThePeriodIsWalking) {
  // kNoFlight = 1e-3: t_f / (D/V) just below is walking, just above is a run (here a long
  // stance off the arc: other).
  const GaitProblem p = Problem(1.0);
  const GaitFeatures walk = ClassifyGait(p, Trajectory(p, 1.0 - 0.99e-3, kSpring, kOnePulse));
  EXPECT_EQ(walk.label, GaitLabel::kWalking);
  EXPECT_NEAR(walk.flight_fraction, 0.99e-3, 1e-15);
  EXPECT_NEAR(walk.stance_fraction, 1.0 - 0.99e-3, 1e-15);
  const GaitFeatures run = ClassifyGait(p, Trajectory(p, 1.0 - 1.01e-3, kSpring, kOnePulse));
  EXPECT_EQ(run.label, GaitLabel::kOther);
  EXPECT_NEAR(run.flight_fraction, 1.01e-3, 1e-15);
  // No flight at all, whatever the stance looks like.
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, kSpring, kOnePulse)).label, GaitLabel::kWalking);
}

TEST(ClassifyTest, AStanceOfAtMostTwiceTheMinimumIsImpulsive) {
  // kImpulsiveStanceFactor = 2: with D/V = 0.05 and epsilon = 1e-3, 2 epsilon is 4 % of the
  // period, above the 2 % fraction, so only the factor decides.
  const GaitProblem p = Problem(0.05, 1e-3);
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 2e-3, kSpring, kOnePulse)).label, GaitLabel::kImpulsiveRunning);
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.99e-3, kSpring, kOnePulse)).label, GaitLabel::kImpulsiveRunning);
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 2.01e-3, kSpring, kOnePulse)).label, GaitLabel::kOther);
}

TEST(ClassifyTest, AStanceOfAtMostTwoPercentOfThePeriodIsImpulsive) {
  // kImpulsiveStanceFraction = 0.02: with D/V = 4 and epsilon = 1e-3 (2 epsilon = 0.05 % of it),
  // only the fraction decides.
  const GaitProblem p = Problem(4.0, 1e-3);
  const GaitFeatures at = ClassifyGait(p, Trajectory(p, 0.0799, kSpring, kOnePulse));
  EXPECT_EQ(at.label, GaitLabel::kImpulsiveRunning);
  EXPECT_NEAR(at.stance_fraction, 0.0799 / 4, 1e-15);
  EXPECT_NEAR(at.flight_fraction, 1 - 0.0799 / 4, 1e-15);
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 0.0801, kSpring, kOnePulse)).label, GaitLabel::kOther);
  // Even on an arc: an impulse is an impulse before it is pendular.
  const std::vector<double> arc(9, 0.0);
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 0.0799, arc, kOnePulse)).label, GaitLabel::kImpulsiveRunning);
}

TEST(ClassifyTest, AQuarterOfTheStanceOnTheArcIsPendularRunning) {
  // kPendularFraction = 0.25 and kPendularLegSpeed = 0.02: an interval counts when |L'| < 0.02 at
  // both its knots. Stance 1 on 8 intervals of 1/8, half the period in flight.
  const GaitProblem p = Problem(2.0);
  std::vector<double> speed = {0.5, 0.3, 0.01, -0.015, 0.0199, 0.3, 0.4, 0.5, 0.6};  // knots 2..4 on the arc
  const GaitFeatures quarter = ClassifyGait(p, Trajectory(p, 1.0, speed, kOnePulse));
  EXPECT_DOUBLE_EQ(quarter.pendular_fraction, 0.25);
  EXPECT_EQ(quarter.label, GaitLabel::kPendularRunning);
  EXPECT_NEAR(quarter.flight_fraction, 0.5, 1e-15);
  // |L'| = 0.02 at knot 4 is off the arc: one interval, 1/8 of the stance, is not enough.
  speed[4] = 0.02;
  const GaitFeatures eighth = ClassifyGait(p, Trajectory(p, 1.0, speed, kOnePulse));
  EXPECT_DOUBLE_EQ(eighth.pendular_fraction, 0.125);
  EXPECT_EQ(eighth.label, GaitLabel::kOther);
  // The sign of L' does not matter.
  speed[4] = -0.0199;
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, speed, kOnePulse)).label, GaitLabel::kPendularRunning);
  // Two arc intervals that are not adjacent count as much as two adjacent ones, and knots on the
  // arc whose neighbours are not count for nothing.
  const std::vector<double> split = {0.01, 0.01, 0.5, 0.01, 0.5, 0.01, 0.01, 0.5, 0.01};
  EXPECT_DOUBLE_EQ(ClassifyGait(p, Trajectory(p, 1.0, split, kOnePulse)).pendular_fraction, 0.25);
  // Just below a quarter on an uneven grid: knots 2..4 span 0.2499 of the stance.
  GaitTrajectory uneven = Trajectory(p, 1.0, {0.5, 0.3, 0.01, -0.015, 0.0199, 0.3, 0.4, 0.5, 0.6}, kOnePulse);
  uneven.time[4] = uneven.time[2] + 0.2499;
  const GaitFeatures below = ClassifyGait(p, uneven);
  EXPECT_NEAR(below.pendular_fraction, 0.2499, 1e-15);
  EXPECT_EQ(below.label, GaitLabel::kOther);
}

TEST(ClassifyTest, OneImpulseWithTheLegUnloadedElsewhereIsImpulsiveRunning) {
  // No flight, but the leg is loaded only in one pulse whose intervals span at most 2 % of the
  // period (or 2 epsilon): the foot touches while the mass flies. Period 1, 128 intervals of 1/128.
  const GaitProblem p = Problem(1.0);
  const std::vector<double> off_arc(129, 0.5);
  std::vector<double> force(129, 0.0);
  force[64] = 50;  // the two intervals touching it: 2/128 = 1.6 % of the period
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, off_arc, force)).label, GaitLabel::kImpulsiveRunning);
  // Loaded between at 0.049 m g it stays so; at 0.05 m g the leg carries the mass: a walk.
  std::vector<double> loaded = force;
  for (double& f : loaded) f = f > 0 ? f : 0.049;
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, off_arc, loaded)).label, GaitLabel::kImpulsiveRunning);
  for (double& f : loaded) f = f > 1 ? f : 0.05;
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, off_arc, loaded)).label, GaitLabel::kWalking);
  force[63] = force[65] = 40;  // four intervals: 3.1 %
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, off_arc, force)).label, GaitLabel::kWalking);
  // A walk's two short spikes, at heel strike and push-off, stay a walk.
  std::vector<double> walk(129, 0.0);
  walk[0] = 9;
  walk[128] = 7;
  EXPECT_EQ(ClassifyGait(p, Trajectory(p, 1.0, off_arc, walk)).label, GaitLabel::kWalking);
}

TEST(ClassifyTest, ForcePulsesAreRunsAboveFivePercentOfThePeak) {
  const GaitProblem p = Problem(1.0);
  // Peak 2: a dip to 0.099 (below 5 % of it) splits two pulses, a dip to 0.101 does not.
  const GaitFeatures two = ClassifyGait(p, Trajectory(p, 1.0, kSpring, {0, 2, 1, 0.099, 0.5, 1, 0.2, 0, 0}));
  EXPECT_EQ(two.force_pulses, 2);
  EXPECT_EQ(two.peak_force, 2.0);
  const GaitFeatures one = ClassifyGait(p, Trajectory(p, 1.0, kSpring, {0, 2, 1, 0.101, 0.5, 1, 0.2, 0, 0}));
  EXPECT_EQ(one.force_pulses, 1);
  // Heel strike and push-off spikes of a walk, each one knot wide at the stance's ends.
  const GaitFeatures walk = ClassifyGait(p, Trajectory(p, 1.0, kSpring, {9, 0, 0, 0, 0, 0, 0, 0, 7}));
  EXPECT_EQ(walk.force_pulses, 2);
  EXPECT_EQ(walk.peak_force, 9.0);
}

TEST(ClassifyTest, LabelsRoundTripThroughTheirNames) {
  for (GaitLabel l :
       {GaitLabel::kWalking, GaitLabel::kImpulsiveRunning, GaitLabel::kPendularRunning, GaitLabel::kOther}) {
    ASSERT_TRUE(ParseGaitLabel(GaitLabelName(l)).has_value());
    EXPECT_EQ(*ParseGaitLabel(GaitLabelName(l)), l);
  }
  EXPECT_STREQ(GaitLabelName(GaitLabel::kPendularRunning), "pendular_running");
  EXPECT_FALSE(ParseGaitLabel("running").has_value());
}

// One optimised gait on N = 8, 16 (the map's continuation: seeded starts on N = 8 only), end-refined.
OptimizeResult Solve(double speed, double step) {
  GaitProblem p;
  p.speed = speed;
  p.step_length = step;
  p.end_refinement = 2;
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 3;
  o.starts_on_every_grid = false;
  return Optimize(p, o);
}

TEST(ClassifyTest, OptimisedGaitsOfEachKindGetTheirLabel) {
  // Walking (0.5, 0.5): no flight, and its two collisions (heel strike, push-off) as two pulses.
  const OptimizeResult walk = Solve(0.5, 0.5);
  ASSERT_EQ(walk.status, SolveStatus::kConverged);
  EXPECT_EQ(walk.features.label, GaitLabel::kWalking);
  EXPECT_LT(walk.features.flight_fraction, 1e-3);
  EXPECT_EQ(walk.features.force_pulses, 2);
  // Pendular running (0.7, 1.0): an arc and a flight, the flight near the collisional optimum's
  // t_f / (D/V) (docs/collisional.md, P1-P4), at N = 16 within 0.05.
  const OptimizeResult pendular = Solve(0.7, 1.0);
  ASSERT_EQ(pendular.status, SolveStatus::kConverged);
  EXPECT_EQ(pendular.features.label, GaitLabel::kPendularRunning);
  const PendularRun optimum = OptimalPendularRun(0.7, 1.0);
  EXPECT_NEAR(pendular.features.flight_fraction, optimum.flight_fraction, 0.05);
  EXPECT_GT(pendular.features.pendular_fraction, 0.5);
  // Impulsive running (1.5, 0.5): the stance at its bound epsilon, one pulse carrying the weight,
  // mean force (D/V) / epsilon = 333 over the stance.
  const OptimizeResult impulsive = Solve(1.5, 0.5);
  ASSERT_EQ(impulsive.status, SolveStatus::kConverged);
  EXPECT_EQ(impulsive.features.label, GaitLabel::kImpulsiveRunning);
  // SLSQP from the generic starts stalls on the flat impulsive family (four basins within 3e-4 of
  // C at N = 32): its stance ends within 10 % of epsilon, the pulse at most split in two.
  EXPECT_LT(impulsive.trajectory.stance_time, 1.1 * impulsive.problem.min_stance);
  EXPECT_LE(impulsive.features.force_pulses, 2);
  EXPECT_GT(impulsive.features.peak_force, (0.5 / 1.5) / impulsive.problem.min_stance);
}

}  // namespace
}  // namespace gaitopt
