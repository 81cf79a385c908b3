// The overlay: text and the leg-force inset drawn with MuJoCo's 2D functions over the scene.
#include "render/overlay.h"

#include <algorithm>
#include <cstdio>

namespace gaitopt::render {
namespace {

using L = DecisionLayout;

}  // namespace

// The figure's fixed parts: title, axes from zero, the force line clipped at kForceScale.
void FillForceFigure(mjvFigure& f, const ForceProfile& profile, const mjrRect& viewport) {
  mjv_defaultFigure(&f);
  std::snprintf(f.title, sizeof f.title, "F in body weights, peak %.*f", profile.peak < 10 ? 2 : 0,
                profile.peak);
  std::snprintf(f.xlabel, sizeof f.xlabel, "time in step");
  std::snprintf(f.xformat, sizeof f.xformat, "%%.2g");
  std::snprintf(f.yformat, sizeof f.yformat, "%%.2g");
  f.flg_extend = 0;
  f.flg_selection = 1;
  f.gridsize[0] = 2;
  f.gridsize[1] = 3;
  f.figurergba[3] = 0.5f;
  f.linewidth = 2.0f * viewport.height / static_cast<float>(kReferenceHeight);
  const float orange[3] = {0.95f, 0.6f, 0.2f};
  std::copy(orange, orange + 3, f.linergb[0]);
  const int points = std::min<int>(profile.time.size(), mjMAXLINEPNT);
  f.linepnt[0] = points;
  for (int i = 0; i < points; ++i) {
    f.linedata[0][2 * i] = static_cast<float>(profile.time[i]);
    f.linedata[0][2 * i + 1] = static_cast<float>(std::min(profile.force[i], kForceScale));
  }
  // Both axes from zero: the time from touchdown (the ticks read 0 there), the force from none.
  f.range[0][0] = 0;
  f.range[0][1] = static_cast<float>(profile.time.back());
  f.range[1][0] = 0;
  f.range[1][1] = static_cast<float>(kForceScale);
}

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string GaitText(const Caption& caption, double slope) {
  std::string text = caption.gait + ", V " + Fixed(caption.speed, 3) + ", D " + Fixed(caption.step, 3);
  if (slope != 0) text += ", G " + Fixed(slope, 3) + (slope > 0 ? " (uphill)" : " (downhill)");
  return text;
}

std::string CostLabel(const Caption& c) {
  return c.cost_source.empty() ? std::string("C") : c.cost_source;
}

void DrawText(Renderer& renderer, const std::string& labels, const std::string& values) {
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, renderer.viewport(), labels.c_str(), values.c_str(),
              renderer.context());
}

ForceProfile ForceOverOneStep(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z) {
  const int n = problem.intervals;
  const double stance_time = z[L::stance_time(n)];
  ForceProfile p;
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

ForceInset::ForceInset() : figure_(std::make_unique<mjvFigure>()) {}
ForceInset::~ForceInset() = default;

void ForceInset::Draw(Renderer& renderer, const ForceProfile& profile, double time_in_step) {
  const mjrRect& viewport = renderer.viewport();
  if (!filled_) {
    FillForceFigure(*figure_, profile, viewport);
    filled_ = true;
  }
  figure_->selection = static_cast<float>(time_in_step);
  // 35 % of the width: the title with a peak of 1000 body weights fits at every font scale.
  const int w = viewport.width * 35 / 100, h = viewport.height * 3 / 10;
  mjr_figure({viewport.width - w, viewport.height - h, w, h}, figure_.get(), renderer.context());
}

}  // namespace gaitopt::render
