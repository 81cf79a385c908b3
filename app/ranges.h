// Lists of values on the command line: "start:stop:count" (both ends included) or "a,b,c".
#ifndef GAITOPT_APP_RANGES_H_
#define GAITOPT_APP_RANGES_H_

#include <string>
#include <utility>
#include <vector>

namespace gaitopt::cli {

// Parses `text` for option `name`; throws UsageError naming the option and the problem.
std::vector<double> ParseValues(const std::string& name, const std::string& text);

// ParseValues for a sweep's axis (map's --speeds, --step-lengths, --curve-steps; run's --map-speeds,
// --map-steps): the values must be increasing, a repeated one being solved twice for nothing.
// Throws UsageError naming the option and the value repeated or out of order.
std::vector<double> ParseIncreasing(const std::string& name, const std::string& text);

// A range of step lengths "A:B" for option `name` (--free-step): 0 < A < B < 2. Throws UsageError
// naming the option and the problem.
std::pair<double, double> ParseStepRange(const std::string& name, const std::string& text);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_RANGES_H_
