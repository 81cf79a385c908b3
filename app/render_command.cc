// gaitopt render: a gait file off-screen to an MP4, and a stroboscopic PNG.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "app/commands.h"
#include "app/internal.h"
#include "render/render.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// The checks of `render` that need no gait, made before its file is read.
void CheckRenderArgs(const RenderArgs& args) {
  // render writes an MP4 under the name -o gives: a name that says otherwise (.png, .avi) or none
  // at all would leave an MP4 misnamed, or fail after every frame is rendered.
  if (args.output.empty())
    throw UsageError("-o/--output is empty: render writes an MP4, give its name (*.mp4)");
  std::string extension = fs::path(args.output).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".mp4") {
    throw UsageError("-o/--output " + args.output +
                     ": render writes an MP4, the name must end in .mp4 (--still writes a PNG)");
  }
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
  CheckFfmpeg();
}

// The checks render::RenderVideo and RenderStill make of their input (render/renderer.cc), made
// here first with the same messages: what they throw afterwards is then the environment's (ffmpeg,
// OSMesa, the disk), not bad input.
void CheckVideo(const sim::Model& model, const RenderArgs& args, const GaitProblem& problem,
                double stance_time) {
  try {
    render::CheckFrameSize(model, args.width, args.height);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  if (args.fps < 1 || args.fps > 240)
    throw UsageError("fps " + std::to_string(args.fps) + " must be in [1, 240]");
  // The longest simulated time rendered, and the most frames (render/renderer.cc).
  constexpr double kMaxRenderedTime = 1000.0;
  constexpr double kMaxFrames = 20000;
  const int still_steps = render::StillOptions{}.steps;
  for (const int steps : {args.steps, args.still.empty() ? 0 : still_steps}) {
    const double duration = steps * problem.step_time();
    if (duration > kMaxRenderedTime) {
      throw UsageError(std::to_string(steps) + " steps last " + std::to_string(duration) +
                       " time units; at most 1000 are rendered");
    }
  }
  const double slowmo =
      args.slowmo > 0 ? args.slowmo : render::DefaultSlowmo(problem, stance_time, args.steps, args.fps);
  const double frame_count = std::ceil(args.steps * problem.step_time() * args.fps * slowmo - 1e-9) + 1;
  if (frame_count > kMaxFrames) {
    throw UsageError("the video would have " + std::to_string(static_cast<long>(frame_count)) +
                     " frames; lower --steps, --fps or --slowmo");
  }
}

}  // namespace

void CheckFfmpeg() {
  if (render::FindOnPath("ffmpeg").empty())
    throw EnvironmentError("ffmpeg not found on PATH (Debian package ffmpeg)");
}

std::string RenderGait(const RenderArgs& args, const GaitFile& gait) {
  CheckRenderArgs(args);
  const auto model = LoadModel(args.model);
  const render::Caption caption = CaptionOf(GaitLabelName(gait.gait), gait.problem, AnswerOfGaitFile(gait));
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
  CheckVideo(*model, args, gait.problem, stance_time);
  int frames = 0;
  const SigpipeIgnored sigpipe_ignored;
  try {
    frames = render::RenderVideo(*model, gait.problem, gait.decision, caption, video, args.output);
    if (!args.still.empty()) {
      render::StillOptions still;
      still.width = args.width;
      still.height = args.height;
      render::RenderStill(*model, gait.problem, gait.decision, caption, still, args.still);
    }
  } catch (const std::runtime_error& e) {
    throw EnvironmentError(e.what());  // the input was checked above: ffmpeg, OSMesa or the disk failed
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
