#include "app/solver.h"

#include "app/commands.h"
#ifdef GAITOPT_HAVE_IPOPT
#include "solvers/ipopt/ipopt_solver.h"
#endif

namespace gaitopt::cli {

void SetSolver(const std::string& name, const std::vector<std::string>& ipopt_options,
               SolveOptions& options) {
  if (name == "slsqp") {
    if (!ipopt_options.empty())
      throw UsageError("--ipopt-option " + ipopt_options.front() + ": needs --solver ipopt");
    options.solver = nullptr;
    return;
  }
#ifdef GAITOPT_HAVE_IPOPT
  if (name == "ipopt") {
    IpoptOptions ipopt;
    for (const std::string& setting : ipopt_options) {
      const size_t equals = setting.find('=');
      if (equals == std::string::npos || equals == 0)
        throw UsageError("--ipopt-option " + setting + ": expected NAME=VALUE");
      const std::string key = setting.substr(0, equals), value = setting.substr(equals + 1);
      const std::string problem = CheckIpoptOption(key, value);
      if (!problem.empty()) throw UsageError("--ipopt-option " + problem);
      ipopt.extra.emplace_back(key, value);
    }
    options.solver = IpoptSolver(ipopt);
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
