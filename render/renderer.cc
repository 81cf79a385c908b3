// Side-view pictures of a replayed gait with MuJoCo's renderer (sample/record.cc's sequence:
// current GL context, mjr_makeContext, mjr_setBuffer(mjFB_OFFSCREEN), then per frame
// mjv_updateScene, mjr_render, mjr_readPixels).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "render/encoder.h"
#include "render/gl_context.h"
#include "render/render.h"

namespace gaitopt::render {
namespace {

constexpr float kLegRgba[4] = {0.20f, 0.35f, 0.70f, 1.0f};
constexpr float kFootRgba[4] = {0.15f, 0.15f, 0.15f, 1.0f};
constexpr float kTraceRgba[4] = {0.85f, 0.55f, 0.15f, 1.0f};
constexpr double kLegWidth = 0.018;
constexpr double kTraceWidth = 0.006;
constexpr double kFootRadius = 0.03;
constexpr double kGhostRadius = 0.05;  // the mass at earlier instants of a still
constexpr double kEyeHeight = 0.45;    // camera target height [l_max]
constexpr int kMaxGeoms = 4000;
constexpr size_t kMaxFeet = 200;    // feet drawn in a video frame (the most recent)
constexpr size_t kMaxTrace = 3000;  // trace segments drawn in a video frame (the most recent)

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

// One renderer: GL context, MuJoCo visual state, pixel buffer.
class Renderer {
 public:
  Renderer(const sim::Model& model, int width, int height) : model_(model), gl_(width, height) {
    mjModel* m = model.model();
    if (width > m->vis.global.offwidth || height > m->vis.global.offheight) {
      throw std::runtime_error(
          "frame " + std::to_string(width) + "x" + std::to_string(height) +
          " exceeds the model's off-screen buffer " + std::to_string(m->vis.global.offwidth) + "x" +
          std::to_string(m->vis.global.offheight) + " (<visual><global offwidth offheight> in the MJCF)");
    }
    mjv_defaultScene(&scene_);
    mjv_makeScene(m, &scene_, kMaxGeoms);
    mjv_defaultOption(&option_);
    option_.flags[mjVIS_TENDON] = 0;  // the leg is drawn by us, and only in stance
    mjv_defaultCamera(&camera_);
    camera_.type = mjCAMERA_FREE;
    camera_.azimuth = 90;  // looking along +y: x to the right, z (our y) up
    camera_.elevation = -4;
    mjr_defaultContext(&context_);
    // Small frames get the small font, so that the overlay does not cover the gait.
    mjr_makeContext(m, &context_, height < 360 ? mjFONTSCALE_50 : mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    if (context_.currentBuffer != mjFB_OFFSCREEN) {
      mjr_freeContext(&context_);
      mjv_freeScene(&scene_);
      throw std::runtime_error("MuJoCo: the off-screen framebuffer is not current");
    }
    viewport_ = {0, 0, width, height};
    qpos_x_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "x")];
    qpos_y_ = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "y")];
    mocap_foot_ = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "foot")];
    rgb_.resize(static_cast<size_t>(width) * height * 3);
  }

  ~Renderer() {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }

  // Puts the mass at `s` and the foot at its contact point, and fills the scene from MuJoCo.
  void Pose(const sim::TrajectorySample& s, double look_x, double distance) {
    mjModel* m = model_.model();
    mjData* d = model_.data();
    d->qpos[qpos_x_] = s.x;
    d->qpos[qpos_y_] = s.y;
    d->mocap_pos[3 * mocap_foot_] = s.foot_x;
    mj_forward(m, d);
    camera_.lookat[0] = look_x;
    camera_.lookat[1] = 0;
    camera_.lookat[2] = kEyeHeight;
    camera_.distance = distance;
    mjv_updateScene(m, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  }

  void Sphere(double x, double y, double radius, const float rgba[4]) {
    if (scene_.ngeom >= scene_.maxgeom) return;
    const mjtNum size[3] = {radius, radius, radius}, pos[3] = {x, 0, y};
    mjv_initGeom(&scene_.geoms[scene_.ngeom++], mjGEOM_SPHERE, size, pos, nullptr, rgba);
  }

  void Capsule(double x0, double y0, double x1, double y1, double width, const float rgba[4]) {
    if (scene_.ngeom >= scene_.maxgeom) return;
    mjvGeom* g = &scene_.geoms[scene_.ngeom++];
    mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, rgba);
    mjv_makeConnector(g, mjGEOM_CAPSULE, width, x0, 0, y0, x1, 0, y1);
  }

  void Leg(const sim::TrajectorySample& s, const float rgba[4]) {
    if (s.stance) Capsule(s.foot_x, 0, s.x, s.y, kLegWidth, rgba);
  }

  const std::vector<unsigned char>& Draw(const std::string& labels, const std::string& values) {
    mjr_render(viewport_, &scene_, &context_);
    if (!labels.empty()) {
      mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport_, labels.c_str(), values.c_str(), &context_);
    }
    mjr_readPixels(rgb_.data(), nullptr, viewport_, &context_);
    return rgb_;
  }

 private:
  const sim::Model& model_;
  GlContext gl_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  mjrRect viewport_;
  int qpos_x_ = 0, qpos_y_ = 0, mocap_foot_ = 0;  // checked by sim::Model when it loaded
  std::vector<unsigned char> rgb_;
};

void CheckSize(int width, int height) {
  if (width < 16 || height < 16 || width % 2 || height % 2) {
    throw std::runtime_error("frame size " + std::to_string(width) + "x" + std::to_string(height) +
                             " must be even and at least 16x16");
  }
}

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

}  // namespace

int RenderVideo(const sim::Model& model, const GaitProblem& problem,
                const Eigen::Ref<const Eigen::VectorXd>& z, const Caption& caption, const VideoOptions& o,
                const std::string& path) {
  CheckSize(o.width, o.height);
  if (o.fps < 1 || o.fps > 240)
    throw std::runtime_error("fps " + std::to_string(o.fps) + " must be in [1, 240]");
  if (!(o.slowmo > 0) || !std::isfinite(o.slowmo))
    throw std::runtime_error("slowmo must be finite and positive");
  if (o.steps < 1) throw std::runtime_error("steps must be at least 1");
  const double duration = CheckDuration(o.steps, problem);
  const double frame_count = std::ceil(duration * o.fps * o.slowmo - 1e-9) + 1;
  if (frame_count > 20000) {
    throw std::runtime_error("the video would have " + std::to_string(static_cast<long>(frame_count)) +
                             " frames; lower --steps, --fps or --slowmo");
  }
  const int frames = static_cast<int>(frame_count);
  const std::vector<sim::TrajectorySample> samples = sim::SampleGait(model, problem, z, o.steps, kSampleStep);
  const double span = o.steps * problem.step_length;
  const double distance = o.follow ? 3.2 : 1.6 + 1.1 * span;

  Renderer renderer(model, o.width, o.height);
  Encoder encoder(path, o.width, o.height, o.fps, false);
  const std::string labels = "gait\nV\nD\nC\ntime\nphase";
  std::vector<double> feet;
  std::vector<sim::TrajectorySample> trace;
  for (int f = 0; f < frames; ++f) {
    const double t = std::min(f / (o.fps * o.slowmo), duration);
    const sim::TrajectorySample s = At(samples, t);
    if (feet.empty() || feet.back() != s.foot_x) feet.push_back(s.foot_x);
    trace.push_back(s);
    renderer.Pose(s, o.follow ? s.x : 0.5 * span, distance);
    // The leg first, then the most recent feet and trace, so that a long video never runs out of
    // scene geoms for what matters.
    renderer.Leg(s, kLegRgba);
    for (size_t i = feet.size() > kMaxFeet ? feet.size() - kMaxFeet : 0; i < feet.size(); ++i) {
      renderer.Sphere(feet[i], 0, kFootRadius, kFootRgba);
    }
    for (size_t i = trace.size() > kMaxTrace ? trace.size() - kMaxTrace : 1; i < trace.size(); ++i) {
      renderer.Capsule(trace[i - 1].x, trace[i - 1].y, trace[i].x, trace[i].y, kTraceWidth, kTraceRgba);
    }
    const std::string values = caption.gait + "\n" + Fixed(caption.speed, 3) + "\n" + Fixed(caption.step, 3) +
                               "\n" + Fixed(caption.cost, 5) + "\n" + Fixed(t, 3) + "\n" +
                               (s.stance ? "stance" : "flight");
    encoder.Write(renderer.Draw(labels, values));
  }
  encoder.Finish();
  return frames;
}

void RenderStill(const sim::Model& model, const GaitProblem& problem,
                 const Eigen::Ref<const Eigen::VectorXd>& z, const Caption& caption, const StillOptions& o,
                 const std::string& path) {
  CheckSize(o.width, o.height);
  if (o.steps < 1 || o.instances < 2)
    throw std::runtime_error("a still needs at least 1 step and 2 instants");
  const double duration = CheckDuration(o.steps, problem);
  const std::vector<sim::TrajectorySample> samples = sim::SampleGait(model, problem, z, o.steps, kSampleStep);
  const double span = o.steps * problem.step_length;
  Renderer renderer(model, o.width, o.height);
  // The last instant is MuJoCo's own mass; the others are drawn, fading towards the past.
  const sim::TrajectorySample last = At(samples, duration);
  renderer.Pose(last, 0.5 * span + 0.5 * z[DecisionLayout::kX0], 1.2 + 1.0 * span);
  for (int k = 0; k <= o.steps; ++k) renderer.Sphere(k * problem.step_length, 0, kFootRadius, kFootRgba);
  for (size_t i = 1; i < samples.size(); i += 4) {
    renderer.Capsule(samples[i - 1].x, samples[i - 1].y, samples[std::min(i + 3, samples.size() - 1)].x,
                     samples[std::min(i + 3, samples.size() - 1)].y, kTraceWidth, kTraceRgba);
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
  const std::string labels = "gait\nV\nD\nC";
  const std::string values = caption.gait + "\n" + Fixed(caption.speed, 3) + "\n" + Fixed(caption.step, 3) +
                             "\n" + Fixed(caption.cost, 5);
  encoder.Write(renderer.Draw(labels, values));
  encoder.Finish();
}

}  // namespace gaitopt::render
