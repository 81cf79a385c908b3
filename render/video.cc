// The MP4 of a few gait steps: frames planned on the replay's samples, rendered on one or more
// threads (each with its own Renderer) and handed to ffmpeg in order.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "render/encoder.h"
#include "render/overlay.h"
#include "render/render.h"
#include "render/scene.h"
#include "util/parallel.h"

namespace gaitopt::render {
namespace {

using L = DecisionLayout;

constexpr size_t kMaxFeet = 200;    // feet drawn in a video frame (the most recent)
constexpr size_t kMaxTrace = 3000;  // trace segments drawn in a video frame (the most recent)

// The smallest of 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten that is at least v > 0.
double RoundUp(double v) {
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  for (const double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0}) {
    if (m * decade >= v * (1 - 1e-12)) return m * decade;
  }
  return 10 * decade;
}

// What a video frame shows: the replay at its time, and the feet and trace up to it.
struct Frame {
  sim::TrajectorySample sample;
  bool impulse = false;  // a stance shorter than a frame, shown at its middle
  size_t feet = 0;       // feet [0, feet) of the plan's list are down by now
};

// Frames at f / (fps slowmo). A stance shorter than the frame period, which a frame may miss or
// catch only at an edge, moves its nearest frame to its middle sample (by at most half a frame),
// so that every stance is on screen at its impulse. Longer stances hold a frame anyway.
std::vector<Frame> PlanFrames(const std::vector<sim::TrajectorySample>& samples, int frames,
                              double fps_slowmo, double duration, std::vector<double>& feet) {
  std::vector<Frame> plan(frames);
  for (int f = 0; f < frames; ++f) plan[f].sample = At(samples, std::min(f / fps_slowmo, duration));
  for (size_t i = 0; i < samples.size();) {
    if (!samples[i].stance) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < samples.size() && samples[j + 1].stance && samples[j + 1].foot_x == samples[i].foot_x) ++j;
    const double a = samples[i].time, b = samples[j].time;
    // A stance shorter than a frame is shown at its middle, where the impulse is, even when a
    // frame falls at its edge.
    if (b - a < 1 / fps_slowmo) {
      const int f = std::clamp(static_cast<int>(std::lround(0.5 * (a + b) * fps_slowmo)), 0, frames - 1);
      plan[f].sample = samples[(i + j) / 2];
      plan[f].impulse = true;
    }
    i = j + 1;
  }
  for (Frame& frame : plan) {
    if (feet.empty() || feet.back() != frame.sample.foot_x) feet.push_back(frame.sample.foot_x);
    frame.feet = feet.size();
  }
  return plan;
}

// Everything the frames of one video share, read-only once made.
struct Video {
  const GaitProblem& problem;
  const Caption& caption;
  const VideoOptions& o;
  std::vector<double> feet;
  std::vector<Frame> plan;
  ForceProfile force;
  double span = 0, distance = 0;
  std::string labels, slowmo_text;
};

// Draws frame f of the video on `renderer`.
void DrawFrame(const Video& v, int f, Renderer& renderer, ForceInset& inset) {
  const Frame& frame = v.plan[f];
  const sim::TrajectorySample& s = frame.sample;
  renderer.Pose(s, v.o.follow ? s.x : 0.5 * v.span, v.distance);
  // The leg first, then the most recent feet and trace, so that a long video never runs out of
  // scene geoms for what matters.
  renderer.Leg(s, kLegRgba, v.problem.tendon_compliance());
  for (size_t i = frame.feet > kMaxFeet ? frame.feet - kMaxFeet : 0; i < frame.feet; ++i) {
    renderer.Sphere(v.feet[i], 0, kFootRadius, kFootRgba);
  }
  for (int i = std::max(1, f - static_cast<int>(kMaxTrace) + 1); i <= f; ++i) {
    const sim::TrajectorySample &a = v.plan[i - 1].sample, &b = v.plan[i].sample;
    renderer.Line(a.x, a.y, b.x, b.y, 2.0, kTraceRgba);
  }
  renderer.Render();
  if (v.o.overlay) {
    const std::string phase = frame.impulse ? "impulse" : s.stance ? "stance" : "flight";
    const std::string values = GaitText(v.caption, v.problem.slope) + "\n" + Fixed(v.caption.cost, 6) + "\n" +
                               Fixed(s.time, 3) + " (" + phase + ")\n" + Fixed(s.leg_force, 3) +
                               " body weights\n" + v.slowmo_text;
    inset.Draw(renderer, v.force, std::fmod(s.time, v.problem.step_time()));
    DrawText(renderer, v.labels, values);
  }
}

// The frames f = first, first + threads, ... on this thread's own renderer, each handed to the
// encoder when all before it are. A failure anywhere wakes every thread, which then stops.
class FrameQueue {
 public:
  FrameQueue(const sim::Model& model, const Video& v, Encoder& encoder, int threads)
      : model_(model), v_(v), encoder_(encoder), threads_(threads) {}

  void Run(int first) {
    try {
      const VideoOptions& o = v_.o;
      Renderer renderer(model_, o.width, o.height, Supersampling(model_.model(), o.width, o.height), false,
                        v_.problem.slope);
      ForceInset inset;
      const int frames = static_cast<int>(v_.plan.size());
      for (int f = first; f < frames; f += threads_) {
        if (StopRequested(o.stop)) throw Interrupted();  // the encoder removes its temporary file
        DrawFrame(v_, f, renderer, inset);
        const std::vector<unsigned char>& rgb = renderer.Read();
        std::unique_lock<std::mutex> lock(mutex_);
        turn_.wait(lock, [&] { return next_ == f || failed_; });
        if (failed_) return;
        encoder_.Write(rgb);
        ++next_;
        if (o.progress) o.progress(next_, frames);
        turn_.notify_all();
      }
    } catch (...) {
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        failed_ = true;
        turn_.notify_all();
      }
      throw;  // ParallelFor rethrows the first
    }
  }

 private:
  const sim::Model& model_;
  const Video& v_;
  Encoder& encoder_;
  const int threads_;
  std::mutex mutex_;
  std::condition_variable turn_;
  int next_ = 0;  // the frame to write next
  bool failed_ = false;
};

}  // namespace

double DefaultSlowmo(const GaitProblem& problem, double stance_time, int steps, int fps) {
  const double duration = steps * problem.step_time();
  double slowmo = RoundUp(std::max(1.0, kMinVideoSeconds / duration));
  if (stance_time > 0) {
    const double every_stance = RoundUp(1.0 / (fps * stance_time));
    if (every_stance > slowmo && every_stance * duration <= 3 * kMinVideoSeconds) slowmo = every_stance;
  }
  return slowmo;
}

int RenderVideo(const sim::Model& model, const GaitProblem& problem,
                const Eigen::Ref<const Eigen::VectorXd>& z, const Caption& caption, const VideoOptions& o,
                const std::string& path) {
  CheckFrameSize(model, o.width, o.height);
  if (o.fps < 1 || o.fps > 240)
    throw std::runtime_error("fps " + std::to_string(o.fps) + " must be in [1, 240]");
  if (o.slowmo < 0 || !std::isfinite(o.slowmo))
    throw std::runtime_error("slowmo must be finite and >= 0 (0: DefaultSlowmo)");
  if (o.steps < 1) throw std::runtime_error("steps must be at least 1");
  if (o.threads < 0) throw std::runtime_error("threads must be at least 0");
  const double duration = CheckDuration(o.steps, problem);
  const double stance_time = z[L::stance_time(problem.intervals)];
  const double slowmo = o.slowmo > 0 ? o.slowmo : DefaultSlowmo(problem, stance_time, o.steps, o.fps);
  const double frame_count = std::ceil(duration * o.fps * slowmo - 1e-9) + 1;
  if (frame_count > 20000) {
    throw std::runtime_error("the video would have " + std::to_string(static_cast<long>(frame_count)) +
                             " frames; lower --steps, --fps or --slowmo");
  }
  const int frames = static_cast<int>(frame_count);
  const std::vector<sim::TrajectorySample> samples = sim::SampleGait(model, problem, z, o.steps, kSampleStep);
  Video v{problem, caption, o, {}, {}, ForceOverOneStep(problem, z), o.steps * problem.step_length,
          0,       "",      ""};
  v.plan = PlanFrames(samples, frames, o.fps * slowmo, duration, v.feet);
  v.distance = o.follow ? 3.2 : 1.6 + 1.1 * v.span;
  // The slow motion as the overlay states it: video seconds per time unit, and against real time
  // for a 1 m leg, whose time unit is sqrt(1 m / 9.81 m/s^2) = 0.319 s.
  v.slowmo_text = Fixed(slowmo, slowmo < 10 ? 2 : 0) + " s/unit (" + Fixed(slowmo / std::sqrt(1 / 9.81), 1) +
                  "x, 1 m leg)";
  v.labels = "gait\n" + CostLabel(caption) + "\ntime\nleg force\nslow motion";

  // Frame f on queue f mod threads, one queue per thread of ParallelFor; each waits for its turn
  // to hand its frame to ffmpeg. At most 8: each thread holds a GL context with multisampled
  // buffers (~30 MB at 640x480).
  Encoder encoder(path, o.width, o.height, o.fps, false);
  const int threads =
      std::clamp(o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()), 1,
                 std::min(frames, 8));
  FrameQueue queue(model, v, encoder, threads);
  ParallelFor(threads, threads, [&](int first) { queue.Run(first); });
  encoder.Finish();
  return frames;
}

}  // namespace gaitopt::render
