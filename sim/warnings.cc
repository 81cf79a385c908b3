// The replay's warnings in words (docs/mujoco.md, "Warnings").
#include "sim/warnings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

// Warnings with the gait step (0-based) they name, to be sorted by it.
class Notes {
 public:
  template <class... Args>
  void Add(int step, const char* fmt, Args... args) {
    char line[320];
    std::snprintf(line, sizeof line, fmt, step + 1, args...);
    notes_.emplace_back(step, line);
  }

  std::vector<std::string> InStepOrder() {
    std::stable_sort(notes_.begin(), notes_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> out;
    for (auto& n : notes_) out.push_back(std::move(n.second));
    return out;
  }

 private:
  std::vector<std::pair<int, std::string>> notes_;
};

void DepartureNotes(const ReplayReport& r, const Departures& d, const ReplayOptions& o, Notes& notes) {
  if (d.divergence_step >= 0) {
    notes.Add(d.divergence_step,
              "step %d: the touchdown state departs from the periodic orbit by %.2g (> %g; %.3g at the last "
              "touchdown): the open-loop replay diverges, and the steps from here on are not the gait",
              d.divergence, o.divergence_tolerance, d.last_deviation);
  }
  if (d.long_leg_step >= 0) {
    notes.Add(d.long_leg_step,
              "step %d: the stance leg is longer than l_max = 1 (by %.2g): outside the model",
              r.steps[d.long_leg_step].max_leg_length - 1);
  }
  if (d.below_ground_step >= 0) {
    notes.Add(d.below_ground_step, "step %d: the mass goes below the ground (height %.3g): outside the model",
              r.steps[d.below_ground_step].min_height);
  }
}

}  // namespace

void Departures::Touchdown(int step, const MassState& touchdown, const MassState& periodic,
                           double tolerance) {
  last_deviation = std::max({std::abs(touchdown.y - periodic.y), std::abs(touchdown.xdot - periodic.xdot),
                             std::abs(touchdown.ydot - periodic.ydot)});
  if (divergence_step < 0 && last_deviation > tolerance) {
    divergence_step = step;
    divergence = last_deviation;
  }
}

void Departures::Step(int step, const StepReport& s, double leg_length_tolerance) {
  if (long_leg_step < 0 && s.max_leg_length > 1 + leg_length_tolerance) long_leg_step = step;
  if (below_ground_step < 0 && s.min_height < 0) below_ground_step = step;
}

std::vector<std::string> ReplayWarnings(const ReplayReport& r, const Departures& departures,
                                        const ReplayOptions& o, const GaitProblem& problem,
                                        const Eigen::Ref<const Eigen::VectorXd>& z, const GaitTrajectory& g,
                                        double work_scale) {
  Notes notes;
  DepartureNotes(r, departures, o, notes);
  // The agreement a replay at the default step reaches on every converged gait (docs/mujoco.md).
  const double optimizer_residual =
      std::max({std::abs(g.touchdown_next.x - z[L::kX0] - problem.step_length),
                std::abs(g.touchdown_next.y - z[L::kY0]), std::abs(g.touchdown_next.xdot - z[L::kXdot0]),
                std::abs(g.touchdown_next.ydot - z[L::kYdot0])});
  const bool gait_misses = optimizer_residual > kPeriodicityAgreement;
  if (r.work_relative_error > kWorkAgreement && !gait_misses) {
    notes.Add(
        0,
        "step %d: the work agrees with the optimizer to %.2g only (> %g): timestep %g is too coarse for "
        "this gait",
        r.work_relative_error, kWorkAgreement, o.timestep);
  }
  if (r.net_work_residual > kWorkAgreement * std::max(work_scale, 1e-300) && !gait_misses) {
    notes.Add(0, "step %d: the net leg work %.9g misses the lift D sin G = %.9g by %.2g", r.net_work,
              problem.step_length * std::sin(problem.slope), r.net_work_residual);
  }
  if (r.periodicity_residual > kPeriodicityAgreement) {
    if (gait_misses) {
      notes.Add(
          0,
          "step %d: periodicity residual %.2g; the optimizer's own single shot of z misses by %.2g: z is "
          "not periodic by itself (a gait held with segment_starts is not, docs/transcription.md)",
          r.periodicity_residual, optimizer_residual);
    } else {
      notes.Add(0, "step %d: periodicity residual %.2g (> %g): timestep %g is too coarse for this gait",
                r.periodicity_residual, kPeriodicityAgreement, o.timestep);
    }
  }
  std::vector<std::string> warnings = notes.InStepOrder();
  if (r.mujoco_warnings > 0) {
    warnings.push_back("MuJoCo raised " + std::to_string(r.mujoco_warnings) + " warning(s)");
  }
  return warnings;
}

}  // namespace gaitopt::sim
