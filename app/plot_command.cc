// gaitopt plot: one gait's leg force, leg length and leg power over one step, on every grid of its
// file. The drawing is scripts/fig2_profiles.py (matplotlib); this file checks the input, runs the
// script without a shell and moves its image into place.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/internal.h"
#include "app/resources.h"
#include "app/subprocess.h"
#include "io/gait_file.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// Image sizes the plot accepts [pixels]: below, the labels overlap; above, matplotlib's buffers
// grow past a gigabyte.
constexpr int kMinPixels = 100;
constexpr int kMaxPixels = 10000;

// Checks what the script reads of every grid solution: arrays t, F, leg_length (and leg_speed,
// where stored) of one length at least 2, and the scalars knots, cost, stance_time.
void CheckGridSolutions(const std::string& path, const nlohmann::json& grids) {
  if (grids.empty()) throw UsageError(path + ": no converged grid in 'grid_solutions' to plot");
  for (size_t k = 0; k < grids.size(); ++k) {
    const nlohmann::json& g = grids[k];
    const std::string where = path + ": grid_solutions[" + std::to_string(k) + "]";
    if (!g.is_object()) throw UsageError(where + " is not an object");
    if (!g.contains("knots") || !g["knots"].is_number_integer())
      throw UsageError(where + ": no integer 'knots'");
    for (const char* key : {"cost", "stance_time"}) {
      if (!g.contains(key) || !g[key].is_number()) throw UsageError(where + ": no number '" + key + "'");
    }
    const size_t n = g.contains("t") && g["t"].is_array() ? g["t"].size() : 0;
    if (n < 2) throw UsageError(where + ": 't' must be an array of at least 2 knot times");
    // leg_speed is absent in files older than it (the script then draws no power for that grid).
    for (const char* key : {"t", "F", "leg_length", "leg_speed"}) {
      const bool optional = std::string(key) == "leg_speed";
      if (optional && !g.contains(key)) continue;
      if (!g.contains(key) || !g[key].is_array() || g[key].size() != n)
        throw UsageError(where + ": '" + key + "' must be an array of " + std::to_string(n) +
                         " numbers, as 't'");
      for (const nlohmann::json& v : g[key]) {
        if (!v.is_number()) throw UsageError(where + ": '" + key + "' holds a value that is not a number");
      }
    }
  }
}

}  // namespace

int RunPlot(const PlotArgs& args) {
  const std::string extension = fs::path(args.output).extension().string();
  if (extension != ".png" && extension != ".svg" && extension != ".pdf")
    throw UsageError("-o " + args.output + ": the image name must end in .png, .svg or .pdf");
  for (const auto& [name, value] : {std::pair{"--width", args.width}, std::pair{"--height", args.height}}) {
    if (value < kMinPixels || value > kMaxPixels)
      throw UsageError(std::string(name) + " = " + std::to_string(value) + ": must lie in " +
                       std::to_string(kMinPixels) + ".." + std::to_string(kMaxPixels) + " pixels");
  }
  CheckWritable(args.output);
  const GaitFile gait = ReadGait(args.gait_file);
  CheckGridSolutions(args.gait_file, gait.grid_solutions);
  const std::string script = DataPath("scripts/fig2_profiles.py");
  if (!fs::is_regular_file(script)) throw EnvironmentError(script + ": the plot script is missing");

  // The script writes a temporary name in the output's directory (same extension: matplotlib
  // picks the format by it); a rename puts it in place, so a failure leaves no partial image.
  const fs::path output(args.output);
  const fs::path tmp =
      output.parent_path() / (output.stem().string() + ".tmp" + std::to_string(::getpid()) + extension);
  const int status =
      RunProgram({GAITOPT_PYTHON, script, "--grids", "all", "--power", "--width", std::to_string(args.width),
                  "--height", std::to_string(args.height), "--", tmp.string(), args.gait_file});
  std::error_code ec;
  if (status != 0 || !fs::is_regular_file(tmp)) {
    fs::remove(tmp, ec);
    throw EnvironmentError("the plot script " + script + " failed (exit status " + std::to_string(status) +
                           ")");
  }
  fs::rename(tmp, output, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw EnvironmentError(args.output + ": cannot write (" + ec.message() + ")");
  }
  std::string knots;
  for (const nlohmann::json& g : gait.grid_solutions)
    knots += (knots.empty() ? "" : ", ") + g["knots"].dump();
  std::cout << args.output << ": " << GaitLabelName(gait.gait) << " at V = " << gait.problem.speed
            << ", D = " << gait.problem.step_length << "; " << gait.grid_solutions.size() << " grid"
            << (gait.grid_solutions.size() > 1 ? "s" : "") << " (N = " << knots << "); " << args.width << "x"
            << args.height << " pixels\n";
  return kExitOk;
}

}  // namespace gaitopt::cli
