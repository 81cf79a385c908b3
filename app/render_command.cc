// gaitopt render: a gait file off-screen to an MP4, and a stroboscopic PNG.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "app/commands.h"
#include "app/internal.h"
#include "render/render.h"

namespace gaitopt::cli {
namespace {

// The checks of `render` that need no gait, made before its file is read.
void CheckRenderArgs(const RenderArgs& args) {
  if (args.steps < 1 || args.steps > 1000) {
    throw UsageError("--steps = " + std::to_string(args.steps) + ": must be in [1, 1000]");
  }
  if (!std::isfinite(args.slowmo) || args.slowmo < 0) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", args.slowmo);
    throw UsageError("--slowmo = " + std::string(value) + ": must be finite and positive (0: per gait)");
  }
  if (args.camera != "follow" && args.camera != "fixed")
    throw UsageError("--camera " + args.camera + ": must be follow or fixed");
  CheckWritable(args.output);
  CheckWritable(args.still);
  if (render::FindOnPath("ffmpeg").empty())
    throw UsageError("ffmpeg not found on PATH (Debian package ffmpeg)");
}

}  // namespace

std::string RenderGait(const RenderArgs& args, const GaitFile& gait) {
  CheckRenderArgs(args);
  const auto model = LoadModel(args.model);
  const render::Caption caption = CaptionOf(GaitLabelName(gait.gait), gait.problem, gait.cost,
                                            gait.cost_extrapolated, gait.cost_extrapolated_quadratic);
  render::VideoOptions video;
  video.width = args.width;
  video.height = args.height;
  video.fps = args.fps;
  video.slowmo = args.slowmo;
  video.steps = args.steps;
  video.follow = args.camera == "follow";
  video.progress = FrameProgress(args.output);
  video.stop = args.stop;
  const double stance_time = gait.decision[DecisionLayout::stance_time(gait.problem.intervals)];
  const double slowmo =
      args.slowmo > 0 ? args.slowmo : render::DefaultSlowmo(gait.problem, stance_time, args.steps, args.fps);
  int frames = 0;
  try {
    frames = render::RenderVideo(*model, gait.problem, gait.decision, caption, video, args.output);
    if (!args.still.empty()) {
      render::StillOptions still;
      still.width = args.width;
      still.height = args.height;
      render::RenderStill(*model, gait.problem, gait.decision, caption, still, args.still);
    }
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  char line[240];
  std::snprintf(line, sizeof line,
                "%d frames, %dx%d at %d fps, slow motion %g s per time unit (%.2f s); overlay %s %.6f",
                frames, args.width, args.height, args.fps, slowmo,
                (frames - 1) / static_cast<double>(args.fps), caption.cost_source.c_str(), caption.cost);
  return args.output + ": " + line + (args.still.empty() ? "" : ", still " + args.still);
}

int RunRender(const RenderArgs& args) {
  CheckRenderArgs(args);
  std::cout << RenderGait(args, ReadGait(args.gait_file)) << "\n";
  return kExitOk;
}

}  // namespace gaitopt::cli
