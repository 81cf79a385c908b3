#include "app/provenance.h"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <nlopt.hpp>

#include "app/solver.h"
#include "build_info.h"
#include "sim/sim.h"

namespace gaitopt::cli {

nlohmann::json LibraryVersions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt::version(major, minor, bugfix);
  const auto dotted = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  nlohmann::json versions = {
      {"gaitopt", GAITOPT_VERSION},
      {"nlopt", dotted(major, minor, bugfix)},
      {"eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"boost", dotted(BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)},
      {"nlohmann_json",
       dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"cli11", CLI11_VERSION},
      {"mujoco", sim::MujocoVersion()},
      {"compiler", GAITOPT_COMPILER},
  };
  if (!IpoptVersion().empty()) versions["ipopt"] = IpoptVersion();
  return versions;
}

nlohmann::json MakeProvenance(const std::string& command, nlohmann::json options) {
  return {{"command", command},
          {"options", std::move(options)},
          {"versions", LibraryVersions()},
          {"git_revision", GAITOPT_GIT_REVISION}};
}

}  // namespace gaitopt::cli
