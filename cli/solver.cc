#include "cli/solver.h"

#include "cli/commands.h"
#ifdef GAITOPT_HAVE_IPOPT
#include "ipopt/ipopt_solver.h"
#endif

namespace gaitopt::cli {

void SetSolver(const std::string& name, SolveOptions& options) {
  if (name == "slsqp") {
    options.solver = nullptr;
    return;
  }
#ifdef GAITOPT_HAVE_IPOPT
  if (name == "ipopt") {
    options.solver = IpoptSolver();
    return;
  }
  throw UsageError("--solver " + name + ": unknown solver (slsqp or ipopt)");
#else
  if (name == "ipopt")
    throw UsageError(
        "--solver ipopt: this build has no IPOPT (install coinor-libipopt-dev, configure with "
        "-DGAITOPT_IPOPT=ON)");
  throw UsageError("--solver " + name + ": unknown solver (this build has slsqp only)");
#endif
}

std::string SolverName(const SolveOptions& options) {
  return options.solver ? options.solver->name : "slsqp";
}

std::string IpoptVersion() {
#ifdef GAITOPT_HAVE_IPOPT
  return gaitopt::IpoptVersion();
#else
  return "";
#endif
}

}  // namespace gaitopt::cli
