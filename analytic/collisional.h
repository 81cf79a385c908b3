// The collisional gaits of docs/collisional.md in closed form: inverted-pendulum walking, impulsive
// and pendular running, flat walking, on level ground and on a slope, and the boundaries of the
// analytic gait map. Thread safety: pure functions.
#ifndef GAITOPT_ANALYTIC_COLLISIONAL_H_
#define GAITOPT_ANALYTIC_COLLISIONAL_H_

#include <optional>

#include "model/gait_label.h"

namespace gaitopt {

// Analytic costs of the collisional gaits (docs/collisional.md).
struct CollisionalWalk {
  double cost = 0;           // C_walk = D V_I^2 / (8 - 2 D^2)
  double pushoff_speed = 0;  // V_I, speed just before push-off
  double half_angle = 0;     // phi, asin(D/2)
  bool feasible = false;     // leg force >= 0 on the whole arc: V_I^2 <= cos(phi)
};
CollisionalWalk InvertedPendulumWalk(double speed, double step_length);
// C_run = D / (8 V^2).
double ImpulsiveRunCost(double speed, double step_length);

// One member of the pendular-running family (docs/collisional.md, P1-P4): heel strike at -phi, a
// constant-length arc to +phi, push-off along the leg, a ballistic flight landing at -phi on the
// next foot. phi = 0 is impulsive running; 2 sin(phi) = D is inverted-pendulum walking.
struct PendularRun {
  double angle = 0;            // phi [rad], in [0, asin(D/2)]
  double cost = 0;             // C = J^2 / (2 D)
  double arc_speed = 0;        // u, speed on the arc at +-phi
  double takeoff_xdot = 0;     // flight velocity (constant horizontal part)
  double takeoff_ydot = 0;     // vertical take-off speed, t_f / 2
  double pushoff_impulse = 0;  // J, radial velocity added at push-off (= removed at heel strike)
  double arc_time = 0;
  double flight_time = 0;
  double flight_fraction = 0;  // t_f / (D/V)
  bool feasible = false;       // leg force >= 0 on the arc (u^2 <= cos phi), or phi = 0
};
PendularRun PendularRunAt(double speed, double step_length, double angle);
// The cheapest feasible member over phi in [0, asin(D/2)].
PendularRun OptimalPendularRun(double speed, double step_length);

// Flat (level) walking at the highest constant height h = sqrt(1 - D^2/4) allowed by L <= 1:
// C_flat = D / (8 h), independent of V (docs/collisional.md, F1-F3; the paper's D/(8 sqrt(1-D^2))
// is inconsistent with its Fig. 4b).
struct FlatWalk {
  double cost = 0;
  double height = 0;
  bool feasible = true;  // the leg force l/h is always compressive
};
FlatWalk FlatWalking(double speed, double step_length);

// All collisional gaits at one (V, D), and the cheapest feasible among walking, pendular running
// and impulsive running.
struct CollisionalGaits {
  CollisionalWalk walking;
  double impulsive_running = 0;
  PendularRun pendular_running;  // the optimum over phi
  FlatWalk flat_walking;
  GaitLabel optimal = GaitLabel::kOther;
  // Cost of the optimal collisional gait: the optimum of the pendular family over phi, whose ends
  // are impulsive running (phi = 0) and inverted-pendulum walking (2 sin phi = D). The number every
  // optimised C_inf is compared with.
  double optimal_cost = 0;
  // Set only for a slope's gaits in these columns (a map on a slope): the optimum reaches the
  // lower bound max(0, sin G) of S2b, where many gaits tie and the label is not determined (S19);
  // or the pendular family's continuation stopped early, so optimal_cost is an upper bound.
  bool optimum_at_lower_bound = false;
  bool optimum_is_upper_bound = false;
};
CollisionalGaits Collisional(double speed, double step_length);

// The collisional gaits on a slope G (radians, positive uphill; docs/collisional.md, S3-S18),
// in the ground's frame with gravity (-sin G, -cos G). At G = 0 they are the level ground's.
//
// Inverted-pendulum walking: heel strike at -phi, the unit rigid leg's arc to +phi (not symmetric
// on a slope: faster at the lower end), push-off. Its works are the two impulses' (S9); on a
// periodic walk W+ + W- = D sin G.
struct SlopeWalk {
  double cost = 0;                // W+ / D
  double positive_work = 0;       // P^2 / 2, the push-off's
  double negative_work = 0;       // -H^2 / 2, the heel strike's
  double pushoff_impulse = 0;     // P (S8); >= 0 for a push
  double heelstrike_impulse = 0;  // H; >= 0 for a compressive collision
  double heelstrike_speed = 0;    // v0, at the start of the arc
  double pushoff_speed = 0;       // v1, at its end
  double half_angle = 0;          // phi = asin(D/2)
  double least_leg_force = 0;     // min over the arc of F = cos psi - v^2 (S5), at an end
  bool arc_passes_top = false;    // the arc crosses the true vertical
  bool feasible = false;          // P >= 0, H >= 0 and F >= 0 (S10)
};
// Throws std::invalid_argument where no arc is that slow (an arc that does not pass the top has a
// slowest traverse, S7) or the arguments are out of range.
SlopeWalk InvertedPendulumWalkOnSlope(double speed, double step_length, double slope);

// Impulsive running (S12-S15): one flight of D/V and an instantaneous bounce along the vertical.
struct SlopeRun {
  double cost = 0;  // W+ / D
  double positive_work = 0;
  double negative_work = 0;
};
SlopeRun ImpulsiveRunOnSlope(double speed, double step_length, double slope);

// Passive downhill walking (S17-S18): the walk with no push-off, whose heel strike dissipates just
// gravity's work D |sin G|. It exists at one speed V_passive(D, G) for G < 0 and D within a band;
// below that speed gaits with no positive work still exist (S19: a shorter rigid leg).
struct PassiveWalk {
  bool exists = false;
  std::optional<double> speed;  // V_passive, where the arc is traversed at all
  double heelstrike_speed = 0;  // v0 = v1 cos 2 phi
  double pushoff_speed = 0;     // v1, v1^2 = 2 |sin G| / (D (1 - D^2 / 4))
};
PassiveWalk PassiveWalking(double step_length, double slope);

// Pendular running on a slope (S16): heel strike at theta = -alpha, a rigid unit arc to beta (not
// symmetric on a slope), push-off, a flight of t_f; the family over t_f in (0, D/V] joins the walk
// (t_f -> 0) to the bounce (t_f = D/V, alpha = -G, beta = G).
struct SlopePendularRun {
  double cost = 0;  // J^2 / (2 D)
  double positive_work = 0;
  double negative_work = 0;
  double heelstrike_angle = 0;    // alpha [rad], from the ground's normal
  double pushoff_angle = 0;       // beta
  double flight_time = 0;         // t_f
  double flight_fraction = 0;     // t_f / (D/V)
  double pushoff_impulse = 0;     // J
  double heelstrike_impulse = 0;  // H
  double arc_entry_speed = 0;     // u0
  double arc_exit_speed = 0;      // u1
  bool feasible = false;          // J, H >= 0, u1 > 0, compressive at both ends
  // The continuation reached the walk (t_f -> 0). Where it stops early (at slow speeds and long
  // steps t_f turns back along the family), cost is that of the cheapest member found: an upper
  // bound on the family's optimum.
  bool complete = true;
};
// The cheapest feasible member (the reference's continuation and golden section); none where no
// member is feasible.
std::optional<SlopePendularRun> OptimalPendularRunOnSlope(double speed, double step_length, double slope);

// All collisional gaits at (V, D, G) and the cheapest feasible of walking, pendular running and
// impulsive running. (Gaits with no positive work below V_passive, S19, are not among them.)
struct SlopeCollisionalGaits {
  std::optional<SlopeWalk> walking;  // none where no arc is that slow
  SlopeRun impulsive_running;
  std::optional<SlopePendularRun> pendular_running;
  PassiveWalk passive_walking;
  GaitLabel optimal = GaitLabel::kOther;
  double optimal_cost = 0;
};
SlopeCollisionalGaits CollisionalOnSlope(double speed, double step_length, double slope);

// The walk's passive slope G_p < 0 at (V, D): the downhill slope on which the unit-leg walk at
// this speed needs no push-off (P = 0, S17), i.e. V_passive(D, G_p) = V. None where no slope in
// (-0.5, 0) gives it. Its mirror -G_p is the uphill slope whose walk has no heel-strike loss (S2e).
std::optional<double> PassiveSlope(double speed, double step_length);

// The least weighted cost over slopes (S21): the minimum over G in [slope_lo, slope_hi] of
// C_w*(G) = (B1 + B2) C*(G) - B2 sin G (S2c), C* the optimal collisional cost (CollisionalOnSlope),
// by a grid of spacing at most 0.01 and Brent's method around its least sample.
struct WeightedSlopeMinimum {
  double slope = 0;          // G [rad] at the minimum
  double cost_weighted = 0;  // C_w* there
  double cost = 0;           // C* there
  GaitLabel gait = GaitLabel::kOther;
};
WeightedSlopeMinimum LeastWeightedCostOverSlopes(double speed, double step_length,
                                                 double positive_work_weight, double negative_work_weight,
                                                 double slope_lo, double slope_hi);

// The one switch between level ground and a slope: the collisional gaits at (V, D, G) in the level
// ground's shape. At G = 0 exactly Collisional(V, D); on a slope CollisionalOnSlope's gaits in the
// same fields: the walk's cost, feasibility and push-off speed (NaN where no arc is that slow), the
// bounce's cost, the pendular optimum's cost and mean angle (alpha + beta) / 2, no flat walking (NaN:
// not derived on a slope), and the optimum, flagged where it reaches the lower bound max(0, sin G)
// (its label then undetermined) or is only an upper bound.
CollisionalGaits AnalyticOptimum(double speed, double step_length, double slope);

// The other half of that switch, for what needs the walk and the bounce but no optimum (a gait
// file's `analytic` block): the walk's cost, feasibility and push-off speed, none where no arc is
// that slow (level ground: V below about D/30, W3; a slope: S7), and the bounce's cost, from
// InvertedPendulumWalk and ImpulsiveRunCost at G = 0 exactly, else from the slope's S3-S15. It skips
// AnalyticOptimum's pendular family: 0.03 ms on a slope against AnalyticOptimum's 1.8 ms.
struct WalkAndRun {
  std::optional<CollisionalWalk> walking;
  double impulsive_running = 0;
};
WalkAndRun AnalyticWalkAndRun(double speed, double step_length, double slope);

// The step length a walker would choose at speed V with a leg-swing cost (docs/swing-cost.md): the
// minimum over D in [step_lo, step_hi] of C*(V, D; G) + C_swing(V, D), C* the optimal collisional
// cost (AnalyticOptimum) and C_swing = c V^(k-1) / D^k (SwingCostPerDistance); and the same minimum
// for each collisional gait alone, over the D where it is feasible. The sum is piecewise smooth in D
// (a kink where the optimal gait changes): a grid of spacing at most 0.01 finds the piece, Brent's
// method its minimum. Throws std::invalid_argument for a range outside (0, 2), a reversed one, c < 0
// or k <= 0.
struct FreeStepChoice {
  double step_length = 0;  // D*
  double cost = 0;         // C* + C_swing at D*, the minimum
  double cost_work = 0;    // C* (or the gait's C) at D*
  double cost_swing = 0;   // C_swing at D*
  GaitLabel gait = GaitLabel::kOther;
  bool at_lower_bound = false, at_upper_bound = false;  // D* at step_lo or step_hi (within 1e-6)
};
struct FreeStepGaits {
  FreeStepChoice optimum;
  // None where the gait is feasible nowhere in the range.
  std::optional<FreeStepChoice> walking, impulsive_running, pendular_running;
};
FreeStepGaits FreeStepCollisional(double speed, double slope, double swing_cost, double swing_exponent,
                                  double step_lo, double step_hi);

// Boundaries of the analytic gait map at one step length, as speeds V; empty where none exists
// in the speed range searched (docs/gait-map.md, "Analytic boundaries").
struct GaitBoundaries {
  std::optional<double> walk_to_pendular;       // walking stops being optimal
  std::optional<double> pendular_to_impulsive;  // the optimal pendular arc shrinks to nothing
  std::optional<double> walk_feasibility;       // V_I^2 = cos(phi): compression-only walking ends
};
GaitBoundaries AnalyticBoundaries(double step_length);
// The same on a slope G, from CollisionalOnSlope's optimum; walk_feasibility is where the walk's
// leg starts to pull at an end of its arc.
GaitBoundaries AnalyticBoundaries(double step_length, double slope);

}  // namespace gaitopt

#endif  // GAITOPT_ANALYTIC_COLLISIONAL_H_
