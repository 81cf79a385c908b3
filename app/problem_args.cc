// The problem and the solver's options from the flags the optimising subcommands share (optimize,
// map, slopes, run): built here once, with every check and its message.
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "app/commands.h"
#include "app/internal.h"
#include "app/ranges.h"
#include "app/solver.h"

namespace gaitopt::cli {
namespace {

// Which of the flags only some subcommands have a subcommand's arguments have, by name: the force
// bounds (optimize), the smoothing (optimize, map), the work weights (optimize, run, slopes), the
// evaluations per solve (optimize), the threads (optimize, map, slopes).
template <class A, class = void>
struct HasForceBounds : std::false_type {};
template <class A>
struct HasForceBounds<A, std::void_t<decltype(std::declval<const A&>().force_max)>> : std::true_type {};
template <class A, class = void>
struct HasSmoothing : std::false_type {};
template <class A>
struct HasSmoothing<A, std::void_t<decltype(std::declval<const A&>().smoothing)>> : std::true_type {};
template <class A, class = void>
struct HasWorkWeights : std::false_type {};
template <class A>
struct HasWorkWeights<A, std::void_t<decltype(std::declval<const A&>().work_weights)>> : std::true_type {};
template <class A, class = void>
struct HasMaxEvaluations : std::false_type {};
template <class A>
struct HasMaxEvaluations<A, std::void_t<decltype(std::declval<const A&>().max_evaluations)>>
    : std::true_type {};
template <class A, class = void>
struct HasFreeStep : std::false_type {};
template <class A>
struct HasFreeStep<A, std::void_t<decltype(std::declval<const A&>().free_step)>> : std::true_type {};
template <class A, class = void>
struct HasJobs : std::false_type {};
template <class A>
struct HasJobs<A, std::void_t<decltype(std::declval<const A&>().jobs)>> : std::true_type {};

}  // namespace

ProblemSetup BuildProblems(const ProblemArgs& args, const OwnChecks& own) {
  CheckSolveArgs(args.knots, args.starts);
  CheckRefineArgs(args.refine, args.max_knots, args.knots);
  if (own.after_grids) own.after_grids();
  if (args.work_weights.size() != 2) {
    throw UsageError("--work-weights: expected two numbers B1,B2, got " +
                     std::to_string(args.work_weights.size()));
  }
  if (args.swing_cost.empty() || args.swing_cost.size() > 2) {
    throw UsageError("--swing-cost: expected c or c,k, got " + std::to_string(args.swing_cost.size()) +
                     " numbers");
  }
  std::pair<double, double> free_range;
  if (args.free_step) free_range = ParseStepRange("--free-step", args.free_step_range);
  ProblemSetup setup;
  for (const ProblemPoint& point : args.points) {
    GaitProblem p;
    p.speed = point.speed;
    p.step_length = point.step;
    if (args.free_step) {
      if (point.step != 0)
        throw UsageError("--free-step: the step length is what it finds; leave out --step");
      // D is the solve's; the seeded starts take each gait's analytic best D (docs/swing-cost.md).
      p.free_step = true;
      std::tie(p.step_min, p.step_max) = free_range;
      p.step_length = 0.5 * (p.step_min + p.step_max);
    }
    p.slope = point.slope;
    p.force_max = args.force_max;
    p.force_min = args.force_min;
    p.min_stance = args.min_stance;
    p.smoothing = args.smoothing;
    p.smoothing_speed = args.smoothing_speed;
    p.end_refinement = args.end_refinement;
    p.positive_work_weight = args.work_weights[0];
    p.negative_work_weight = args.work_weights[1];
    p.swing_cost = args.swing_cost[0];
    if (args.swing_cost.size() == 2) p.swing_exponent = args.swing_cost[1];
    p.tendon_stiffness = args.tendon_stiffness;
    // Checked on every grid (the end refinement needs N >= 2 m); N is left at the finest.
    try {
      for (int n : args.knots) {
        p.intervals = n;
        ValidateProblem(p);
      }
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--") + e.what());
    }
    setup.problems.push_back(p);
  }
  if (own.before_solver) own.before_solver();
  if (args.max_evaluations < 0) throw UsageError("--max-evaluations must be >= 0");
  Jobs(args.jobs);
  SolveOptions& o = setup.options;
  o.intervals = args.knots;
  o.starts = args.starts;
  o.seed = args.seed;
  o.max_evaluations = args.max_evaluations;
  o.refine_tol = args.refine;
  o.max_intervals = args.max_knots;
  o.jobs = args.jobs;
  SetSolver(args.solver, args.ipopt_options, o);
  return setup;
}

template <class Args>
ProblemArgs ProblemArgsOf(const Args& a, std::vector<ProblemPoint> points) {
  ProblemArgs p;
  p.points = std::move(points);
  p.knots = a.knots;
  p.starts = a.starts;
  p.seed = a.seed;
  p.refine = a.refine;
  p.max_knots = a.max_knots;
  p.end_refinement = a.end_refinement;
  p.solver = a.solver;
  p.ipopt_options = a.ipopt_options;
  p.swing_cost = a.swing_cost;
  p.tendon_stiffness = a.tendon_stiffness;
  if constexpr (HasForceBounds<Args>::value) {
    p.force_max = a.force_max;
    p.force_min = a.force_min;
    p.min_stance = a.min_stance;
  }
  if constexpr (HasSmoothing<Args>::value) {
    p.smoothing = a.smoothing;
    p.smoothing_speed = a.smoothing_speed;
  }
  if constexpr (HasWorkWeights<Args>::value) p.work_weights = a.work_weights;
  if constexpr (HasMaxEvaluations<Args>::value) p.max_evaluations = a.max_evaluations;
  if constexpr (HasJobs<Args>::value) p.jobs = a.jobs;
  if constexpr (HasFreeStep<Args>::value) {
    p.free_step = a.free_step;
    p.free_step_range = a.free_step_range;
  }
  return p;
}

template ProblemArgs ProblemArgsOf(const OptimizeArgs&, std::vector<ProblemPoint>);
template ProblemArgs ProblemArgsOf(const MapArgs&, std::vector<ProblemPoint>);
template ProblemArgs ProblemArgsOf(const RunArgs&, std::vector<ProblemPoint>);
template ProblemArgs ProblemArgsOf(const SlopesArgs&, std::vector<ProblemPoint>);
template ProblemArgs ProblemArgsOf(const ChooseArgs&, std::vector<ProblemPoint>);

}  // namespace gaitopt::cli
