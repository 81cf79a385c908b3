// Private to app/: the rows of `gaitopt choose` and what is summarised of them (choose_command.cc,
// choose_summary.cc).
#ifndef GAITOPT_APP_CHOOSE_H_
#define GAITOPT_APP_CHOOSE_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "optimize/optimize.h"

namespace gaitopt::cli {

// One speed: its free-step optimum and the analytic free step's choice.
struct ChooseRow {
  double speed = 0;
  OptimizeResult result;
  std::optional<FreeStepGaits> analytic;
  std::string gait_file;  // relative to the output directory; empty where the solve did not converge
};

// The human references the figure and the summary compare with: the preferred step length grows
// as V^0.42 (Grieve 1968, as Kuo 2001 uses it), and people change from walking to running near a
// Froude number V^2 = 0.5 (Alexander 1989; Kram, Domingo & Ferris 1997).
constexpr double kHumanStepExponent = 0.42;
constexpr double kHumanTransitionSpeed = 0.70710678118654752;  // sqrt(0.5)

// choose.json: the transitions of the chosen gait (optimised: between the neighbouring speeds where
// the label changes; analytic: bisected between the neighbouring speeds where the analytic choice
// changes), the walking exponent fitted to the optimised and the analytic D*, and the provenance.
nlohmann::json ChooseSummary(const std::vector<ChooseRow>& rows, const GaitProblem& base,
                             const ChooseArgs& args, const std::string& solver,
                             const std::string& command_line);
// The summary's lines on stdout.
void PrintChoose(const nlohmann::json& summary, const std::string& out_dir);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_CHOOSE_H_
