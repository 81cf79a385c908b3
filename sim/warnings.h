// Private to sim/: where a replay leaves the model's validity or misses the agreement it should
// reach, in words (docs/mujoco.md, "Warnings").
#ifndef GAITOPT_SIM_WARNINGS_H_
#define GAITOPT_SIM_WARNINGS_H_

#include <string>
#include <vector>

#include "sim/sim.h"

namespace gaitopt::sim {

// The first gait step (0-based) at which a replay leaves the model's validity, per kind (-1: never).
struct Departures {
  int long_leg_step = -1, below_ground_step = -1, divergence_step = -1;
  double divergence = 0;      // the touchdown's distance from the periodic one at divergence_step
  double last_deviation = 0;  // that distance at the last touchdown

  // Notes the touchdown `touchdown` of gait step `step` (steps + 1 for the arrival after the last).
  void Touchdown(int step, const MassState& touchdown, const MassState& periodic, double tolerance);
  // Notes the stance and flight of gait step `step`.
  void Step(int step, const StepReport& s, double leg_length_tolerance);
};

// The replay's warnings, each naming the first gait step (1-based) where it happened, in step
// order, then MuJoCo's own count if any. `exact` is EvaluateGait of z, `work_scale` the mean of its
// W+ and |W-|; `r` is the finished report but for its warnings.
std::vector<std::string> ReplayWarnings(const ReplayReport& r, const Departures& departures,
                                        const ReplayOptions& options, const GaitProblem& problem,
                                        const Eigen::Ref<const Eigen::VectorXd>& z,
                                        const GaitTrajectory& exact, double work_scale);

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_WARNINGS_H_
