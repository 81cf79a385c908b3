// The stroboscopic still: the mass and leg at evenly spaced instants in one picture, with the trace
// of the centre of mass (like the paper's Fig. 1 b-d).
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/encoder.h"
#include "render/overlay.h"
#include "render/render.h"
#include "render/scene.h"

namespace gaitopt::render {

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
  renderer.Pose(last, 0.5 * span + 0.5 * z[DecisionLayout::kX0],
                (1.2 + 1.0 * span) * std::max(1.0, 1.6 / aspect));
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
    const float tendon[4] = {kTendonRgba[0], kTendonRgba[1], kTendonRgba[2], fade};
    renderer.Leg(s, leg, problem.tendon_compliance(), tendon);
    if (k + 1 < o.instances) renderer.Sphere(s.x, s.y, kGhostRadius, mass);
  }
  Encoder encoder(path, o.width, o.height, 1, true);
  renderer.Render();
  if (o.overlay) {
    DrawText(renderer, "gait\n" + CostLabel(caption),
             GaitText(caption, problem.slope) + "\n" + Fixed(caption.cost, 6));
  }
  encoder.Write(renderer.Read());
  encoder.Finish();
}

}  // namespace gaitopt::render
