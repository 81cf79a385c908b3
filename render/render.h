// gaitopt render: off-screen pictures of a gait with MuJoCo's renderer in an OSMesa context (no
// display, no GPU), encoded by ffmpeg: an MP4 of a few steps and a stroboscopic still.
// Units m = g = l_max = 1; the side view shows the sagittal plane, x to the right, y up.
// Thread-safe: RenderVideo and RenderStill only read the shared sim::Model; each renderer has its
// own OSMesa context, mjData, mjvScene and mjrContext, made and used on one thread.
#ifndef GAITOPT_RENDER_RENDER_H_
#define GAITOPT_RENDER_RENDER_H_

#include <atomic>
#include <functional>
#include <string>

#include "analytic/collisional.h"
#include "optimize/optimize.h"
#include "sim/sim.h"

namespace gaitopt::render {

// Full path of `program` found on PATH, or "" when it is not there.
std::string FindOnPath(const std::string& program);

// Text of the overlay, and the gait it names.
struct Caption {
  std::string gait;  // label, e.g. "pendular_running"
  double speed = 0, step = 0;
  double cost = 0;          // "the answer" (gaitopt::AnswerCost)
  std::string cost_source;  // its CostAnswer::source, e.g. "C_inf (quadratic)"; "" is shown as "C"
};

// Largest frame side rendered [pixels], whatever the model's off-screen buffer allows: OSMesa's
// maximum viewport, and at 4x multisampling ~1.3 GB of buffers per context.
constexpr int kMaxFrameSide = 8192;

// Shortest default video [s]: DefaultSlowmo makes every default video at least this long.
constexpr double kMinVideoSeconds = 4.0;

struct VideoOptions {
  int width = 640, height = 480;  // pixels, even (H.264 yuv420p); at most the model's offscreen buffer
  int fps = 30;
  // Video seconds per unit of dimensionless time sqrt(l_max/g) (0.32 s for a 1 m leg), so 1 plays a
  // walking step at V = D = 0.5 in one second; frames are 1 / (fps slowmo) apart in simulated time.
  // 0: DefaultSlowmo of the gait.
  double slowmo = 0;
  int steps = 3;        // gait steps shown
  bool follow = true;   // camera follows the mass; false: a fixed camera framing all steps
  bool overlay = true;  // the text overlay and the leg-force inset
  // Frames rendered at once, each thread with its own OSMesa context; 0: all cores (at most 8). One by
  // default: llvmpipe already rasterises on every core and ffmpeg encodes in its own process, and on the
  // shared 2-core machine two render threads gave fewer frames per second (bench/render_bench.cc).
  int threads = 1;
  // Called after each frame is handed to ffmpeg, with frames done and total, in order.
  std::function<void(int done, int total)> progress;
  // Set from another thread to abandon the video: RenderVideo throws Interrupted before its next
  // frame and leaves no file. Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
};

// Throws std::runtime_error, naming the size and the limit, unless width x height [pixels] is even,
// at least 16 x 16 and within the model's off-screen buffer and kMaxFrameSide.
void CheckFrameSize(const sim::Model& model, int width, int height);

// The default slow motion [video s per time unit] of `steps` steps of a gait with stance time
// `stance_time`: the smallest round value (1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten) of
// at least 1 that makes the video last kMinVideoSeconds, raised, where a video of at most 3
// kMinVideoSeconds allows it, until frames 1 / (fps slowmo) apart fall inside every stance. Stances
// still shorter than a frame (impulsive running) are shown at the moment of their impulse.
double DefaultSlowmo(const GaitProblem& problem, double stance_time, int steps, int fps);

struct StillOptions {
  int width = 1280, height = 480;
  int steps = 2;       // gait steps spread over the picture
  int instances = 11;  // evenly spaced instants drawn
  bool overlay = true;
};

// Renders the gait z of `problem` to an H.264 MP4 at `path` (through a temporary file and a rename,
// so a failure leaves nothing behind) and returns the number of frames. The leg is drawn thicker
// with the leg force, and an inset plots the force over one step with the current instant. Throws
// std::runtime_error naming the problem (ffmpeg missing, size too large, ffmpeg failing, path not
// writable).
int RenderVideo(const sim::Model& model, const GaitProblem& problem,
                const Eigen::Ref<const Eigen::VectorXd>& z, const Caption& caption,
                const VideoOptions& options, const std::string& path);

// Renders a stroboscopic PNG: the mass and leg at evenly spaced instants over `steps` steps in one
// picture, with the trace of the centre of mass (like the paper's Fig. 1 b-d).
void RenderStill(const sim::Model& model, const GaitProblem& problem,
                 const Eigen::Ref<const Eigen::VectorXd>& z, const Caption& caption,
                 const StillOptions& options, const std::string& path);

}  // namespace gaitopt::render

#endif  // GAITOPT_RENDER_RENDER_H_
