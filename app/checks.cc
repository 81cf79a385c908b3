// The argument checks more than one subcommand makes: output paths, grids, refinement, threads,
// the map's ranges. Each throws UsageError naming the flag, before any work is done.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <thread>

#include "app/commands.h"
#include "app/internal.h"
#include "app/ranges.h"
#include "io/gait_file.h"

namespace gaitopt::cli {

namespace fs = std::filesystem;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string Num(const std::optional<double>& v) {
  return v ? Num(*v) : "";
}
std::string Precise(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}
std::string Precise(const std::optional<double>& v) {
  return v ? Precise(*v) : "";
}

void CheckSpeeds(const std::vector<double>& v, const char* name) {
  for (double x : v) {
    if (!(x > 0)) throw UsageError(std::string(name) + ": speed " + Num(x) + " must be positive");
  }
}
void CheckSteps(const std::vector<double>& v, const char* name) {
  for (double x : v) {
    if (!(x > 0 && x < 2)) throw UsageError(std::string(name) + ": step " + Num(x) + " must lie in (0, 2)");
  }
}

// Refuses an output path whose directory is missing or not writable, before any work is done.
void CheckWritable(const std::string& path) {
  if (path.empty()) return;
  if (fs::is_directory(path)) throw UsageError(path + ": output path is a directory");
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(dir)) throw UsageError(path + ": directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw UsageError(path + ": directory " + dir.string() + " is not writable");
}

void WriteOutput(const std::string& path, const std::string& text) {
  try {
    WriteFileAtomically(path, text);
  } catch (const std::runtime_error& e) {
    throw EnvironmentError(e.what());  // the folder was checked before the work: it changed since
  }
}

void CheckOutputDir(const std::string& dir, const std::string& probe) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw UsageError(dir + ": cannot create output directory");
  CheckWritable(probe);
}

void CheckSolveArgs(const std::vector<int>& knots, int starts) {
  if (knots.empty()) throw UsageError("--knots: at least one grid size is needed");
  for (int n : knots) {
    if (n < 2) throw UsageError("--knots: N = " + std::to_string(n) + " must be at least 2");
    if (n > 4096) throw UsageError("--knots: N = " + std::to_string(n) + " is above the supported 4096");
  }
  for (size_t g = 1; g < knots.size(); ++g) {
    if (knots[g] <= knots[g - 1]) {
      throw UsageError(
          "--knots: N = " + std::to_string(knots[g]) +
          (knots[g] == knots[g - 1] ? " repeats" : " follows N = " + std::to_string(knots[g - 1])) +
          ": the grids must increase, each given once");
    }
  }
  if (starts < 1) throw UsageError("--starts = " + std::to_string(starts) + ": must be at least 1");
}

void CheckRefineArgs(double refine, int max_knots, const std::vector<int>& knots) {
  if (!(refine >= 0 && refine < 1)) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", refine);
    throw UsageError(std::string("--refine = ") + value + ": must be in [0, 1)");
  }
  if (max_knots < 2 || max_knots > 4096)
    throw UsageError("--max-knots = " + std::to_string(max_knots) + ": must be in [2, 4096]");
  // Refinement adds grids above the finest of --knots up to --max-knots: one below it would stop
  // the refinement before it starts, unasked. Without refinement --max-knots is not used.
  if (refine > 0 && !knots.empty() && max_knots < knots.back()) {
    throw UsageError("--max-knots = " + std::to_string(max_knots) +
                     " is below the finest grid of --knots, N = " + std::to_string(knots.back()) +
                     ": raise --max-knots to at least " + std::to_string(knots.back()) +
                     ", or set --refine 0");
  }
}

int Jobs(int requested) {
  if (requested < 0 || requested > kMaxJobs)
    throw UsageError("--jobs = " + std::to_string(requested) + ": must lie in 0.." +
                     std::to_string(kMaxJobs) + " (0: all cores)");
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

std::pair<std::vector<double>, std::vector<double>> MapRanges(const std::string& speeds_text,
                                                              const std::string& steps_text,
                                                              const char* speeds_name,
                                                              const char* steps_name) {
  std::vector<double> speeds = ParseIncreasing(speeds_name, speeds_text);
  std::vector<double> steps = ParseIncreasing(steps_name, steps_text);
  CheckSpeeds(speeds, speeds_name);
  CheckSteps(steps, steps_name);
  // The closed-form walk's arc time needs V above about D/30 (docs/collisional.md); D/25 keeps a
  // margin for the cells' comparison.
  for (double v : speeds) {
    for (double d : steps) {
      if (v < d / 25)
        throw UsageError(std::string(speeds_name) + ": V = " + Num(v) + " is below D/25 for D = " + Num(d));
    }
  }
  return {std::move(speeds), std::move(steps)};
}

}  // namespace gaitopt::cli
