// Open-loop replay of a gait in MuJoCo: the steps, the report's figures, the Floquet multipliers
// and the warnings (docs/mujoco.md). Each call works on its own Workspace: the shared Model is
// only read.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/trajectory.h"
#include "sim/floquet.h"
#include "sim/sim.h"
#include "sim/step.h"
#include "sim/warnings.h"
#include "sim/workspace.h"

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

void CheckGait(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z) {
  ValidateProblem(problem);
  if (z.size() != L::size(problem.intervals))
    throw std::invalid_argument("decision vector size does not match N");
}

MassState PeriodicTouchdown(const Eigen::Ref<const Eigen::VectorXd>& z) {
  return {z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
}

// The open-loop gait steps of a replay: report->steps, stance_knots and timestep_count; the
// departures from the model's validity; the MuJoCo warnings added to *mujoco_warnings.
Departures ReplaySteps(const StepSimulator& simulate, const Eigen::Ref<const Eigen::VectorXd>& z,
                       const ReplayOptions& options, ReplayReport* report, int* mujoco_warnings) {
  const MassState periodic = PeriodicTouchdown(z);
  MassState touchdown = periodic;
  double foot = 0;
  Departures departures;
  for (int step = 0; step < options.steps; ++step) {
    if (StopRequested(options.stop)) throw Interrupted();
    StepOutcome o = simulate.Step(touchdown, foot, step == 0 ? &report->stance_knots : nullptr);
    if (step == 0) report->timestep_count = o.timesteps;
    *mujoco_warnings += o.warnings;
    const StepReport& s = o.report;
    departures.Step(step, s, options.leg_length_tolerance);
    departures.Touchdown(step, s.touchdown, periodic, options.divergence_tolerance);
    report->steps.push_back(s);
    // Next foot at the same position relative to the body as at the start.
    foot = o.end_x - z[L::kX0];
    touchdown = {z[L::kX0], s.next_touchdown.y, s.next_touchdown.xdot, s.next_touchdown.ydot};
  }
  // The arrival after the last step is a touchdown too (of step steps + 1, 1-based): a one-step
  // replay can diverge there and nowhere else.
  departures.Touchdown(options.steps, touchdown, periodic, options.divergence_tolerance);
  return departures;
}

// The report's figures of the first step and the extremes over all steps, against the optimizer's
// exact trajectory of the same z.
void Summarise(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
               const GaitTrajectory& exact, const std::vector<int>& sub_steps, double timestep,
               ReplayReport* report) {
  const StepReport& first = report->steps.front();
  report->periodicity_residual = first.periodicity_residual;
  report->cost_mujoco = first.cost;
  report->cost_optimizer = exact.cost;
  // Relative to C, or on a slope to the lift sin G if larger (a passive walk has C = 0); with a
  // series tendon to the leg's W+ / D if larger, the work the muscle and the spring share (a
  // spring-mass gait has a muscle cost near 0).
  double scale = CostErrorScale(report->cost_optimizer, problem.slope);
  if (!problem.rigid_tendon()) scale = std::max(scale, exact.positive_work / problem.step_length);
  report->work_relative_error =
      std::abs(report->cost_mujoco - report->cost_optimizer) / std::max(scale, 1e-300);
  // The leg's net work per step is the lift D sin G of a periodic gait (docs/collisional.md, S2a).
  report->net_work = first.positive_work + first.negative_work;
  report->tendon_stiffness = problem.tendon_stiffness;
  report->muscle_net_work_residual =
      std::abs(first.muscle_positive_work + first.muscle_negative_work - report->net_work);
  report->net_work_residual = std::abs(report->net_work - problem.step_length * std::sin(problem.slope));
  report->max_leg_length = first.max_leg_length;
  report->min_leg_force = first.min_leg_force;
  report->min_height = first.min_height;
  for (const StepReport& s : report->steps) {
    report->max_leg_length = std::max(report->max_leg_length, s.max_leg_length);
    report->min_leg_force = std::min(report->min_leg_force, s.min_leg_force);
    report->min_height = std::min(report->min_height, s.min_height);
  }
  report->smallest_timestep = timestep;
  const double stance_time = z[L::stance_time(problem.intervals)];
  for (int k = 0; k < problem.intervals; ++k) {
    const double h = stance_time * (problem.knot_fraction(k + 1) - problem.knot_fraction(k));
    report->smallest_timestep = std::min(report->smallest_timestep, h / sub_steps[k]);
  }
}

}  // namespace

std::vector<TrajectorySample> SampleGait(const Model& model, const GaitProblem& problem,
                                         const Eigen::Ref<const Eigen::VectorXd>& z, int steps,
                                         double timestep, const std::atomic<bool>* stop) {
  CheckGait(problem, z);
  if (steps < 1) throw std::invalid_argument("steps must be at least 1");
  Workspace workspace(model, problem);
  // A picture needs no more than the time step: no work sub-steps.
  const std::vector<int> sub_steps = StanceSubSteps(problem, z, timestep, 0, 0);
  const StepSimulator simulate(workspace, problem, z, sub_steps, timestep);
  const MassState touchdown = PeriodicTouchdown(z);
  std::vector<TrajectorySample> samples;
  for (int k = 0; k < steps; ++k) {
    if (StopRequested(stop)) throw Interrupted();
    simulate.Step(touchdown, k * problem.step_length, nullptr, &samples, k * problem.step_time());
  }
  return samples;
}

const char* StabilityName(Stability stability) {
  switch (stability) {
    case Stability::kStable: return "stable";
    case Stability::kNeutral: return "neutral";
    case Stability::kUnstable: return "open-loop unstable";
  }
  return "unknown";
}

ReplayReport Replay(const Model& model, const GaitProblem& problem,
                    const Eigen::Ref<const Eigen::VectorXd>& z, const ReplayOptions& options) {
  CheckGait(problem, z);
  if (!(options.timestep > 0) || !std::isfinite(options.timestep)) {
    throw std::invalid_argument("timestep must be finite and positive");
  }
  if (options.steps < 1) throw std::invalid_argument("steps must be at least 1");
  Workspace workspace(model, problem);

  ReplayReport report;
  const GaitTrajectory exact = EvaluateGait(problem, z);
  // The work scale of the split tolerance: the mean of W+ and |W-| (W+ = -W- on level ground).
  const double work_scale = 0.5 * (exact.positive_work - exact.negative_work);
  const std::vector<int> sub_steps =
      StanceSubSteps(problem, z, options.timestep, work_scale, options.split_tolerance);
  const StepSimulator simulate(workspace, problem, z, sub_steps, options.timestep);
  int mujoco_warnings = 0;
  const Departures departures = ReplaySteps(simulate, z, options, &report, &mujoco_warnings);
  Summarise(problem, z, exact, sub_steps, options.timestep, &report);
  if (options.floquet) {
    FloquetAnalysis(simulate, z, options.floquet_perturbation, options.neutral_tolerance, &report,
                    &mujoco_warnings);
  }
  report.mujoco_warnings = mujoco_warnings;
  report.warnings = ReplayWarnings(report, departures, options, problem, z, exact, work_scale);
  return report;
}

}  // namespace gaitopt::sim
