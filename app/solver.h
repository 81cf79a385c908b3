// The --solver flag of optimize, map and run: the paper's SLSQP, or IPOPT on the sparse form where
// this build has it (configure option GAITOPT_IPOPT).
#ifndef GAITOPT_APP_SOLVER_H_
#define GAITOPT_APP_SOLVER_H_

#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt::cli {

// Sets options.solver from a --solver value, "slsqp" (null: the paper's path) or "ipopt". Throws
// UsageError, naming the value and the solvers this build has, for any other.
// `ipopt_options` are IPOPT's own options as NAME=VALUE (--ipopt-option), each checked against
// IPOPT's registry; they need --solver ipopt.
void SetSolver(const std::string& name, const std::vector<std::string>& ipopt_options, SolveOptions& options);
// The name recorded in gait files and maps: "slsqp" or the external solver's.
std::string SolverName(const SolveOptions& options);
// IPOPT's version where this build has it, else empty.
std::string IpoptVersion();

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_SOLVER_H_
