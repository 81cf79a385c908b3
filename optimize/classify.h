// The label of a solved gait, from features measured on its finest-grid trajectory
// (docs/transcription.md, "Classification"). Thread safety: a pure function.
#ifndef GAITOPT_OPTIMIZE_CLASSIFY_H_
#define GAITOPT_OPTIMIZE_CLASSIFY_H_

#include "model/gait_label.h"
#include "model/problem.h"
#include "model/trajectory.h"

namespace gaitopt {

// Features a classification rests on, all measured on the finest-grid trajectory.
struct GaitFeatures {
  double flight_fraction = 0;    // t_f / (D/V)
  double stance_fraction = 0;    // tau_s / (D/V)
  double pendular_fraction = 0;  // share of the stance time in intervals with |L'| < 0.02 at both knots
  double peak_force = 0;         // max F_i
  int force_pulses = 0;          // maximal runs of knots with F_i above 5% of the peak
  GaitLabel label = GaitLabel::kOther;
};
GaitFeatures ClassifyGait(const GaitProblem& problem, const GaitTrajectory& trajectory);

}  // namespace gaitopt

#endif  // GAITOPT_OPTIMIZE_CLASSIFY_H_
