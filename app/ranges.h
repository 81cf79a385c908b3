// Lists of values on the command line: "start:stop:count" (both ends included) or "a,b,c".
#ifndef GAITOPT_APP_RANGES_H_
#define GAITOPT_APP_RANGES_H_

#include <string>
#include <vector>

namespace gaitopt::cli {

// Parses `text` for option `name`; throws UsageError naming the option and the problem.
std::vector<double> ParseValues(const std::string& name, const std::string& text);

// ParseValues for a sweep's axis (map's --speeds, --step-lengths, --curve-steps; run's --map-speeds,
// --map-steps): the values must be increasing, a repeated one being solved twice for nothing.
// Throws UsageError naming the option and the value repeated or out of order.
std::vector<double> ParseIncreasing(const std::string& name, const std::string& text);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_RANGES_H_
