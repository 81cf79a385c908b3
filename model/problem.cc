// The problem's validation and its derived quantities: smoothing width, gravity, grid.
#include "model/problem.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace gaitopt {
namespace {

constexpr double kMaxStepTime = 1000.0;

template <class T>
void Require(bool ok, const char* name, T value, const char* what) {
  if (ok) return;
  std::ostringstream msg;
  msg << name << " = " << value << ": " << what;
  throw std::invalid_argument(msg.str());
}

}  // namespace

void ValidateProblem(const GaitProblem& p) {
  Require(std::isfinite(p.speed) && p.speed > 0, "speed", p.speed, "must be finite and positive");
  Require(std::isfinite(p.step_length) && p.step_length > 0 && p.step_length < 2, "step", p.step_length,
          "must lie in (0, 2): a leg of length 1 spans at most 2");
  Require(p.intervals >= 2, "knots", p.intervals, "must be at least 2");
  Require(p.end_refinement >= 0 && p.end_refinement <= 10, "end-refinement", p.end_refinement,
          "must lie in 0..10");
  if (p.intervals < 2 * p.end_refinement) {
    throw std::invalid_argument("knots = " + std::to_string(p.intervals) +
                                ": must be at least 2 m = " + std::to_string(2 * p.end_refinement) +
                                " with end-refinement m = " + std::to_string(p.end_refinement));
  }
  // A period of thousands of pendulum times is far outside the model's range and would only keep
  // the integrator busy (an inverted pendulum grows errors as e^t).
  Require(p.step_time() <= kMaxStepTime, "speed", p.speed, "gives a step period D/V above 1000 time units");
  Require(std::isfinite(p.slope) && std::abs(p.slope) < 0.5, "slope", p.slope,
          "must lie in (-0.5, 0.5) radians");
  Require(std::isfinite(p.positive_work_weight) && p.positive_work_weight >= 0, "work-weights B1",
          p.positive_work_weight, "must be finite and >= 0");
  Require(std::isfinite(p.negative_work_weight) && p.negative_work_weight >= 0, "work-weights B2",
          p.negative_work_weight, "must be finite and >= 0");
  Require(p.positive_work_weight + p.negative_work_weight > 0, "work-weights B1 + B2",
          p.positive_work_weight + p.negative_work_weight, "must be positive");
  Require(std::isfinite(p.swing_cost) && p.swing_cost >= 0, "swing-cost c", p.swing_cost,
          "must be finite and >= 0");
  Require(std::isfinite(p.swing_exponent) && p.swing_exponent > 0, "swing-cost k", p.swing_exponent,
          "must be finite and positive");
  if (p.free_step) {
    Require(std::isfinite(p.step_min) && p.step_min > 0 && p.step_min < 2, "free-step A", p.step_min,
            "must lie in (0, 2)");
    Require(std::isfinite(p.step_max) && p.step_max > p.step_min && p.step_max < 2, "free-step B", p.step_max,
            "must lie in (A, 2)");
    Require(p.step_length >= p.step_min && p.step_length <= p.step_max, "step", p.step_length,
            "must lie within the free step's bounds");
    Require(p.longest_step_time() <= kMaxStepTime, "speed", p.speed,
            "gives a step period D_max/V above 1000 time units");
  }
  Require(!std::isnan(p.tendon_stiffness) && p.tendon_stiffness > 0, "tendon-stiffness", p.tendon_stiffness,
          "must be positive (inf: a rigid leg, the paper's)");
  Require(std::isfinite(p.force_max) && p.force_max > 0, "force-max", p.force_max,
          "must be finite and positive");
  Require(std::isfinite(p.force_min) && p.force_min < p.force_max, "force-min", p.force_min,
          "must be finite and below force-max");
  Require(std::isfinite(p.min_stance) && p.min_stance > 0, "min-stance", p.min_stance,
          "must be finite and positive");
  // The stance lasts at least epsilon and at most the step period: V and D leave no room for it.
  if (!(p.min_stance < p.step_time())) {
    std::ostringstream msg;
    msg << "speed = " << p.speed << " with step = " << p.step_length
        << " gives a step period D/V = " << p.step_time()
        << ", not longer than the minimum stance time min-stance = " << p.min_stance;
    throw std::invalid_argument(msg.str());
  }
  Require(std::isfinite(p.smoothing) && p.smoothing >= 0, "smoothing", p.smoothing,
          "must be finite and non-negative");
  Require(std::isfinite(p.smoothing_speed) && p.smoothing_speed >= 0, "smoothing-speed", p.smoothing_speed,
          "must be finite and non-negative");
}

double SwingCostPerDistance(double speed, double step_length, double c, double k) {
  if (c == 0) return 0;
  return c * std::pow(speed / step_length, k) / speed;
}

double SwingCostSlope(double speed, double step_length, double c, double k) {
  return -k * SwingCostPerDistance(speed, step_length, c, k) / step_length;
}

double SwingCostCurvature(double speed, double step_length, double c, double k) {
  return k * (k + 1) * SwingCostPerDistance(speed, step_length, c, k) / (step_length * step_length);
}

GaitProblem AtStepLength(const GaitProblem& problem, double step_length) {
  GaitProblem p = problem;
  p.step_length = step_length;
  p.free_step = false;
  return p;
}

double GaitProblem::swing_cost_per_distance() const {
  return SwingCostPerDistance(speed, step_length, swing_cost, swing_exponent);
}

double GaitProblem::smoothing_per_h() const {
  if (smoothing_speed == 0) return smoothing;
  const double ratio = speed / smoothing_speed;
  return ratio >= 1 ? smoothing : smoothing * ratio * ratio * ratio * ratio;
}

double CostErrorScale(double cost, double slope) {
  return std::max(std::abs(cost), std::abs(std::sin(slope)));
}

double GaitProblem::gravity_x() const {
  return -std::sin(slope);
}

double GaitProblem::gravity_y() const {
  return -std::cos(slope);
}

double GaitProblem::grid_size() const {
  return intervals - 2 * end_refinement + 2 * (1 - std::ldexp(1.0, -end_refinement));
}

double GaitProblem::knot_fraction(int knot) const {
  // Interval j < m from the start is h 2^(j - m), so the first k <= m span h (2^k - 1) 2^-m.
  const int m = end_refinement;
  const auto from_start = [&](int k) {
    return k <= m ? (std::ldexp(1.0, k) - 1) * std::ldexp(1.0, -m) : (1 - std::ldexp(1.0, -m)) + (k - m);
  };
  if (2 * knot > intervals) return 1.0 - from_start(intervals - knot) / grid_size();
  return from_start(knot) / grid_size();
}

}  // namespace gaitopt
