// Private to render/: the 2D drawing over a rendered scene, the text in the bottom-left corner and
// the leg-force inset in the top-right one, and the words they show.
#ifndef GAITOPT_RENDER_OVERLAY_H_
#define GAITOPT_RENDER_OVERLAY_H_

#include <memory>
#include <string>
#include <vector>

#include "render/scene.h"

namespace gaitopt::render {

// v with `digits` decimals.
std::string Fixed(double v, int digits);
// The overlay's gait line: label, V, D, and the slope G where there is one.
std::string GaitText(const Caption& caption, double slope);
// The cost's name: its source, or "C".
std::string CostLabel(const Caption& c);

// Text in the bottom-left corner, at the frame's font scale: `labels` and `values` line by line.
void DrawText(Renderer& renderer, const std::string& labels, const std::string& values);

// The leg force over one step, piecewise linear between the knots (the transcription's F), zero
// in flight, from touchdown (t = 0) to the step's end: the points of the inset.
struct ForceProfile {
  std::vector<double> time, force;
  double peak = 0;
};
ForceProfile ForceOverOneStep(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z);

// The inset's figure: its title in body weights with the peak force, the time from touchdown
// (0) to the step's end and the force from 0 to kForceScale, the line clipped there.
void FillForceFigure(mjvFigure& f, const ForceProfile& profile, const mjrRect& viewport);

// The inset in the top-right corner: F over one step and the current instant (a vertical line).
// Owned by one renderer's thread, like the renderer.
class ForceInset {
 public:
  ForceInset();
  ~ForceInset();
  void Draw(Renderer& renderer, const ForceProfile& profile, double time_in_step);

 private:
  std::unique_ptr<mjvFigure> figure_;  // ~800 kB: on the heap; filled at the first Draw
  bool filled_ = false;
};

}  // namespace gaitopt::render

#endif  // GAITOPT_RENDER_OVERLAY_H_
