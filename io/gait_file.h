// The gait file: a JSON document holding one optimised gait, what produced it, and how well it
// converged. Every later stage (simulation, rendering, figures) reads this file, so its keys are a
// public interface; docs/gait-file.md lists them.
// Thread safety: pure functions of their arguments; a GaitFile is a plain value.
#ifndef GAITOPT_IO_GAIT_FILE_H_
#define GAITOPT_IO_GAIT_FILE_H_

#include <nlohmann/json.hpp>
#include <string>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {

// Version of the gait-file layout; a reader refuses any other.
inline constexpr const char* kGaitSchema = "gaitopt.gait/1";

// What a gait file holds, in memory.
struct GaitFile {
  GaitProblem problem;  // V, D, bounds and the finest N
  GaitLabel gait = GaitLabel::kOther;
  SolveStatus status = SolveStatus::kFailed;
  Eigen::VectorXd decision;  // z at the finest N, reproduces the trajectory exactly
  // Segment starts the gait was judged with, usually none: then z with these restarts is the gait
  // (docs/transcription.md, "Multiple shooting").
  std::vector<MassState> segment_starts;
  double cost = 0;  // exact C at the finest N
  std::optional<double> cost_extrapolated;
  std::optional<double> cost_extrapolated_quadratic;
  std::optional<double> observed_order;  // p of C - C_inf ~ N^-p on the three finest grids
  // C_w's fits (the trajectory holds C_w and |W-|/D at the finest N); C's at the paper's weights.
  std::optional<double> cost_weighted_extrapolated;
  std::optional<double> cost_weighted_extrapolated_quadratic;
  double max_violation = 0;
  GaitTrajectory trajectory;
  GaitFeatures features;
  nlohmann::json solves = nlohmann::json::array();  // one object per grid and start
  // The best converged solve of every grid: knots, cost, and t, F, leg_length at its knots
  // (for convergence plots such as the paper's Fig. 2).
  nlohmann::json grid_solutions = nlohmann::json::array();
  nlohmann::json provenance = nlohmann::json::object();
};

// Collects an optimisation result and its provenance into a gait file.
GaitFile MakeGaitFile(const OptimizeResult& result, nlohmann::json provenance);

// Serialises `gait` (key by key as in docs/gait-file.md).
nlohmann::json GaitFileToJson(const GaitFile& gait);

// Parses and checks a gait file; throws std::runtime_error naming the first missing, mistyped or
// non-finite field, or a schema other than kGaitSchema. The trajectory is recomputed from z and
// must match the stored knots.
GaitFile GaitFileFromJson(const nlohmann::json& json);

// Reads `path`; throws std::runtime_error with the path and the problem.
GaitFile ReadGaitFile(const std::string& path);

// Writes `content` to `path` through a temporary file in the same directory and a rename, so a
// failure never leaves a partial file; throws std::runtime_error naming the path.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace gaitopt

#endif  // GAITOPT_IO_GAIT_FILE_H_
