// Private to optimize/: helpers its files share.
#ifndef GAITOPT_OPTIMIZE_INTERNAL_H_
#define GAITOPT_OPTIMIZE_INTERNAL_H_

#include <optional>
#include <vector>

#include "analytic/collisional.h"
#include "model/problem.h"

namespace gaitopt {

// The last three costs differ by less than 1e-9 (relative): a series that no longer changes
// (impulsive running, exact at any N) has no order to observe.
bool LastThreeAreFlat(const std::vector<double>& costs);

// The collisional gaits of (V, D), whose least cost bounds every grid's C from below (the limit
// F_max -> infinity of the paper's problem); none where tension is allowed, (V, D) has none, or on
// a slope (the level-ground formulas).
std::optional<CollisionalGaits> LeastWorkLimit(const GaitProblem& p);

}  // namespace gaitopt

#endif  // GAITOPT_OPTIMIZE_INTERNAL_H_
