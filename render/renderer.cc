// Side-view pictures of a replayed gait with MuJoCo's renderer (sample/record.cc's sequence:
// current GL context, mjr_makeContext, mjr_setBuffer(mjFB_OFFSCREEN), then per frame
// mjv_updateScene, mjr_render, mjr_readPixels). Video frames can be rendered on several threads, each
// with its own OSMesa context, mjData, mjvScene and mjrContext (MuJoCo's per-thread objects), and
// handed to ffmpeg in order.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "render/encoder.h"
#include "render/gl_context.h"
#include "render/render.h"

namespace gaitopt::render {
namespace {

using L = DecisionLayout;

constexpr float kLegRgba[4] = {0.20f, 0.35f, 0.70f, 1.0f};
constexpr float kFootRgba[4] = {0.15f, 0.15f, 0.15f, 1.0f};
constexpr float kTraceRgba[4] = {0.85f, 0.55f, 0.15f, 1.0f};
// Lines are drawn unlit where shadows are on (the still): darker, to look like the lit trace.
constexpr float kStillTraceRgba[4] = {0.70f, 0.38f, 0.08f, 1.0f};
// Leg width [l_max] at zero force and at kForceScale and above: the leg's thickness shows F.
constexpr double kLegWidthMin = 0.008, kLegWidthMax = 0.036;
// Force [mg] at the top of the inset and of the leg's width: twice the weight, so that the
// pendular phases (F ~ 0.5-1 mg) show their shape and the impulses of collisional gaits
// (F ~ 30-1000 mg over a few knots) run off the top.
constexpr double kForceScale = 2.0;
constexpr double kFootRadius = 0.03;
constexpr double kGhostRadius = 0.05;  // the mass at earlier instants of a still
constexpr double kEyeHeight = 0.45;    // camera target height [l_max]
constexpr int kMaxGeoms = 4000;
constexpr size_t kMaxFeet = 200;          // feet drawn in a video frame (the most recent)
constexpr size_t kMaxTrace = 3000;        // trace segments drawn in a video frame (the most recent)
constexpr double kReferenceHeight = 480;  // frame height [pixels] of MuJoCo's 100 % font

// The mass and leg interpolated at time t (samples are RK4 steps, far finer than frames).
sim::TrajectorySample At(const std::vector<sim::TrajectorySample>& s, double t) {
  const auto it = std::lower_bound(s.begin(), s.end(), t,
                                   [](const sim::TrajectorySample& a, double time) { return a.time < time; });
  if (it == s.begin()) return s.front();
  if (it == s.end()) return s.back();
  const sim::TrajectorySample& b = *it;
  const sim::TrajectorySample& a = *(it - 1);
  if (a.foot_x != b.foot_x) return b;  // touchdown on a new foot: no interpolation across it
  const double w = (t - a.time) / std::max(b.time - a.time, 1e-300);
  sim::TrajectorySample out = a;
  out.time = t;
  out.x = a.x + w * (b.x - a.x);
  out.y = a.y + w * (b.y - a.y);
  out.leg_force = a.leg_force + w * (b.leg_force - a.leg_force);
  out.stance = w < 0.5 ? a.stance : b.stance;
  return out;
}

// MuJoCo's font scale for a frame `height` pixels high: 100 % at 480 pixels, in MuJoCo's steps
// of 50 % (at most 300 %), so that the overlay keeps its share of the frame.
int FontScale(int height) {
  const int steps = static_cast<int>(std::lround(2 * height / kReferenceHeight));
  return 50 * std::clamp(steps, 2, 6);
}

// MuJoCo's smallest font (50 %) draws as large as its 100 %: a frame lower than kReferenceHeight
// is drawn at the smallest integer multiple of its size at least that high (within the model's
// off-screen buffer) and averaged down, so that text, inset and lines keep their share of it.
int Supersampling(const mjModel* m, int width, int height) {
  int k = static_cast<int>(std::ceil(kReferenceHeight / height));
  while (k > 1 && (k * width > m->vis.global.offwidth || k * height > m->vis.global.offheight)) --k;
  return std::max(k, 1);
}

// The leg force over one step, piecewise linear between the knots (the transcription's F), zero
// in flight: the points of the inset.
struct ForceProfile {
  std::vector<double> time, force;
  double peak = 0;
};

ForceProfile ForceOverOneStep(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z) {
  const int n = problem.intervals;
  const double stance_time = z[L::stance_time(n)];
  ForceProfile p;
  p.time.push_back(-0.05 * problem.step_time());
  p.force.push_back(0);
  p.time.push_back(0);
  p.force.push_back(0);
  for (int k = 0; k <= n; ++k) {
    p.time.push_back(stance_time * problem.knot_fraction(k));
    p.force.push_back(z[L::kForce0 + k]);
    p.peak = std::max(p.peak, z[L::kForce0 + k]);
  }
  p.time.push_back(stance_time);
  p.force.push_back(0);
  p.time.push_back(problem.step_time());
  p.force.push_back(0);
  return p;
}

// One renderer: GL context, MuJoCo visual state and its own mjData, pixel buffer. Lives on one
// thread (the GL context is current on the thread that made it).
// Frees the renderer's own mjData, also when the GL context after it fails to come up.
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

class Renderer {
 public:
  // Draws at `scale` times width x height (Supersampling) and averages scale x scale blocks. On a
  // slope G every point of the gait (given in the ground's frame, as the replay's) is turned by G
  // into the world, and so is the ground plane in the scene, so that the screen shows the slope
  // rising (G > 0) or falling to the right; the model itself is not touched.
  Renderer(const sim::Model& model, int width, int height, int scale, bool shadows, double slope = 0)
      : model_(model.model()),
        data_(mj_makeData(model_)),
        gl_(scale * width, scale * height),
        cos_slope_(std::cos(slope)),
        sin_slope_(std::sin(slope)) {
    if (!data_) throw std::runtime_error("MuJoCo: cannot allocate the renderer's mjData");
    mjv_defaultScene(&scene_);
    mjv_makeScene(model_, &scene_, kMaxGeoms);
    mjv_defaultOption(&option_);
    option_.flags[mjVIS_TENDON] = 0;  // the leg is drawn by us, and only in stance
    mjv_defaultCamera(&camera_);
    camera_.type = mjCAMERA_FREE;
    camera_.azimuth = 90;  // looking along +y: x to the right, z (our y) up
    camera_.elevation = -4;
    mjr_defaultContext(&context_);
    mjr_makeContext(model_, &context_, FontScale(scale * height));
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    if (context_.currentBuffer != mjFB_OFFSCREEN) {
      mjr_freeContext(&context_);
      mjv_freeScene(&scene_);
      throw std::runtime_error("MuJoCo: the off-screen framebuffer is not current");
    }
    shadows_ = shadows;
    scale_ = scale;
    width_ = width;
    height_ = height;
    viewport_ = {0, 0, scale * width, scale * height};
    qpos_x_ = model_->jnt_qposadr[mj_name2id(model_, mjOBJ_JOINT, "x")];
    qpos_y_ = model_->jnt_qposadr[mj_name2id(model_, mjOBJ_JOINT, "y")];
    mocap_foot_ = model_->body_mocapid[mj_name2id(model_, mjOBJ_BODY, "foot")];
    ground_geom_ = mj_name2id(model_, mjOBJ_GEOM, "ground");
    drawn_.resize(static_cast<size_t>(viewport_.width) * viewport_.height * 3);
    rgb_.resize(static_cast<size_t>(width) * height * 3);
  }

  ~Renderer() {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Puts the mass at `s` and the foot at its contact point, and fills the scene from MuJoCo. Only
  // kinematics: no callbacks run (they are process-wide and belong to the replay).
  void Pose(const sim::TrajectorySample& s, double look_x, double distance) {
    const auto [mass_x, mass_z] = World(s.x, s.y);
    const auto [foot_x, foot_z] = World(s.foot_x, 0);
    data_->qpos[qpos_x_] = mass_x;
    data_->qpos[qpos_y_] = mass_z;
    data_->mocap_pos[3 * mocap_foot_] = foot_x;
    data_->mocap_pos[3 * mocap_foot_ + 2] = foot_z;
    mj_kinematics(model_, data_.get());
    mj_camlight(model_, data_.get());
    const auto [eye_x, eye_z] = World(look_x, kEyeHeight);
    camera_.lookat[0] = eye_x;
    camera_.lookat[1] = 0;
    camera_.lookat[2] = eye_z;
    camera_.distance = distance;
    mjv_updateScene(model_, data_.get(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    if (sin_slope_ != 0) TiltGround();
    // The light falls across the sagittal plane, so shadows are thin streaks behind the feet in a
    // side view, and drawing them doubles a frame's cost in software: videos go without.
    scene_.flags[mjRND_SHADOW] = shadows_;
  }

  void Sphere(double x, double y, double radius, const float rgba[4]) {
    if (scene_.ngeom >= scene_.maxgeom) return;
    const auto [world_x, world_z] = World(x, y);
    const mjtNum size[3] = {radius, radius, radius}, pos[3] = {world_x, 0, world_z};
    mjv_initGeom(&scene_.geoms[scene_.ngeom++], mjGEOM_SPHERE, size, pos, nullptr, rgba);
  }

  void Capsule(double x0, double y0, double x1, double y1, double width, const float rgba[4]) {
    Connector(mjGEOM_CAPSULE, x0, y0, x1, y1, width, rgba);
  }

  // A line `pixels` wide at 480 pixels' height, scaled with the frame: a trace of hundreds of
  // segments costs what one capsule does.
  void Line(double x0, double y0, double x1, double y1, double pixels, const float rgba[4]) {
    Connector(mjGEOM_LINE, x0, y0, x1, y1, std::max(1.0, pixels * viewport_.height / kReferenceHeight), rgba);
  }

  // The leg in stance, its width growing with the leg force F from kLegWidthMin at 0 to
  // kLegWidthMax at kForceScale and above.
  void Leg(const sim::TrajectorySample& s, const float rgba[4]) {
    if (!s.stance) return;
    const double share = std::clamp(s.leg_force / kForceScale, 0.0, 1.0);
    Capsule(s.foot_x, 0, s.x, s.y, kLegWidthMin + share * (kLegWidthMax - kLegWidthMin), rgba);
  }

  void Render() { mjr_render(viewport_, &scene_, &context_); }

  // Text in the bottom-left corner, at the frame's font scale.
  void Overlay(const std::string& labels, const std::string& values) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport_, labels.c_str(), values.c_str(), &context_);
  }

  // The inset in the top-right corner: F over one step and the current instant (a vertical line).
  void ForceInset(const ForceProfile& profile, double time_in_step) {
    if (!figure_) {
      figure_ = std::make_unique<mjvFigure>();
      mjvFigure& f = *figure_;
      mjv_defaultFigure(&f);
      std::snprintf(f.title, sizeof f.title, "leg force [mg], peak %.*f", profile.peak < 10 ? 2 : 0,
                    profile.peak);
      std::snprintf(f.xlabel, sizeof f.xlabel, "time in step");
      std::snprintf(f.xformat, sizeof f.xformat, "%%.2g");
      std::snprintf(f.yformat, sizeof f.yformat, "%%.2g");
      f.flg_extend = 0;
      f.flg_selection = 1;
      f.gridsize[0] = 2;
      f.gridsize[1] = 3;
      f.figurergba[3] = 0.5f;
      f.linewidth = 2.0f * viewport_.height / static_cast<float>(kReferenceHeight);
      const float orange[3] = {0.95f, 0.6f, 0.2f};
      std::copy(orange, orange + 3, f.linergb[0]);
      const int points = std::min<int>(profile.time.size(), mjMAXLINEPNT);
      f.linepnt[0] = points;
      for (int i = 0; i < points; ++i) {
        f.linedata[0][2 * i] = static_cast<float>(profile.time[i]);
        f.linedata[0][2 * i + 1] = static_cast<float>(std::min(profile.force[i], kForceScale));
      }
      // From a little before touchdown, so that an impulse at t = 0 stands clear of the axis.
      f.range[0][0] = static_cast<float>(profile.time.front());
      f.range[0][1] = static_cast<float>(profile.time.back());
      f.range[1][0] = 0;
      f.range[1][1] = static_cast<float>(kForceScale);
    }
    figure_->selection = static_cast<float>(time_in_step);
    const int w = viewport_.width * 3 / 10, h = viewport_.height * 3 / 10;
    mjr_figure({viewport_.width - w, viewport_.height - h, w, h}, figure_.get(), &context_);
  }

  // The frame, width x height, bottom row first.
  const std::vector<unsigned char>& Read() {
    if (scale_ == 1) {
      mjr_readPixels(rgb_.data(), nullptr, viewport_, &context_);
      return rgb_;
    }
    mjr_readPixels(drawn_.data(), nullptr, viewport_, &context_);
    const int k = scale_, row = viewport_.width * 3;
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        for (int c = 0; c < 3; ++c) {
          int sum = 0;
          for (int dy = 0; dy < k; ++dy) {
            const unsigned char* p = &drawn_[(y * k + dy) * row + x * k * 3 + c];
            for (int dx = 0; dx < k; ++dx) sum += p[3 * dx];
          }
          rgb_[(y * width_ + x) * 3 + c] = static_cast<unsigned char>((sum + k * k / 2) / (k * k));
        }
      }
    }
    return rgb_;
  }

 private:
  void Connector(int type, double x0, double y0, double x1, double y1, double width, const float rgba[4]) {
    if (scene_.ngeom >= scene_.maxgeom) return;
    mjvGeom* g = &scene_.geoms[scene_.ngeom++];
    mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
    const auto [a_x, a_z] = World(x0, y0);
    const auto [b_x, b_z] = World(x1, y1);
    mjv_makeConnector(g, type, width, a_x, 0, a_z, b_x, 0, b_z);
  }

  // A point (x along the ground, y normal to it) in the world's (x, z): turned by G about the y axis.
  std::pair<double, double> World(double x, double y) const {
    return {cos_slope_ * x - sin_slope_ * y, sin_slope_ * x + cos_slope_ * y};
  }

  // The scene's copy of the ground plane turned by G, as the gait's points are.
  void TiltGround() {
    for (int i = 0; i < scene_.ngeom; ++i) {
      mjvGeom& g = scene_.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid != ground_geom_) continue;
      // Its frame's x axis along the slope, z along the ground's normal (columns of mat).
      const float c = static_cast<float>(cos_slope_), n = static_cast<float>(sin_slope_);
      const float mat[9] = {c, 0, -n, 0, 1, 0, n, 0, c};
      std::copy(mat, mat + 9, g.mat);
    }
  }

  mjModel* model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  GlContext gl_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  mjrRect viewport_;
  bool shadows_ = true;
  int scale_ = 1, width_ = 0, height_ = 0;
  int qpos_x_ = 0, qpos_y_ = 0, mocap_foot_ = 0;  // checked by sim::Model when it loaded
  int ground_geom_ = -1;
  double cos_slope_ = 1, sin_slope_ = 0;
  std::vector<unsigned char> drawn_, rgb_;  // at scale x the size, and the frame
  std::unique_ptr<mjvFigure> figure_;       // ~800 kB: on the heap
};

}  // namespace

void CheckFrameSize(const sim::Model& model, int width, int height) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width < 16 || height < 16 || width % 2 || height % 2) {
    throw std::runtime_error("frame size " + size + " must be even and at least 16x16");
  }
  const mjModel* m = model.model();
  const int max_width = std::min(m->vis.global.offwidth, kMaxFrameSide);
  const int max_height = std::min(m->vis.global.offheight, kMaxFrameSide);
  if (width > max_width || height > max_height) {
    throw std::runtime_error("frame size " + size + " exceeds the largest frame " +
                             std::to_string(max_width) + "x" + std::to_string(max_height) +
                             " (the model's <visual><global offwidth offheight>, at most " +
                             std::to_string(kMaxFrameSide) + ")");
  }
}

namespace {

// MuJoCo steps of the replay behind a picture (one sample each).
constexpr double kSampleStep = 1e-3;
// Longest simulated time rendered: 1e6 samples.
constexpr double kMaxRenderedTime = 1000.0;

double CheckDuration(int steps, const GaitProblem& problem) {
  const double duration = steps * problem.step_time();
  if (duration > kMaxRenderedTime) {
    throw std::runtime_error(std::to_string(steps) + " steps last " + std::to_string(duration) +
                             " time units; at most 1000 are rendered");
  }
  return duration;
}

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The overlay's gait line: label, V, D, and the slope G where there is one.
std::string GaitText(const Caption& caption, double slope) {
  std::string text = caption.gait + ", V " + Fixed(caption.speed, 3) + ", D " + Fixed(caption.step, 3);
  if (slope != 0) text += ", G " + Fixed(slope, 3) + (slope > 0 ? " (uphill)" : " (downhill)");
  return text;
}

std::string CostLabel(const Caption& c) {
  return c.cost_source.empty() ? std::string("C") : c.cost_source;
}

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
  const ForceProfile force = ForceOverOneStep(problem, z);
  std::vector<double> feet;
  const std::vector<Frame> plan = PlanFrames(samples, frames, o.fps * slowmo, duration, feet);
  const double span = o.steps * problem.step_length;
  const double distance = o.follow ? 3.2 : 1.6 + 1.1 * span;
  // The slow motion as the overlay states it: video seconds per time unit, and against real time
  // for a 1 m leg, whose time unit is sqrt(1 m / 9.81 m/s^2) = 0.319 s.
  const std::string slowmo_text = Fixed(slowmo, slowmo < 10 ? 2 : 0) + " s/unit (" +
                                  Fixed(slowmo / std::sqrt(1 / 9.81), 1) + "x, 1 m leg)";
  const std::string labels = "gait\n" + CostLabel(caption) + "\ntime\nleg force\nslow motion";

  // Frame f on thread f mod threads; each waits for its turn to hand its frame to ffmpeg. At most 8:
  // each thread holds a GL context with multisampled buffers (~30 MB at 640x480).
  Encoder encoder(path, o.width, o.height, o.fps, false);
  const int threads =
      std::clamp(o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()), 1,
                 std::min(frames, 8));
  std::mutex mutex;
  std::condition_variable turn;
  int next = 0;  // the frame to write next
  std::exception_ptr failure;
  const auto work = [&](int first) {
    try {
      Renderer renderer(model, o.width, o.height, Supersampling(model.model(), o.width, o.height), false,
                        problem.slope);
      for (int f = first; f < frames; f += threads) {
        if (StopRequested(o.stop)) throw Interrupted();  // the encoder removes its temporary file
        const Frame& frame = plan[f];
        const sim::TrajectorySample& s = frame.sample;
        renderer.Pose(s, o.follow ? s.x : 0.5 * span, distance);
        // The leg first, then the most recent feet and trace, so that a long video never runs out
        // of scene geoms for what matters.
        renderer.Leg(s, kLegRgba);
        for (size_t i = frame.feet > kMaxFeet ? frame.feet - kMaxFeet : 0; i < frame.feet; ++i) {
          renderer.Sphere(feet[i], 0, kFootRadius, kFootRgba);
        }
        for (int i = std::max(1, f - static_cast<int>(kMaxTrace) + 1); i <= f; ++i) {
          const sim::TrajectorySample &a = plan[i - 1].sample, &b = plan[i].sample;
          renderer.Line(a.x, a.y, b.x, b.y, 2.0, kTraceRgba);
        }
        renderer.Render();
        if (o.overlay) {
          const std::string phase = frame.impulse ? "impulse" : s.stance ? "stance" : "flight";
          const std::string values = GaitText(caption, problem.slope) + "\n" + Fixed(caption.cost, 6) + "\n" +
                                     Fixed(s.time, 3) + " (" + phase + ")\n" + Fixed(s.leg_force, 3) +
                                     " mg\n" + slowmo_text;
          renderer.ForceInset(force, std::fmod(s.time, problem.step_time()));
          renderer.Overlay(labels, values);
        }
        const std::vector<unsigned char>& rgb = renderer.Read();
        std::unique_lock<std::mutex> lock(mutex);
        turn.wait(lock, [&] { return next == f || failure; });
        if (failure) return;
        encoder.Write(rgb);
        ++next;
        if (o.progress) o.progress(next, frames);
        turn.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      turn.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  encoder.Finish();
  return frames;
}

void RenderStill(const sim::Model& model, const GaitProblem& problem,
                 const Eigen::Ref<const Eigen::VectorXd>& z, const Caption& caption, const StillOptions& o,
                 const std::string& path) {
  CheckFrameSize(model, o.width, o.height);
  if (o.steps < 1 || o.instances < 2)
    throw std::runtime_error("a still needs at least 1 step and 2 instants");
  const double duration = CheckDuration(o.steps, problem);
  const std::vector<sim::TrajectorySample> samples = sim::SampleGait(model, problem, z, o.steps, kSampleStep);
  const double span = o.steps * problem.step_length;
  Renderer renderer(model, o.width, o.height, Supersampling(model.model(), o.width, o.height), true,
                    problem.slope);
  // The last instant is MuJoCo's own mass; the others are drawn, fading towards the past. MuJoCo's
  // field of view fixes the view's height, so a picture narrower than 1.6:1 moves the camera back
  // until the steps fit across it.
  const double aspect = o.width / static_cast<double>(o.height);
  const sim::TrajectorySample last = At(samples, duration);
  renderer.Pose(last, 0.5 * span + 0.5 * z[L::kX0], (1.2 + 1.0 * span) * std::max(1.0, 1.6 / aspect));
  for (int k = 0; k <= o.steps; ++k) renderer.Sphere(k * problem.step_length, 0, kFootRadius, kFootRgba);
  for (size_t i = 1; i < samples.size(); i += 4) {
    const sim::TrajectorySample &a = samples[i - 1], &b = samples[std::min(i + 3, samples.size() - 1)];
    renderer.Line(a.x, a.y, b.x, b.y, 2.0, kStillTraceRgba);
  }
  for (int k = 0; k < o.instances; ++k) {
    const sim::TrajectorySample s = At(samples, duration * k / (o.instances - 1));
    const float fade = 0.35f + 0.65f * k / (o.instances - 1);
    const float leg[4] = {kLegRgba[0], kLegRgba[1], kLegRgba[2], fade};
    const float mass[4] = {0.85f, 0.30f, 0.20f, fade};
    renderer.Leg(s, leg);
    if (k + 1 < o.instances) renderer.Sphere(s.x, s.y, kGhostRadius, mass);
  }
  Encoder encoder(path, o.width, o.height, 1, true);
  renderer.Render();
  if (o.overlay) {
    renderer.Overlay("gait\n" + CostLabel(caption),
                     GaitText(caption, problem.slope) + "\n" + Fixed(caption.cost, 6));
  }
  encoder.Write(renderer.Read());
  encoder.Finish();
}

}  // namespace gaitopt::render
