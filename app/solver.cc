#include "app/solver.h"

#include "app/commands.h"
#ifdef GAITOPT_HAVE_IPOPT
#include "solvers/ipopt/ipopt_solver.h"
#endif

namespace gaitopt::cli {

namespace {

#ifdef GAITOPT_HAVE_IPOPT
// IPOPT with the user's own options, each checked against IPOPT's registry.
std::shared_ptr<const ExternalSolver> Ipopt(const std::vector<std::string>& ipopt_options) {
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
  return IpoptSolver(ipopt);
}
#endif

}  // namespace

void SetSolver(const std::string& name, const std::vector<std::string>& ipopt_options,
               SolveOptions& options) {
  if (name == "slsqp") {
    if (!ipopt_options.empty())
      throw UsageError("--ipopt-option " + ipopt_options.front() + ": needs --solver ipopt or auto");
    options.solver = nullptr;
    return;
  }
#ifdef GAITOPT_HAVE_IPOPT
  // auto: IPOPT for every solve, SLSQP where it fails on a grid of at most
  // slsqp_fallback_max_intervals (docs/optimizing.md, "Solvers").
  if (name == "ipopt" || name == "auto") {
    options.solver = Ipopt(ipopt_options);
    return;
  }
  throw UsageError("--solver " + name + ": unknown solver (auto, slsqp or ipopt)");
#else
  if (name == "auto") {
    if (!ipopt_options.empty())
      throw UsageError("--ipopt-option " + ipopt_options.front() + ": this build has no IPOPT");
    options.solver = nullptr;
    return;
  }
  if (name == "ipopt")
    throw UsageError(
        "--solver ipopt: this build has no IPOPT (install coinor-libipopt-dev, configure with "
        "-DGAITOPT_IPOPT=ON)");
  throw UsageError("--solver " + name + ": unknown solver (this build has auto and slsqp)");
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
