// Lists of values on the command line: "start:stop:count" (both ends included) or "a,b,c".
#ifndef GAITOPT_APP_RANGES_H_
#define GAITOPT_APP_RANGES_H_

#include <string>
#include <vector>

namespace gaitopt::cli {

// Parses `text` for option `name`; throws UsageError naming the option and the problem.
std::vector<double> ParseValues(const std::string& name, const std::string& text);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_RANGES_H_
