// Private to render/: one side-view picture of a replayed gait with MuJoCo's renderer, and what
// the video and the still share (the samples behind a picture, the frame's size and colours).
#ifndef GAITOPT_RENDER_SCENE_H_
#define GAITOPT_RENDER_SCENE_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <utility>
#include <vector>

#include "render/gl_context.h"
#include "render/render.h"

namespace gaitopt::render {

constexpr float kLegRgba[4] = {0.20f, 0.35f, 0.70f, 1.0f};
// A series tendon's spring, drawn from the foot (docs/tendon.md, "The video").
constexpr float kTendonRgba[4] = {0.24f, 0.62f, 0.37f, 1.0f};
// The spring's drawn rest length l_s0 [l_max]: the model fixes only its stiffness, so the picture
// takes half the longest leg, and the spring's drawn length l_s0 - F/k (at least kShortestSpring).
constexpr double kSpringRestLength = 0.5, kShortestSpring = 0.02;
constexpr float kFootRgba[4] = {0.15f, 0.15f, 0.15f, 1.0f};
constexpr float kTraceRgba[4] = {0.85f, 0.55f, 0.15f, 1.0f};
// Lines are drawn unlit where shadows are on (the still): darker, to look like the lit trace.
constexpr float kStillTraceRgba[4] = {0.70f, 0.38f, 0.08f, 1.0f};
// Force [mg] at the top of the inset and of the leg's width: twice the weight, so that the
// pendular phases (F ~ 0.5-1 mg) show their shape and the impulses of collisional gaits
// (F ~ 30-1000 mg over a few knots) run off the top.
constexpr double kForceScale = 2.0;
constexpr double kFootRadius = 0.03;
constexpr double kGhostRadius = 0.05;     // the mass at earlier instants of a still
constexpr double kReferenceHeight = 480;  // frame height [pixels] of MuJoCo's 100 % font
// MuJoCo steps of the replay behind a picture (one sample each).
constexpr double kSampleStep = 1e-3;

// The mass and leg interpolated at time t (samples are RK4 steps, far finer than frames).
sim::TrajectorySample At(const std::vector<sim::TrajectorySample>& s, double t);

// The simulated time of `steps` steps; throws std::runtime_error beyond 1000 time units (1e6 samples).
double CheckDuration(int steps, const GaitProblem& problem);

// MuJoCo's smallest font (50 %) draws as large as its 100 %: a frame lower than kReferenceHeight
// is drawn at the smallest integer multiple of its size at least that high (within the model's
// off-screen buffer) and averaged down, so that text, inset and lines keep their share of it.
int Supersampling(const mjModel* m, int width, int height);

// One renderer: GL context, MuJoCo visual state and its own mjData, pixel buffer. Owned by and used
// on one thread (the GL context is current on the thread that made it); the model is only read, so
// renderers of one sim::Model may run on several threads at once.
class Renderer {
 public:
  // Draws at `scale` times width x height (Supersampling) and averages scale x scale blocks. On a
  // slope G every point of the gait (given in the ground's frame, as the replay's) is turned by G
  // into the world, and so is the ground plane in the scene, so that the screen shows the slope
  // rising (G > 0) or falling to the right; the model itself is not touched.
  Renderer(const sim::Model& model, int width, int height, int scale, bool shadows, double slope = 0);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Puts the mass at `s` and the foot at its contact point, and fills the scene from MuJoCo. Only
  // kinematics: no callbacks run (they are process-wide and belong to the replay).
  void Pose(const sim::TrajectorySample& s, double look_x, double distance);

  void Sphere(double x, double y, double radius, const float rgba[4]);
  void Capsule(double x0, double y0, double x1, double y1, double width, const float rgba[4]) {
    Connector(mjGEOM_CAPSULE, x0, y0, x1, y1, width, rgba);
  }
  // A line `pixels` wide at 480 pixels' height, scaled with the frame: a trace of hundreds of
  // segments costs what one capsule does.
  void Line(double x0, double y0, double x1, double y1, double pixels, const float rgba[4]);
  // The leg in stance, its width growing with the leg force F from kLegWidthMin at 0 to
  // kLegWidthMax at kForceScale and above. With a series tendon of compliance 1/k > 0 the leg is two
  // tones: the spring from the foot, kSpringRestLength - F/k long (in `tendon_rgba`), then the muscle.
  void Leg(const sim::TrajectorySample& s, const float rgba[4], double compliance = 0,
           const float tendon_rgba[4] = kTendonRgba);

  void Render() { mjr_render(viewport_, &scene_, &context_); }
  // The frame, width x height, bottom row first.
  const std::vector<unsigned char>& Read();

  // For 2D drawing over the rendered scene (overlay.h).
  mjrContext* context() { return &context_; }
  const mjrRect& viewport() const { return viewport_; }

 private:
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  void Connector(int type, double x0, double y0, double x1, double y1, double width, const float rgba[4]);
  // A point (x along the ground, y normal to it) in the world's (x, z): turned by G about the y axis.
  std::pair<double, double> World(double x, double y) const {
    return {cos_slope_ * x - sin_slope_ * y, sin_slope_ * x + cos_slope_ * y};
  }
  void TiltGround();

  const mjModel* model_;
  std::unique_ptr<mjData, DataDeleter> data_;  // freed also when the GL context after it fails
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
};

}  // namespace gaitopt::render

#endif  // GAITOPT_RENDER_SCENE_H_
