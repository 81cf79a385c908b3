// The exact (unsmoothed) gait of a decision vector: the states at every knot and the leg works.
// Thread safety: EvaluateGait is reentrant.
#ifndef GAITOPT_MODEL_TRAJECTORY_H_
#define GAITOPT_MODEL_TRAJECTORY_H_

#include <Eigen/Core>
#include <vector>

#include "model/problem.h"

namespace gaitopt {

// A gait evaluated exactly: the unsmoothed cost with the work integral split at every zero of the
// leg power, and the states at every knot.
struct GaitTrajectory {
  std::vector<double> time;        // tau_i, i = 0..N (i h on the even grid)
  std::vector<MassState> knots;    // state at tau_i
  std::vector<double> leg_force;   // F_i
  std::vector<double> leg_length;  // L(tau_i)
  std::vector<double> leg_speed;   // L'(tau_i)
  double stance_time = 0;          // tau_s
  double flight_time = 0;          // D/V - tau_s
  MassState takeoff;               // state at the end of stance
  MassState touchdown_next;        // state after the flight, relative to the same foot
  double positive_work = 0;        // integral of [F l']^+
  double negative_work = 0;        // integral of [F l']^- (<= 0)
  double cost = 0;                 // C = muscle_positive_work / D (positive_work / D when rigid)
  double cost_negative = 0;        // |W-| / D = C - sin G on a periodic gait (S2a), the muscle's
  double cost_weighted = 0;        // C_w = (B1 W+ + B2 |W-|) / D (S2c); C at the paper's weights
  // The muscle's works with a series tendon of stiffness k (GaitProblem::tendon_stiffness): the
  // integrals of [F (l' + F'/k)]^+ and ^- over the stance, plus the spring's loading at touchdown,
  // +F_0^2/(2k), and its unloading at liftoff, -F_N^2/(2k). The leg's works where k is infinite.
  // Their sum is the leg's net work: the spring starts and ends the step unloaded.
  double muscle_positive_work = 0;
  double muscle_negative_work = 0;
};

// Integrates the gait z of `problem` exactly (tolerance 1e-12 per interval). With M - 1 segment
// starts s_1..s_{M-1} (M divides N) the integration restarts from s_j at knot j N/M: the gait as
// the multiple-shooting transcription holds it, for stances too unstable for one shot of z.
GaitTrajectory EvaluateGait(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                            const std::vector<MassState>& segment_starts = {});

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_TRAJECTORY_H_
