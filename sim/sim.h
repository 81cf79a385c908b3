// gaitopt sim: replays an optimised gait in MuJoCo 2.2.2, an engine independent of the optimiser's
// integrator, and measures periodicity, work and the stability of the step-to-step map.
// Units m = g = l_max = 1; x forward, y up (MuJoCo's z); positions relative to the stance foot.
// No process-wide mutable state: the Model is shared read-only, everything a replay writes is its
// own (sim/workspace.h), and MuJoCo's process-wide hooks are set once and hold no state.
#ifndef GAITOPT_SIM_SIM_H_
#define GAITOPT_SIM_SIM_H_

#include <atomic>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "sim/model.h"

namespace gaitopt::sim {

// What a replay at the default options reaches on every converged gait (docs/mujoco.md): the
// relative error of MuJoCo's cost against the optimizer's, and the periodicity residual.
constexpr double kWorkAgreement = 1e-6;
constexpr double kPeriodicityAgreement = 1e-8;

struct ReplayOptions {
  // Upper bound on the RK4 step; each grid interval gets a whole number of steps, more where its
  // force changes fast (docs/mujoco.md, "Sub-steps").
  double timestep = 1e-3;
  int steps = 1;  // number of gait steps replayed open loop
  // Set from another thread to abandon the replay: Replay throws Interrupted (optimizer.h) before
  // its next gait step. Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
  bool floquet = true;                 // also compute the Floquet multipliers of the step-to-step map
  double floquet_perturbation = 1e-6;  // central-difference step on the touchdown state
  // Bound on the error of the work's split at one zero of the leg power, relative to the positive
  // work; sets the sub-steps of intervals with a fast-changing force (docs/mujoco.md).
  double split_tolerance = 1e-8;
  // The replay leaves the model's validity where the stance leg is longer than 1 + this, the mass
  // is below the ground, or a touchdown state departs from the periodic one by more than
  // divergence_tolerance (any of y, xdot, ydot; x is placed); each is a warning.
  double leg_length_tolerance = 1e-6;
  double divergence_tolerance = 1e-3;
  // |largest non-trivial multiplier| within this of 1: neutral rather than stable or unstable.
  double neutral_tolerance = 1e-3;
};

// Figures of one replayed step, all measured inside MuJoCo.
struct StepReport {
  MassState touchdown;              // state at the start of the step, relative to its foot
  MassState next_touchdown;         // state at the end of the step, relative to the next foot (x_c + D)
  double periodicity_residual = 0;  // max |next_touchdown - touchdown| over the four components
  double positive_work = 0;         // integral of [F l']^+: MuJoCo's net work split at power zeros
  double negative_work = 0;
  // With a series tendon of stiffness k (GaitProblem::tendon_stiffness), the muscle's works: its
  // power F (l' + F'/k) from MuJoCo's leg speed and the knot forces' slope, split at its zeros, and
  // the spring's loading F_0^2/(2k) at touchdown and unloading -F_N^2/(2k) at liftoff
  // (docs/transcription.md, T13). The leg's works for the rigid leg.
  double muscle_positive_work = 0;
  double muscle_negative_work = 0;
  double cost = 0;            // muscle_positive_work / D (positive_work / D for the rigid leg)
  double max_leg_length = 0;  // over the stance, at every MuJoCo step
  double min_leg_force = 0;
  double min_height = 0;  // of the mass above the ground, over the whole step
};

// Open-loop stability of the step-to-step map from its largest non-trivial |multiplier|.
enum class Stability { kStable, kNeutral, kUnstable };
// "stable", "neutral" or "open-loop unstable".
const char* StabilityName(Stability stability);

struct ReplayReport {
  std::vector<StepReport> steps;
  std::vector<MassState> stance_knots;  // first step: MuJoCo's state at every grid knot
  double periodicity_residual = 0;      // of the first step
  double cost_mujoco = 0;               // of the first step
  double cost_optimizer = 0;            // EvaluateGait's exact cost of the same z
  // |cost_mujoco - cost_optimizer| / cost_optimizer (on a slope, / max(cost_optimizer, |sin G|))
  double work_relative_error = 0;
  // First step: MuJoCo's W+ + W-, and its distance from the lift D sin G (S2a in docs/collisional.md).
  double net_work = 0;
  double net_work_residual = 0;
  // The problem's tendon stiffness (infinity: the rigid leg, whose muscle is the leg), and with a
  // tendon the first step's |muscle's net work - leg's net work|, 0 for a spring that starts and
  // ends the step unloaded (T13).
  double tendon_stiffness = std::numeric_limits<double>::infinity();
  double muscle_net_work_residual = 0;
  double max_leg_length = 0;  // over all steps
  double min_leg_force = 0;   // over all steps
  double min_height = 0;      // over all steps
  // Eigenvalues of d(next touchdown)/d(touchdown) in (x, y, xdot, ydot) with the next foot placed
  // at the body's nominal offset; the first is the trivial 1 of the free horizontal position.
  std::vector<std::complex<double>> floquet_multipliers;
  Eigen::Matrix4d monodromy = Eigen::Matrix4d::Zero();  // that Jacobian, by central differences
  // Largest non-trivial |multiplier|: the factor by which a touchdown perturbation grows per step.
  double growth_per_step = 0;
  Stability stability = Stability::kNeutral;
  // Where the replay leaves the model's validity or the agreement it should reach, in words, each
  // naming the gait step (1-based); empty for a good replay.
  std::vector<std::string> warnings;
  int mujoco_warnings = 0;       // MuJoCo warnings counted in the replay's own mjData (d->warning)
  int timestep_count = 0;        // MuJoCo steps in the first gait step
  double smallest_timestep = 0;  // shortest RK4 step of the stance
};

// Replays gait z of `problem`: stance with the knot forces, flight with F = 0, the foot moved at
// each touchdown to the gait's touchdown geometry. Thread-safe: the replay makes its own mjData and
// its own copy of the model (with the slope's gravity and its RK4 steps) and only reads `model`,
// so replays of one Model on several threads give the reports each gives alone, bit for bit.
ReplayReport Replay(const Model& model, const GaitProblem& problem,
                    const Eigen::Ref<const Eigen::VectorXd>& z, const ReplayOptions& options);

// The mass and leg at one instant of a replay, in world coordinates (the first foot at x = 0).
struct TrajectorySample {
  double time = 0;
  double x = 0, y = 0;  // mass
  double foot_x = 0;    // current (stance) or last foot
  bool stance = false;
  double leg_force = 0;
};

// MuJoCo's states at every RK4 step of `steps` gait steps, each started from the periodic touchdown
// state with its foot at k D (so that unstable gaits do not drift in a picture), for rendering.
// Where `stop` is set, Interrupted before the next gait step. Thread-safe as Replay is.
std::vector<TrajectorySample> SampleGait(const Model& model, const GaitProblem& problem,
                                         const Eigen::Ref<const Eigen::VectorXd>& z, int steps,
                                         double timestep, const std::atomic<bool>* stop = nullptr);

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_SIM_H_
