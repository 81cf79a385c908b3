// One Model shared by replays on several threads (MuJoCo's idiom: one read-only mjModel, one
// mjData per simulation): each thread's reports equal, bit for bit, those of the same replay alone.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "optimize/optimize.h"
#include "sim/sim.h"

namespace gaitopt::sim {
namespace {

// The same double, bit for bit (so -0 differs from 0 and a NaN equals itself).
bool Same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool Same(const MassState& a, const MassState& b) {
  return Same(a.x, b.x) && Same(a.y, b.y) && Same(a.xdot, b.xdot) && Same(a.ydot, b.ydot);
}

bool Same(const StepReport& a, const StepReport& b) {
  return Same(a.touchdown, b.touchdown) && Same(a.next_touchdown, b.next_touchdown) &&
         Same(a.periodicity_residual, b.periodicity_residual) && Same(a.positive_work, b.positive_work) &&
         Same(a.negative_work, b.negative_work) && Same(a.cost, b.cost) &&
         Same(a.max_leg_length, b.max_leg_length) && Same(a.min_leg_force, b.min_leg_force) &&
         Same(a.min_height, b.min_height);
}

// Every field of two reports, bit for bit; the first that differs, or "" if none.
std::string Difference(const ReplayReport& a, const ReplayReport& b) {
  if (a.steps.size() != b.steps.size()) return "steps.size()";
  for (size_t i = 0; i < a.steps.size(); ++i)
    if (!Same(a.steps[i], b.steps[i])) return "steps[" + std::to_string(i) + "]";
  if (a.stance_knots.size() != b.stance_knots.size()) return "stance_knots.size()";
  for (size_t i = 0; i < a.stance_knots.size(); ++i)
    if (!Same(a.stance_knots[i], b.stance_knots[i])) return "stance_knots[" + std::to_string(i) + "]";
  const struct {
    const char* name;
    double a, b;
  } scalars[] = {{"periodicity_residual", a.periodicity_residual, b.periodicity_residual},
                 {"cost_mujoco", a.cost_mujoco, b.cost_mujoco},
                 {"cost_optimizer", a.cost_optimizer, b.cost_optimizer},
                 {"work_relative_error", a.work_relative_error, b.work_relative_error},
                 {"net_work", a.net_work, b.net_work},
                 {"net_work_residual", a.net_work_residual, b.net_work_residual},
                 {"max_leg_length", a.max_leg_length, b.max_leg_length},
                 {"min_leg_force", a.min_leg_force, b.min_leg_force},
                 {"min_height", a.min_height, b.min_height},
                 {"growth_per_step", a.growth_per_step, b.growth_per_step},
                 {"smallest_timestep", a.smallest_timestep, b.smallest_timestep}};
  for (const auto& s : scalars)
    if (!Same(s.a, s.b)) return s.name;
  if (a.floquet_multipliers.size() != b.floquet_multipliers.size()) return "floquet_multipliers.size()";
  for (size_t i = 0; i < a.floquet_multipliers.size(); ++i) {
    if (!Same(a.floquet_multipliers[i].real(), b.floquet_multipliers[i].real()) ||
        !Same(a.floquet_multipliers[i].imag(), b.floquet_multipliers[i].imag()))
      return "floquet_multipliers[" + std::to_string(i) + "]";
  }
  for (int i = 0; i < 16; ++i)
    if (!Same(a.monodromy(i), b.monodromy(i))) return "monodromy(" + std::to_string(i) + ")";
  if (a.stability != b.stability) return "stability";
  if (a.warnings != b.warnings) return "warnings";
  if (a.mujoco_warnings != b.mujoco_warnings) return "mujoco_warnings";
  if (a.timestep_count != b.timestep_count) return "timestep_count";
  return "";
}

bool Same(const std::vector<TrajectorySample>& a, const std::vector<TrajectorySample>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!Same(a[i].time, b[i].time) || !Same(a[i].x, b[i].x) || !Same(a[i].y, b[i].y) ||
        !Same(a[i].foot_x, b[i].foot_x) || a[i].stance != b[i].stance ||
        !Same(a[i].leg_force, b[i].leg_force))
      return false;
  }
  return true;
}

// A gait of random piecewise-linear forces at (0.7, 0.8), N = 16, m = 2, on slope G: not periodic,
// so its three steps and Floquet analysis exercise every part of the replay.
struct Case {
  GaitProblem problem;
  Eigen::VectorXd z;
};

Case RandomGait(double slope, int index) {
  Case c;
  c.problem.speed = 0.7;
  c.problem.step_length = 0.8;
  c.problem.intervals = 16;
  c.problem.end_refinement = 2;
  c.problem.slope = slope;
  c.z = RandomStart(c.problem, 5, index);
  return c;
}

ReplayOptions ThreeStepsWithFloquet() {
  ReplayOptions o;
  o.steps = 3;
  return o;
}

// Each of the two threads replays its case `kRounds` times, all at once with the other; every
// report must equal the case's replay on this thread alone. With one shared mjData or a gravity
// written into the shared model (the code before), the threads' steps mix and the reports differ.
constexpr int kRounds = 4;

void ExpectThreadsEqualAlone(const Model& model, const Case& first, const Case& second) {
  const ReplayOptions o = ThreeStepsWithFloquet();
  const ReplayReport alone[2] = {Replay(model, first.problem, first.z, o),
                                 Replay(model, second.problem, second.z, o)};
  const std::vector<TrajectorySample> samples_alone[2] = {
      SampleGait(model, first.problem, first.z, 2, 1e-3),
      SampleGait(model, second.problem, second.z, 2, 1e-3)};
  std::vector<ReplayReport> reports[2];
  std::vector<std::vector<TrajectorySample>> samples[2];
  const Case* cases[2] = {&first, &second};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < kRounds; ++k) {
        reports[t].push_back(Replay(model, cases[t]->problem, cases[t]->z, o));
        samples[t].push_back(SampleGait(model, cases[t]->problem, cases[t]->z, 2, 1e-3));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < 2; ++t) {
    for (int k = 0; k < kRounds; ++k) {
      EXPECT_EQ(Difference(reports[t][k], alone[t]), "") << "thread " << t << ", round " << k;
      EXPECT_TRUE(Same(samples[t][k], samples_alone[t])) << "thread " << t << ", round " << k;
    }
  }
}

TEST(SharedModelTest, TwoReplaysOfOneModelOnTwoThreadsEqualOneReplay) {
  const Model model(Model::DefaultPath());
  const Case gait = RandomGait(0, 0);
  ExpectThreadsEqualAlone(model, gait, gait);
}

TEST(SharedModelTest, ASlopeAndLevelGroundOnTwoThreadsEachEqualTheirReplayAlone) {
  const Model model(Model::DefaultPath());
  const Case slope = RandomGait(0.3, 1), level = RandomGait(0, 1);
  ExpectThreadsEqualAlone(model, slope, level);
  // The slope's gravity is the replay's own, never the shared model's: a level replay after all of
  // them is the level replay of a fresh model, bit for bit.
  const Model fresh(Model::DefaultPath());
  EXPECT_EQ(Difference(Replay(model, level.problem, level.z, ThreeStepsWithFloquet()),
                       Replay(fresh, level.problem, level.z, ThreeStepsWithFloquet())),
            "");
}

}  // namespace
}  // namespace gaitopt::sim
