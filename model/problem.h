// The problem of Srinivasan & Ruina (Nature 2006, Methods): what one gait optimisation is asked.
//
// Units. Everything is dimensionless with m = g = l_max = 1: lengths in leg lengths, times in
// sqrt(l_max/g), forces in body weights, work in m g l_max. The stance foot is at x_c = 0, y is
// height above the ground, x points in the direction of travel along the ground.
//
// The model is a point mass on a massless telescoping leg: during stance (paper eq. 1)
//   x'' = F x / l,   y'' = -1 + F y / l,   l = sqrt(x^2 + y^2),
// during flight (eq. 2) x'' = 0, y'' = -1. The cost (eq. 3) is C = (1/D) * integral of [F l']^+ dt.
// On a slope of angle G (positive uphill; beyond the paper, docs/collisional.md, "On a slope") the
// frame is the ground's and only gravity turns: x'' = -sin G + F x / l, y'' = -cos G + F y / l, and
// in flight x'' = -sin G, y'' = -cos G. V and D are measured along the ground.
//
// Thread safety: plain values; copy freely.
#ifndef GAITOPT_MODEL_PROBLEM_H_
#define GAITOPT_MODEL_PROBLEM_H_

#include <Eigen/Core>
#include <cmath>
#include <limits>

namespace gaitopt {

// The fixed data of one optimal-control problem: what does not change during a solve.
struct GaitProblem {
  double speed = 0.5;         // V = average forward speed.
  double step_length = 0.5;   // D = distance between successive foot contacts.
  int intervals = 16;         // N = number of grid intervals over the stance (N + 1 force knots).
  double force_max = 1000.0;  // F_max, upper bound on every knot force [body weights].
  double force_min = 0.0;     // F_min, lower bound on every knot force (< 0 allows leg tension).
  double min_stance = 1e-3;   // epsilon, lower bound on the stance time tau_s.
  // Width of the smoothed positive part of the leg power: delta = c min(1, (V / V_s)^4) h with
  // c = `smoothing` and V_s = `smoothing_speed` (0: no speed factor). The factor keeps the
  // smoothing's share of the slow walking cost from growing like V^-4 (docs/transcription.md, T4).
  double smoothing = 0.01;
  double smoothing_speed = 0.7;
  // m, the end refinement of the stance grid (beyond the paper; docs/transcription.md, T11): the
  // m intervals next to each end of the stance are h/2, h/4, .., h/2^m long toward that end, where
  // every collisional gait has its impulses; the rest are h long. 0 is the paper's even grid.
  int end_refinement = 0;
  // G, the ground's angle [rad], positive uphill, |G| < 0.5; 0 is the paper's level ground.
  double slope = 0;
  // B1, B2 of the muscle-work cost C_w = (B1 W+ + B2 |W-|) / D, the objective (docs/collisional.md,
  // S2c); (1, 0) is the paper's C. Margaria's efficiencies give (4, 1/1.2). B1, B2 >= 0, B1 + B2 > 0.
  double positive_work_weight = 1;
  double negative_work_weight = 0;
  // c, k of the leg-swing cost (beyond the paper, which lists it first among what it neglects;
  // docs/swing-cost.md): a swing power c f^k per unit weight at the step frequency f = V / D.
  // c = 0 is the paper; c >= 0, k > 0 (Doke, Donelan & Kuo 2005 measured k of about 4).
  double swing_cost = 0;
  double swing_exponent = 4;
  // The free step (beyond the paper; docs/swing-cost.md, "The free step"): D becomes a decision
  // variable in [step_min, step_max], the last entry of the transcriptions' vectors, and
  // step_length is its value (a start's guess, a solve's result). false: D is fixed, the paper's.
  bool free_step = false;
  double step_min = 0.05;
  double step_max = 1.9;
  // k, the stiffness of a linear tendon in series with the muscle, k l_max / (m g) (beyond the
  // paper, which lists series elasticity among what it neglects; docs/transcription.md, "The series
  // tendon"). The mass moves as with the rigid leg; the muscle's power is F (l' + F'/k). Infinity
  // (the default) is the paper's rigid leg.
  double tendon_stiffness = std::numeric_limits<double>::infinity();
  // 1/k: 0 for the rigid leg (1/inf), where every tendon term drops out exactly.
  double tendon_compliance() const { return 1 / tendon_stiffness; }
  bool rigid_tendon() const { return std::isinf(tendon_stiffness); }

  // C_swing = c f^k / V, the swing cost per distance (SwingCostPerDistance).
  double swing_cost_per_distance() const;
  // Step period D / V, the upper bound of tau_s (no flight).
  double step_time() const { return step_length / speed; }
  // The longest step period the problem allows: D / V, or D_max / V with the free step.
  double longest_step_time() const { return (free_step ? step_max : step_length) / speed; }
  // d delta / d h = c min(1, (V / V_s)^4).
  double smoothing_per_h() const;
  // Gravity in the ground's frame [g]: (-sin G, -cos G); exactly (0, -1) at G = 0.
  double gravity_x() const;
  double gravity_y() const;
  // Whether the objective is the paper's C (weights (1, 0)).
  bool unweighted() const { return positive_work_weight == 1 && negative_work_weight == 0; }
  // Mechanical energy E = |v|^2 / 2 - g . r of a mass state (the potential of gravity in the ground
  // frame, 0 at the foot), whose change over the stance is the leg's net work there.
  double energy(double x, double y, double xdot, double ydot) const {
    return 0.5 * (xdot * xdot + ydot * ydot) - gravity_x() * x - gravity_y() * y;
  }
  // tau_s / h, the stance in interior intervals: N - 2m + 2 (1 - 2^-m) (N on the even grid). The
  // variable of the Richardson extrapolation, since every interval is a fixed multiple of h.
  double grid_size() const;
  // tau_k / tau_s of knot k = 0..N.
  double knot_fraction(int knot) const;
};

// The scale against which relative errors of a cost C are stated: |C|, or on a slope G, if larger,
// the lift per distance |sin G| that W+ or |W-| must supply (a passive downhill walk has C = 0;
// docs/collisional.md, S2b). |C| on level ground.
double CostErrorScale(double cost, double slope);

// The leg-swing cost per distance [m g]: a swing power c f^k at the step frequency f = V / D spent
// over the step's distance D in its period D / V, C_swing = c f^k / V = c V^(k-1) / D^k
// (docs/swing-cost.md). The same for every gait of (V, D); 0 at c = 0.
double SwingCostPerDistance(double speed, double step_length, double c, double k);

// d C_swing / d D and d^2 C_swing / d D^2 at (V, D): -k C_swing / D and k (k + 1) C_swing / D^2.
double SwingCostSlope(double speed, double step_length, double c, double k);
double SwingCostCurvature(double speed, double step_length, double c, double k);

// `problem` with D = step_length: the gait a free-step solve found, as the fixed-step problem that
// every reader of a gait (the exact integration, the classifier, the replay) takes.
GaitProblem AtStepLength(const GaitProblem& problem, double step_length);

// Throws std::invalid_argument, naming the field and its value, if `problem` is not well posed.
void ValidateProblem(const GaitProblem& problem);

// Layout of the decision vector z = (X0, Xdot0, Y0, Ydot0, F_0 .. F_N, tau_s), as in the paper.
struct DecisionLayout {
  static constexpr int kX0 = 0;
  static constexpr int kXdot0 = 1;
  static constexpr int kY0 = 2;
  static constexpr int kYdot0 = 3;
  static constexpr int kForce0 = 4;
  static int size(int intervals) { return intervals + 6; }
  static int stance_time(int intervals) { return intervals + 5; }
};

// Mass state (x, y, xdot, ydot) relative to the stance foot.
struct MassState {
  double x = 0, y = 0, xdot = 0, ydot = 0;
};

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_PROBLEM_H_
