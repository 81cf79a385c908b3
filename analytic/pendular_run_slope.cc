// Pendular running on a slope (docs/collisional.md, "On a slope", S16): the family over the flight
// time from the walk to the bounce, each member by Newton's method on its two residuals, and the
// cheapest feasible member by continuation and golden section.
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "analytic/slope_arc.h"
#include "model/cost.h"
#include "model/problem.h"

namespace gaitopt {
namespace {

using slope_arc::CheckSlope;
using slope_arc::SegmentTime;
using slope_arc::TimeFromTop;

// Time on the unit rigid arc from psi_s to psi_e >= psi_s entered at speed u0 (S6 over any range),
// and the exit speed squared; false where the mass stalls on it.
bool ArcRange(double u0, double psi_s, double psi_e, double& time, double& exit_speed2) {
  const double ss = std::sin(0.5 * psi_s), se = std::sin(0.5 * psi_e);
  const double c = u0 * u0 - 4.0 * ss * ss;
  exit_speed2 = c + 4.0 * se * se;
  time = 0;
  if (psi_e <= psi_s) return true;
  if (psi_s <= 0 && psi_e >= 0) {
    if (c <= 0) return false;
    time = TimeFromTop(c, -psi_s) + TimeFromTop(c, psi_e);
    return true;
  }
  if (exit_speed2 <= 0) return false;
  time =
      SegmentTime(c, std::min(std::abs(psi_s), std::abs(psi_e)), std::max(std::abs(psi_s), std::abs(psi_e)));
  return true;
}

// One member (alpha, beta, t_f) of the pendular family (S16): heel strike at theta = -alpha, the
// rigid arc to beta, push-off, a flight of t_f. Its two residuals (the arc's energy, and the period
// against D/V) vanish on the family; false where the arc cannot be traversed.
struct PendularMember {
  double energy = 0, period = 0;
  double u0 = 0, u1 = 0, pushoff = 0, heelstrike = 0, least_leg_force = 0;
};

bool Member(double speed, double step, double slope, double alpha, double beta, double flight,
            PendularMember& m) {
  const double gx = -std::sin(slope), gy = -std::cos(slope);
  const double dx = step - std::sin(alpha) - std::sin(beta), dy = std::cos(alpha) - std::cos(beta);
  const double ox = dx / flight - 0.5 * gx * flight, oy = dy / flight - 0.5 * gy * flight;  // take-off
  const double lx = dx / flight + 0.5 * gx * flight, ly = dy / flight + 0.5 * gy * flight;  // landing
  m.u1 = ox * std::cos(beta) - oy * std::sin(beta);
  m.pushoff = ox * std::sin(beta) + oy * std::cos(beta);
  m.u0 = lx * std::cos(alpha) + ly * std::sin(alpha);
  m.heelstrike = lx * std::sin(alpha) - ly * std::cos(alpha);
  m.energy = m.u1 * m.u1 - m.u0 * m.u0 - 2.0 * (std::cos(alpha + slope) - std::cos(beta - slope));
  m.least_leg_force = std::min(std::cos(alpha + slope) - m.u0 * m.u0, std::cos(beta - slope) - m.u1 * m.u1);
  double time = 0, exit2 = 0;
  if (!(m.u0 > 0) || !ArcRange(m.u0, -alpha - slope, beta - slope, time, exit2)) return false;
  m.period = time + flight - step / speed;
  return true;
}

// (alpha, beta) of the member with flight time t_f, by Newton on the two residuals from `guess`
// (finite-difference Jacobian, step 1e-7, halved steps where the arc stalls), as the reference.
std::optional<SlopePendularRun> SolveMember(double speed, double step, double slope, double flight,
                                            double& alpha, double& beta) {
  PendularMember m, ma, mb;
  bool converged = false;
  for (int iteration = 0; iteration < 20; ++iteration) {
    if (!Member(speed, step, slope, alpha, beta, flight, m)) return std::nullopt;
    if (std::abs(m.energy) < 1e-14 && std::abs(m.period) < 1e-13) {
      converged = true;
      break;
    }
    const double h = 1e-7;
    if (!Member(speed, step, slope, alpha + h, beta, flight, ma) ||
        !Member(speed, step, slope, alpha, beta + h, flight, mb))
      return std::nullopt;
    const double a11 = (ma.energy - m.energy) / h, a21 = (ma.period - m.period) / h;
    const double a12 = (mb.energy - m.energy) / h, a22 = (mb.period - m.period) / h;
    const double det = a11 * a22 - a12 * a21;
    if (det == 0) return std::nullopt;
    const double da = (-m.energy * a22 + m.period * a12) / det, db = (-a11 * m.period + a21 * m.energy) / det;
    // Rounding-limited: near the top of a slow arc its time is so sensitive to the angles that the
    // period residual cannot fall below ~1e-11 D/V; a Newton step below 1e-13 rad is converged.
    if (std::abs(da) + std::abs(db) < 1e-13 && std::abs(m.energy) < 1e-12 &&
        std::abs(m.period) < 1e-9 * std::max(1.0, step / speed)) {
      converged = true;
      break;
    }
    double lambda = 1.0;
    PendularMember trial;
    while (lambda > 1e-6 &&
           !Member(speed, step, slope, alpha + lambda * da, beta + lambda * db, flight, trial))
      lambda *= 0.5;
    alpha += lambda * da;
    beta += lambda * db;
  }
  if (!converged || !Member(speed, step, slope, alpha, beta, flight, m)) return std::nullopt;
  SlopePendularRun r;
  r.heelstrike_angle = alpha;
  r.pushoff_angle = beta;
  r.flight_time = flight;
  r.flight_fraction = flight / (step / speed);
  r.arc_entry_speed = m.u0;
  r.arc_exit_speed = m.u1;
  r.pushoff_impulse = m.pushoff;
  r.heelstrike_impulse = m.heelstrike;
  r.positive_work = 0.5 * m.pushoff * m.pushoff;
  r.negative_work = -0.5 * m.heelstrike * m.heelstrike;
  r.cost = r.positive_work / step;
  r.feasible = m.pushoff >= 0 && m.heelstrike >= 0 && m.u1 > 0 && m.least_leg_force >= 0 && beta >= -alpha;
  return r;
}

}  // namespace

std::optional<SlopePendularRun> OptimalPendularRunOnSlope(double speed, double step_length, double slope) {
  CheckSlope(speed, step_length, slope, "pendular running on a slope");
  // S16: continuation in the flight time from the bounce (alpha, beta) = (-G, G), t_f = D/V,
  // towards the walk, t_f = (D/V)(1 - i/n)^2, then golden section in t_f around the cheapest
  // feasible sample. alpha is not monotone along the family on a slope: t_f parametrises it.
  constexpr int kSamples = 48, kSectionIterations = 40;
  const double period = step_length / speed;
  std::vector<SlopePendularRun> family;
  std::vector<std::pair<double, double>> angles;
  double alpha = -slope, beta = slope;
  double reached = period;  // the flight time of the last member solved
  for (int i = 0; i < kSamples; ++i) {
    const double target = period * (1.0 - double(i) / kSamples) * (1.0 - double(i) / kSamples);
    // Where Newton fails from the last member's angles (slow speeds: the arc barely clears its top),
    // approach the sample in smaller steps of t_f; the continuation ends where even 1/16 of the
    // step between samples fails (there t_f turns back along the family, SlopePendularRun::complete).
    std::optional<SlopePendularRun> m;
    double stride = target - reached;
    const double smallest = std::abs(stride) / 16;
    while (true) {
      const double flight = std::abs(target - reached) <= std::abs(stride) ? target : reached + stride;
      double a = alpha, b = beta;
      m = SolveMember(speed, step_length, slope, flight, a, b);
      if (m) {
        alpha = a;
        beta = b;
        reached = flight;
        if (flight == target) break;
        stride *= 2;
      } else if (std::abs(stride *= 0.5) < smallest) {
        break;
      }
    }
    if (!m || reached != target) break;
    family.push_back(*m);
    angles.emplace_back(alpha, beta);
  }
  const bool complete = static_cast<int>(family.size()) == kSamples;
  int best = -1;
  for (int i = 0; i < static_cast<int>(family.size()); ++i) {
    if (family[i].feasible && (best < 0 || family[i].cost < family[best].cost)) best = i;
  }
  if (best < 0) return std::nullopt;
  double a = family[std::max(best - 1, 0)].flight_time;
  double b = family[std::min(best + 1, static_cast<int>(family.size()) - 1)].flight_time;
  const auto at = [&](double flight) {
    double alpha_f = angles[best].first, beta_f = angles[best].second;
    std::optional<SlopePendularRun> m = SolveMember(speed, step_length, slope, flight, alpha_f, beta_f);
    if (m && !m->feasible) m.reset();
    return m;
  };
  const auto cost = [](const std::optional<SlopePendularRun>& m) {
    return m ? m->cost : std::numeric_limits<double>::infinity();
  };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  std::optional<SlopePendularRun> mc = at(c), md = at(d);
  for (int i = 0; i < kSectionIterations; ++i) {
    if (cost(mc) < cost(md)) {
      b = d;
      d = c;
      md = mc;
      c = b - g * (b - a);
      mc = at(c);
    } else {
      a = c;
      c = d;
      mc = md;
      d = a + g * (b - a);
      md = at(d);
    }
  }
  SlopePendularRun out = family[best];
  if (cost(mc) < out.cost) out = *mc;
  if (cost(md) < out.cost) out = *md;
  out.complete = complete;
  return out;
}

}  // namespace gaitopt
