// Running the helper programs gaitopt calls (the matplotlib figure scripts) without a shell.
#ifndef GAITOPT_APP_SUBPROCESS_H_
#define GAITOPT_APP_SUBPROCESS_H_

#include <string>
#include <vector>

namespace gaitopt::cli {

// Runs argv[0] (a path) with the arguments `argv` and waits for it; returns its exit status, or
// 128 + the signal that ended it. No shell is involved, so no name is read as shell syntax (pass
// "--" before names that may start with '-'). Throws EnvironmentError if the program cannot be started.
int RunProgram(const std::vector<std::string>& argv);

// Runs the shipped figure script scripts/`script` (DataPath) on the output folder `dir` with
// Debian's python3 and says so ("  wrote DIR/FIGURE"); EnvironmentError where it fails.
void DrawFigure(const std::string& script, const std::string& dir, const std::string& figure);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_SUBPROCESS_H_
