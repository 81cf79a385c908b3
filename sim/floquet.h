// Private to sim/: the monodromy matrix of the step-to-step map and its Floquet multipliers.
#ifndef GAITOPT_SIM_FLOQUET_H_
#define GAITOPT_SIM_FLOQUET_H_

#include "sim/sim.h"
#include "sim/step.h"

namespace gaitopt::sim {

// Fills report->monodromy (central differences of the one-step map at the periodic touchdown state
// of z, step `perturbation`), floquet_multipliers (the trivial one first, then by decreasing
// modulus), growth_per_step and stability (neutral within neutral_tolerance of 1). Adds the
// MuJoCo warnings of its eight steps to *warnings.
void FloquetAnalysis(const StepSimulator& step, const Eigen::Ref<const Eigen::VectorXd>& z,
                     double perturbation, double neutral_tolerance, ReplayReport* report, int* warnings);

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_FLOQUET_H_
