// What `render` and `run` share of a video: its caption and its progress line.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "app/internal.h"

namespace gaitopt::cli {

// The video overlay's caption: the gait and "the answer" (AnswerCost) with its source.
render::Caption CaptionOf(const std::string& gait, const GaitProblem& problem, const CostAnswer& answer) {
  return {gait, problem.speed, problem.step_length, answer.value, answer.source};
}

CostAnswer AnswerOfGaitFile(const GaitFile& gait) {
  AnswerInputs in;
  in.finest_cost = gait.cost;
  in.even_grid = gait.problem.end_refinement == 0;
  for (const nlohmann::json& g : gait.grid_solutions) {
    if (!g.contains("knots") || !g.contains("cost")) continue;
    GaitProblem p = gait.problem;
    p.intervals = g["knots"].get<int>();
    in.sizes.push_back(p.grid_size());
    in.knots.push_back(p.intervals);
    in.costs.push_back(g["cost"].get<double>());
  }
  const bool series =
      !in.costs.empty() && gait.grid_solutions.back()["knots"].get<int>() == gait.problem.intervals;
  const GaitProblem& p = gait.problem;
  double peak = 0;
  for (const double f : gait.trajectory.leg_force) peak = std::max(peak, f);
  if (peak >= (1 - 1e-5) * p.force_max)
    in.force_bound = AnswerInputs::ActiveBound{"--force-max", p.force_max, peak, {}};
  if (std::abs(gait.trajectory.stance_time - p.min_stance) <= 1e-9)
    in.stance_bound =
        AnswerInputs::ActiveBound{"--min-stance", p.min_stance, gait.trajectory.stance_time, {}};
  if (series) return AnswerFromSeries(in);
  return AnswerCost(gait.cost, gait.cost_extrapolated, gait.cost_extrapolated_quadratic);
}

// Progress of a video on stderr: a line redrawn in place on a terminal, a plain line every 10 %
// otherwise (from 10 %: the first frames also make the GL contexts, and their rate misleads).
std::function<void(int, int)> FrameProgress(const std::string& name) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);
  return [name, t0, tty, last_decile = 0](int done, int total) mutable {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double fps = s > 0 ? done / s : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "%s: %d/%d frames, %.1f frames/s, ETA %.0f s", name.c_str(), done, total,
                  fps, fps > 0 ? (total - done) / fps : 0.0);
    if (tty) {
      std::cerr << "\r" << line << (done == total ? "\n" : " ") << std::flush;
    } else if (done == total || done * 10 / total != last_decile) {
      last_decile = done * 10 / total;
      std::cerr << line << "\n";
    }
  };
}

SigpipeIgnored::SigpipeIgnored() : previous_(std::signal(SIGPIPE, SIG_IGN)) {}
SigpipeIgnored::~SigpipeIgnored() {
  if (previous_ != SIG_ERR) std::signal(SIGPIPE, previous_);
}

}  // namespace gaitopt::cli
