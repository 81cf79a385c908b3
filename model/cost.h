// The cost terms (docs/collisional.md, "Muscle-work weights"): the paper's C = W+ / D (eq. 3) and
// the weighted C_w = (B1 W+ + B2 |W-|) / D, each in the one form its callers need.
// Thread safety: pure functions.
#ifndef GAITOPT_MODEL_COST_H_
#define GAITOPT_MODEL_COST_H_

#include "model/problem.h"

namespace gaitopt {

// C_w from the two works per distance, C+ = W+ / D and C- = |W-| / D: B1 C+ + B2 C-.
inline double WeightedCost(const GaitProblem& problem, double positive_cost, double negative_cost) {
  return problem.positive_work_weight * positive_cost + problem.negative_work_weight * negative_cost;
}

// C_w from the positive work W+ and the net work W = W+ + W- of one step over `distance`: since
// |W-| = W+ - W, C_w = ((B1 + B2) W+ - B2 W) / distance. The form of the smoothed transcriptions,
// which integrate W+ and know W as the stance's energy change; with distance 1 and W = sin G per
// distance, the periodic gait's C_w = (B1 + B2) C - B2 sin G of the analytic gaits.
inline double WeightedCostFromNetWork(double positive_work_weight, double negative_work_weight,
                                      double positive_work, double net_work, double distance) {
  return ((positive_work_weight + negative_work_weight) * positive_work - negative_work_weight * net_work) /
         distance;
}

// The energy F^2/(2k) of a series tendon of compliance 1/k at force F (docs/transcription.md, "The
// series tendon", T13): the muscle's work loading it from 0 at touchdown (positive) and unloading it at
// liftoff (negative); 0 for the rigid leg. Its derivative in F is F/k.
inline double TendonEnergy(double force, double compliance) {
  return 0.5 * force * force * compliance;
}

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_COST_H_
