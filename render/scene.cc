// Side-view pictures of a replayed gait with MuJoCo's renderer (sample/record.cc's sequence:
// current GL context, mjr_makeContext, mjr_setBuffer(mjFB_OFFSCREEN), then per frame
// mjv_updateScene, mjr_render, mjr_readPixels). Each Renderer has its own OSMesa context, mjData,
// mjvScene and mjrContext (MuJoCo's per-thread objects) and only reads the shared model.
#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gaitopt::render {
namespace {

// Leg width [l_max] at zero force and at kForceScale and above: the leg's thickness shows F.
constexpr double kLegWidthMin = 0.008, kLegWidthMax = 0.036;
constexpr double kEyeHeight = 0.45;  // camera target height [l_max]
constexpr int kMaxGeoms = 4000;
// Longest simulated time rendered: 1e6 samples.
constexpr double kMaxRenderedTime = 1000.0;

// MuJoCo's font scale for a frame `height` pixels high: 100 % at 480 pixels, in MuJoCo's steps
// of 50 % (at most 300 %), so that the overlay keeps its share of the frame.
int FontScale(int height) {
  const int steps = static_cast<int>(std::lround(2 * height / kReferenceHeight));
  return 50 * std::clamp(steps, 2, 6);
}

}  // namespace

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

double CheckDuration(int steps, const GaitProblem& problem) {
  const double duration = steps * problem.step_time();
  if (duration > kMaxRenderedTime) {
    throw std::runtime_error(std::to_string(steps) + " steps last " + std::to_string(duration) +
                             " time units; at most 1000 are rendered");
  }
  return duration;
}

int Supersampling(const mjModel* m, int width, int height) {
  int k = static_cast<int>(std::ceil(kReferenceHeight / height));
  while (k > 1 && (k * width > m->vis.global.offwidth || k * height > m->vis.global.offheight)) --k;
  return std::max(k, 1);
}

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

Renderer::Renderer(const sim::Model& model, int width, int height, int scale, bool shadows, double slope)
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

Renderer::~Renderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void Renderer::Pose(const sim::TrajectorySample& s, double look_x, double distance) {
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

void Renderer::Sphere(double x, double y, double radius, const float rgba[4]) {
  if (scene_.ngeom >= scene_.maxgeom) return;
  const auto [world_x, world_z] = World(x, y);
  const mjtNum size[3] = {radius, radius, radius}, pos[3] = {world_x, 0, world_z};
  mjv_initGeom(&scene_.geoms[scene_.ngeom++], mjGEOM_SPHERE, size, pos, nullptr, rgba);
}

void Renderer::Line(double x0, double y0, double x1, double y1, double pixels, const float rgba[4]) {
  Connector(mjGEOM_LINE, x0, y0, x1, y1, std::max(1.0, pixels * viewport_.height / kReferenceHeight), rgba);
}

void Renderer::Leg(const sim::TrajectorySample& s, const float rgba[4], double compliance,
                   const float tendon_rgba[4]) {
  if (!s.stance) return;
  const double share = std::clamp(s.leg_force / kForceScale, 0.0, 1.0);
  const double width = kLegWidthMin + share * (kLegWidthMax - kLegWidthMin);
  if (compliance == 0) {
    Capsule(s.foot_x, 0, s.x, s.y, width, rgba);
    return;
  }
  // The spring compresses by F/k along the leg; the muscle takes the rest of the leg's length.
  const double length = std::hypot(s.x - s.foot_x, s.y);
  const double spring = std::clamp(kSpringRestLength - s.leg_force * compliance, kShortestSpring, length);
  const double split_x = s.foot_x + (s.x - s.foot_x) * spring / length, split_y = s.y * spring / length;
  Capsule(s.foot_x, 0, split_x, split_y, width, tendon_rgba);
  Capsule(split_x, split_y, s.x, s.y, width, rgba);
}

const std::vector<unsigned char>& Renderer::Read() {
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

void Renderer::Connector(int type, double x0, double y0, double x1, double y1, double width,
                         const float rgba[4]) {
  if (scene_.ngeom >= scene_.maxgeom) return;
  mjvGeom* g = &scene_.geoms[scene_.ngeom++];
  mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
  const auto [a_x, a_z] = World(x0, y0);
  const auto [b_x, b_z] = World(x1, y1);
  mjv_makeConnector(g, type, width, a_x, 0, a_z, b_x, 0, b_z);
}

// The scene's copy of the ground plane turned by G, as the gait's points are.
void Renderer::TiltGround() {
  for (int i = 0; i < scene_.ngeom; ++i) {
    mjvGeom& g = scene_.geoms[i];
    if (g.objtype != mjOBJ_GEOM || g.objid != ground_geom_) continue;
    // Its frame's x axis along the slope, z along the ground's normal (columns of mat).
    const float c = static_cast<float>(cos_slope_), n = static_cast<float>(sin_slope_);
    const float mat[9] = {c, 0, -n, 0, 1, 0, n, 0, c};
    std::copy(mat, mat + 9, g.mat);
  }
}

}  // namespace gaitopt::render
