// What the subcommands that optimise write about a result (private to the CLI): the record of the
// options of a solve, and the gait file with its answer.
#ifndef GAITOPT_APP_GAIT_OUTPUT_H_
#define GAITOPT_APP_GAIT_OUTPUT_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt::cli {

// The problem's and the solver's options, as every output file's provenance records them.
nlohmann::json OptionsJson(const GaitProblem& p, const SolveOptions& o);

// The gait file of `r` (docs/gait-file.md) with "the answer" (AnswerCost) next to the analytic
// optimum (on level ground or the slope's), and `warnings` (OptimizeWarnings).
nlohmann::json GaitJson(const OptimizeResult& r, nlohmann::json provenance,
                        const std::vector<std::string>& warnings);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_GAIT_OUTPUT_H_
