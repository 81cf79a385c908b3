// gaitopt optimizer: the transcription of Srinivasan & Ruina (Nature 2006, Methods) and its solution.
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
#ifndef GAITOPT_OPTIMIZER_OPTIMIZER_H_
#define GAITOPT_OPTIMIZER_OPTIMIZER_H_

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

  // Step period D / V, the upper bound of tau_s (no flight).
  double step_time() const { return step_length / speed; }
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

// Smoothed cost, constraints and their exact gradients at one decision vector.
// Equalities (4 M): periodicity x_f - x_0 - D, y_f - y_0, xdot_f - xdot_0, ydot_f - ydot_0, then
// with M > 1 shooting segments the continuity u(tau_kj) - s_j of each segment start j = 1..M-1.
// Inequalities (N + 1): leg length L(tau_i) - 1 <= 0 at every knot.
struct TranscriptionValues {
  double cost = 0;                      // smoothed C
  Eigen::RowVectorXd cost_gradient;     // dC/dz
  Eigen::VectorXd equality;             // size 4
  Eigen::MatrixXd equality_jacobian;    // 4 x n
  Eigen::VectorXd inequality;           // size N + 1
  Eigen::MatrixXd inequality_jacobian;  // (N + 1) x n
};

// The paper's transcription: stance integrated knot to knot with forward sensitivities, ballistic
// flight in closed form. Owns its integration workspace; one instance per thread.
// With segments M > 1 (M divides N) it is a multiple-shooting variant, not the paper's: the states
// s_j = (x, y, xdot, ydot) at the knots j N/M, j = 1..M-1, are appended to z as decision variables
// and tied by continuity equalities; it conditions long unstable stances (docs/transcription.md).
class Transcription {
 public:
  explicit Transcription(const GaitProblem& problem, int segments = 1);
  ~Transcription();
  Transcription(const Transcription&) = delete;
  Transcription& operator=(const Transcription&) = delete;

  const GaitProblem& problem() const;
  int segments() const;
  int num_variables() const;
  // Simple bounds on z: the paper's epsilon <= tau_s <= D/V and F_min <= F_i <= F_max, plus a box
  // on the initial state wide enough never to bind at an optimum (docs/transcription.md).
  Eigen::VectorXd lower_bounds() const;
  Eigen::VectorXd upper_bounds() const;

  // Evaluates everything at z; a repeated call with the same z returns the cached values.
  const TranscriptionValues& Evaluate(const Eigen::Ref<const Eigen::VectorXd>& z);
  // Worst violation of constraints and bounds at z (equality |.|, inequality and bounds positive part).
  double MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& z);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A gait evaluated exactly: the unsmoothed cost with the work integral split at every zero of the
// leg power, and the states at every knot.
struct GaitTrajectory {
  std::vector<double> time;        // tau_i, i = 0..N (i h on the even grid)
  std::vector<MassState> knots;    // state at tau_i
  std::vector<double> leg_force;   // F_i
  std::vector<double> leg_length;  // L(tau_i)
  std::vector<double> leg_speed;   // L'(tau_i)
  double stance_time = 0;          // tau_s
  double flight_time = 0;          // D/V - tau_s
  MassState takeoff;               // state at the end of stance
  MassState touchdown_next;        // state after the flight, relative to the same foot
  double positive_work = 0;        // integral of [F l']^+
  double negative_work = 0;        // integral of [F l']^- (<= 0)
  double cost = 0;                 // C = positive_work / D
  double cost_negative = 0;        // |W-| / D = C - sin G on a periodic gait (S2a)
  double cost_weighted = 0;        // C_w = (B1 W+ + B2 |W-|) / D (S2c); C at the paper's weights
};

// Integrates the gait z of `problem` exactly (tolerance 1e-12 per interval). With M - 1 segment
// starts s_1..s_{M-1} (M divides N) the integration restarts from s_j at knot j N/M: the gait as
// the multiple-shooting transcription holds it, for stances too unstable for one shot of z.
GaitTrajectory EvaluateGait(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                            const std::vector<MassState>& segment_starts = {});

// Gait labels, in the paper's terms.
enum class GaitLabel { kWalking, kImpulsiveRunning, kPendularRunning, kOther };
const char* GaitLabelName(GaitLabel label);
std::optional<GaitLabel> ParseGaitLabel(const std::string& name);

// Features a classification rests on, all measured on the finest-grid trajectory.
struct GaitFeatures {
  double flight_fraction = 0;    // t_f / (D/V)
  double stance_fraction = 0;    // tau_s / (D/V)
  double pendular_fraction = 0;  // share of the stance time in intervals with |L'| < 0.02 at both knots
  double peak_force = 0;         // max F_i
  int force_pulses = 0;          // maximal runs of knots with F_i above 5% of the peak
  GaitLabel label = GaitLabel::kOther;
};
GaitFeatures ClassifyGait(const GaitProblem& problem, const GaitTrajectory& trajectory);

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

// Outcome of one NLopt solve.
enum class SolveStatus { kConverged, kInfeasible, kFailed };
const char* SolveStatusName(SolveStatus status);
std::optional<SolveStatus> ParseSolveStatus(const std::string& name);

// kFinest: a coarser grid solved again from the finest grid's solution (Optimize).
enum class StartKind { kWalking, kRunning, kPendular, kRandom, kWarm, kNeighbour, kFinest };
const char* StartKindName(StartKind kind);

// A start point z on some grid of N intervals and, where it comes from a known motion (a pendulum
// arc, a solved gait), that motion's mass states at the N + 1 knots: the segment starts of
// multiple shooting. Without them the single shot of z is used, which over a long stance near the
// top of the pendulum drifts exponentially from the motion z was built from.
struct StartPoint {
  Eigen::VectorXd z;
  std::vector<MassState> knot_states;  // N + 1 states, or empty
  // A gait judged on its segment starts (SolveRecord::segment_starts), or one Optimize solved by
  // multiple shooting: its single shot misses the tolerance, so Optimize solves from it by multiple
  // shooting straight away.
  bool single_shot_misses = false;
};

struct SolveOptions;
struct SolveRecord;

// An NLP solver other than the paper's SLSQP for the solves of Optimize, supplied by a library that
// links one (ipopt/: IpoptSolver). optimizer/ knows only this interface.
struct ExternalSolver {
  std::string name;  // recorded in every SolveRecord and gait file, e.g. "ipopt"
  // Its settings, recorded in the gait file's provenance.
  std::vector<std::pair<std::string, double>> settings;
  // Options a user set by the solver's own names and values (`--ipopt-option`), also recorded.
  std::vector<std::pair<std::string, std::string>> user_options;
  // One solve of `problem` from `start`; `from_solved_gait` where the start is a solved gait of the
  // same (V, D) on another grid (a warm start). The record is judged as SolveFrom's: converged only
  // where the gait it holds meets options.feasibility_tol by our own integration.
  std::function<SolveRecord(const GaitProblem& problem, const StartPoint& start, bool from_solved_gait,
                            const SolveOptions& options)>
      solve;
};

// Thrown where SolveOptions::stop was set: the work was abandoned, not failed, so nothing of it is
// reported as a result (a sweep records no cell for it).
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};
inline bool StopRequested(const std::atomic<bool>* stop) {
  return stop && stop->load(std::memory_order_relaxed);
}

// Options of the multi-start, multi-grid solve.
struct SolveOptions {
  std::vector<int> intervals = {8, 16, 32};  // grid sizes N, solved in increasing order
  int starts = 4;                 // K seeded starts per grid: walking-, running-, pendular-like, then random
  std::uint64_t seed = 1;         // seed of the random starts
  double feasibility_tol = 1e-7;  // max violation above which a result is labelled infeasible
  int max_evaluations = 0;        // per solve; 0 means 300 + 40 N, on a slope 4 (300 + 40 N)
  double ftol_rel = 1e-10;
  double xtol_rel = 1e-10;
  // Seeded and extra starts on every grid (true), or on the coarsest only, the finer grids then
  // starting from the previous grid's best (a continuation in N, as the map uses).
  bool starts_on_every_grid = true;
  // The force variables scaled to move the continuity residual as much as the states do (T10).
  // Optimize sets it for the solves that continue from a solved gait, where it halves the time of
  // a fine-grid solve; from a guess, the unscaled problem picks its basin better.
  bool equilibrate_forces = false;
  // Refinement (docs/transcription.md, T9): while the linear and quadratic extrapolations of C
  // disagree by more than refine_tol (relative), or the finest C is still 1.5 C_inf or more, or
  // C_inf lies below the least-work collisional gait by more than refine_tol, a grid twice the
  // finest is added, started from the finest solution, up to max_intervals. 0: the grids
  // of `intervals` only.
  double refine_tol = 0;
  int max_intervals = 64;
  // Further starts, e.g. a solved neighbour's, of any grid; resampled, and used on the grids that
  // get the seeded starts.
  std::vector<StartPoint> extra_starts;
  // A start that does not converge is tried again through multiple shooting, then polished by the
  // paper's single shooting: with the smallest divisor of N that is at least this many segments and
  // at least half the step period D/V (segments of at most two pendulum e-folding times). 1: never.
  int shooting_segments = 8;
  // Threads for the independent solves of Optimize: the starts of one grid, and the coarser grids
  // solved again from the finest. 0: all cores. The result does not depend on it, bit for bit
  // (apart from the solves' seconds): each solve has its own transcription, and the records keep
  // the order of the starts.
  int jobs = 1;
  // Set from any thread (a Ctrl-C handler, a Python caller) to abandon the work: every solve stops
  // at its next evaluation and Optimize throws Interrupted. Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
  // The solver of every solve; null: the paper's SLSQP. A start it does not converge from is solved
  // by SLSQP as before (single, then multiple shooting) on grids of at most
  // slsqp_fallback_max_intervals intervals, where SLSQP's dense algebra is affordable.
  std::shared_ptr<const ExternalSolver> solver;
  int slsqp_fallback_max_intervals = 64;
};

// Record of one solve: one grid, one start.
struct SolveRecord {
  int intervals = 0;
  int segments = 1;  // 1: the paper's single shooting; > 1: multiple shooting, then single
  StartKind start = StartKind::kRandom;
  int start_index = 0;
  SolveStatus status = SolveStatus::kFailed;
  std::string solver = "slsqp";  // "slsqp", or the ExternalSolver's name
  std::string solver_result;     // the solver's own result code, or the exception text
  double cost = 0;               // exact C at the returned point
  double smoothed_cost = 0;      // the objective NLopt minimised
  double max_violation = 0;
  // SLSQP: objective evaluations (iterations plus line-search trials); IPOPT: its iterations.
  int evaluations = 0;
  double seconds = 0;
  Eigen::VectorXd z;
  // Empty, or the segment starts the gait was judged with (the multiple-shooting point, where the
  // single shot of z cannot reach the tolerance): then z with these restarts is the gait.
  std::vector<MassState> segment_starts;
};

// Result of the whole multi-grid solve.
struct OptimizeResult {
  GaitProblem problem;  // at the finest grid
  SolveOptions options;
  std::vector<SolveRecord> solves;  // every start on every grid
  std::vector<int> best_per_grid;   // index into solves of the best feasible solve per grid, -1 if none
  int solve_index = -1;             // index into solves of the reported solve (finest grid)
  SolveStatus status = SolveStatus::kFailed;  // of the reported solve
  Eigen::VectorXd z;                          // the reported solve's point
  std::vector<MassState> segment_starts;      // the reported solve's, usually empty
  GaitTrajectory trajectory;                  // of z with segment_starts
  GaitFeatures features;
  double max_violation = 0;
  std::optional<double> cost_extrapolated;            // linear fit C = C_inf + a/N on the two finest
  std::optional<double> cost_extrapolated_quadratic;  // C = C_inf + a/N + b/N^2 on the three finest
  // The same fits of C_w (S2c) through the same grids; C's at the paper's weights (1, 0).
  std::optional<double> cost_weighted_extrapolated;
  std::optional<double> cost_weighted_extrapolated_quadratic;
  // p of C = C_inf + a N^-p through the three finest grids: about 1 where the extrapolation in 1/N
  // can be trusted (docs/transcription.md, "Starts, grids and extrapolation", T8).
  std::optional<double> observed_order;
  double seconds = 0;
};

// Start points for a grid of N intervals. The walking- and pendular-like starts follow a pendulum
// arc and carry its knot states; the running-like and random starts are decision vectors only.
StartPoint WalkingStart(const GaitProblem& problem);
StartPoint PendularStart(const GaitProblem& problem);
Eigen::VectorXd RunningStart(const GaitProblem& problem);
Eigen::VectorXd RandomStart(const GaitProblem& problem, std::uint64_t seed, int index);
// Resamples z from its grid (of the same end refinement) onto `problem`'s grid, interpolating the
// piecewise-linear force in time.
Eigen::VectorXd ResampleDecision(const Eigen::Ref<const Eigen::VectorXd>& z, const GaitProblem& problem);
// Resamples a start onto `problem`'s grid: z as ResampleDecision, the knot states by cubic Hermite
// interpolation in time.
StartPoint ResampleStart(const StartPoint& start, const GaitProblem& problem);
// A solved gait z of `problem` (with its segment starts, if any) as a start, with the knot states
// of its exact integration.
StartPoint SolvedStart(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                       const std::vector<MassState>& segment_starts = {});

// One SLSQP solve from z0 on problem's grid.
SolveRecord SolveFrom(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z0,
                      const SolveOptions& options);
// SLSQP on the multiple-shooting variant with `segments` segments from `start` (segment states from
// its knot states, else from its single shot), then on the paper's transcription from the result;
// judged as the latter.
SolveRecord SolveFromMultipleShooting(const GaitProblem& problem, const StartPoint& start, int segments,
                                      const SolveOptions& options);

// Multi-start on each grid of options.intervals, each grid also warm-started from the previous
// grid's best, then Richardson extrapolation in 1/N. `base` gives V, D and the bounds.
OptimizeResult Optimize(const GaitProblem& base, const SolveOptions& options);

// Richardson extrapolation of C(n) to 1/n -> 0, fitting C_inf + sum_k a_k n^-k through the last
// `order + 1` points (order 1: linear, 2: quadratic). n is each grid's GaitProblem::grid_size(),
// tau_s / h, which is N on the paper's even grid.
double ExtrapolateCost(const std::vector<double>& grid_sizes, const std::vector<double>& costs, int order);

// "The answer" of a multi-grid solve, one number for every output (CLI, report, video, README):
// the quadratic C_inf where three grids converged, else the linear C_inf, else C of the finest
// grid. Its estimated error is |quadratic - linear| C_inf where both exist (the refinement's own
// test, T9), else empty.
struct CostAnswer {
  double value = 0;
  const char* source = "";  // "C_inf (quadratic)", "C_inf (linear)" or "C (finest grid)"
  std::optional<double> estimated_error;
};
CostAnswer AnswerCost(double finest_cost, std::optional<double> cost_extrapolated,
                      std::optional<double> cost_extrapolated_quadratic);
// The answer of a finished multi-grid solve (C of its finest grid, its C_inf fits).
CostAnswer AnswerCost(const OptimizeResult& result);

// What a user must read before trusting the answer of `result`, one sentence each; empty where
// there is nothing to say or the solve did not converge. (1) The answer lies below the optimal
// collisional gait's cost (CollisionalGaits::optimal_cost, the least cost of any compression-only
// gait as N -> infinity; docs/collisional.md) by more than its estimated error (0 where it has
// none), beyond a rounding margin of 1e-9 relative; not checked with leg tension allowed
// (F_min < 0), where cheaper gaits exist, nor below V ~ D/30, where the collisional optimum has no
// closed form here. (2) Refinement was asked for (refine_tol > 0) and stopped with the estimated
// error still above refine_tol (relative).
std::vector<std::string> OptimizeWarnings(const OptimizeResult& result);

// Observed order of convergence through the last three points (n1 < n2 < n3, grid sizes as in
// ExtrapolateCost): the p for which C = C_inf + a n^-p fits them, the root of
// (n1^-p - n2^-p) / (n2^-p - n3^-p) = (C1 - C2) / (C2 - C3) in [1/16, 16]. Empty where C(n) is not
// monotone on them, changes by less than 1e-9 (relative) across them, or no such p exists.
std::optional<double> ObservedOrder(const std::vector<double>& grid_sizes, const std::vector<double>& costs);

}  // namespace gaitopt

#endif  // GAITOPT_OPTIMIZER_OPTIMIZER_H_
