// The command layer without the binary: arguments -> options -> problem (OptimizeSetup and the
// shared builder), the map's ranges, the thread count, the error types and where each is thrown.
#include "app/commands.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

#include "app/internal.h"
#include "app/solver.h"
#include "map/sweep.h"
#include "util/interrupt.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// The message of the UsageError `f` throws; fails the test if it throws none or another type.
template <typename F>
std::string UsageMessage(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a UsageError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no UsageError";
  return "";
}

OptimizeArgs Walk() {
  OptimizeArgs a;
  a.speed = 0.5;
  a.step = 0.5;
  return a;
}

TEST(OptimizeSetupTest, TheDefaultsReachTheProblemAndTheOptions) {
  const auto [p, o] = OptimizeSetup(Walk());
  EXPECT_EQ(p.speed, 0.5);
  EXPECT_EQ(p.step_length, 0.5);
  EXPECT_EQ(p.intervals, 32);  // the finest of --knots
  EXPECT_EQ(p.force_max, 1e5);
  EXPECT_EQ(p.force_min, 0.0);
  EXPECT_EQ(p.min_stance, 1e-3);
  EXPECT_EQ(p.smoothing, GaitProblem{}.smoothing);
  EXPECT_EQ(p.smoothing_speed, GaitProblem{}.smoothing_speed);
  EXPECT_EQ(p.end_refinement, 2);
  EXPECT_EQ(p.slope, 0.0);
  EXPECT_TRUE(p.unweighted());
  EXPECT_EQ(o.intervals, (std::vector<int>{8, 16, 32}));
  EXPECT_EQ(o.starts, 4);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_EQ(o.max_evaluations, 0);
  EXPECT_EQ(o.refine_tol, 2e-5);
  EXPECT_EQ(o.max_intervals, 256);
  EXPECT_EQ(o.jobs, 0);  // all cores, for Optimize
  // --solver auto: IPOPT (SLSQP where it fails) where this build has it, else the paper's SLSQP.
  if (cli::IpoptVersion().empty()) {
    EXPECT_EQ(o.solver, nullptr);
  } else {
    ASSERT_NE(o.solver, nullptr);
    EXPECT_EQ(o.solver->name, "ipopt");
  }
  EXPECT_FALSE(o.starts_on_every_grid);
}

TEST(OptimizeSetupTest, TheSlopeAndTheWorkWeightsReachTheProblem) {
  OptimizeArgs a = Walk();
  a.slope = -0.1;
  a.work_weights = {4, 0.8};
  a.knots = {6, 12};
  a.end_refinement = 0;
  a.seed = 7;
  a.jobs = 2;
  a.max_evaluations = 500;
  const auto [p, o] = OptimizeSetup(a);
  EXPECT_EQ(p.slope, -0.1);
  EXPECT_EQ(p.positive_work_weight, 4.0);
  EXPECT_EQ(p.negative_work_weight, 0.8);
  EXPECT_EQ(p.intervals, 12);
  EXPECT_EQ(p.end_refinement, 0);
  EXPECT_EQ(o.intervals, (std::vector<int>{6, 12}));
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.jobs, 2);
  EXPECT_EQ(o.max_evaluations, 500);
}

// Each check's message, as the CLI prints it after "gaitopt: error: ".
TEST(OptimizeSetupTest, EachCheckNamesItsFlag) {
  const auto message = [](auto edit) {
    OptimizeArgs a = Walk();
    edit(a);
    return UsageMessage([&] { OptimizeSetup(a); });
  };
  EXPECT_EQ(message([](OptimizeArgs& a) { a.knots = {}; }), "--knots: at least one grid size is needed");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.knots = {8, 1}; }), "--knots: N = 1 must be at least 2");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.knots = {5000}; }),
            "--knots: N = 5000 is above the supported 4096");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.starts = 0; }), "--starts = 0: must be at least 1");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.refine = 1; }), "--refine = 1: must be in [0, 1)");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.max_knots = 1; }), "--max-knots = 1: must be in [2, 4096]");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.work_weights = {1}; }),
            "--work-weights: expected two numbers B1,B2, got 1");
  EXPECT_EQ(message([](OptimizeArgs& a) {
              a.work_weights = {1, -1};
            }),
            "--work-weights B2 = -1: must be finite and >= 0");
  EXPECT_EQ(
      message([](OptimizeArgs& a) { a.speed = 0; }).rfind("--speed = 0: must be finite and positive", 0), 0u);
  EXPECT_EQ(message([](OptimizeArgs& a) { a.slope = -0.7; }),
            "--slope = -0.7: must lie in (-0.5, 0.5) radians");
  EXPECT_EQ(message([](OptimizeArgs& a) {
              a.knots = {4, 8}, a.end_refinement = 3;
            }),
            "--knots = 4: must be at least 2 m = 6 with end-refinement m = 3");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.max_evaluations = -1; }), "--max-evaluations must be >= 0");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.jobs = 5000; }),
            "--jobs = 5000: must lie in 0..1024 (0: all cores)");
  EXPECT_EQ(message([](OptimizeArgs& a) { a.solver = "snopt"; }).rfind("--solver snopt: unknown solver", 0),
            0u);
  EXPECT_EQ(message([](OptimizeArgs& a) {
              a.solver = "slsqp";
              a.ipopt_options = {"max_iter=2"};
            }),
            "--ipopt-option max_iter=2: needs --solver ipopt or auto");
}

// Of two bad flags, the one checked first is named: the grids before the problem, the problem
// before the solver's flags.
TEST(OptimizeSetupTest, TheChecksKeepTheirOrder) {
  OptimizeArgs a = Walk();
  a.starts = 0;
  a.slope = 0.9;
  a.solver = "snopt";
  EXPECT_EQ(UsageMessage([&] { OptimizeSetup(a); }), "--starts = 0: must be at least 1");
  a.starts = 1;
  EXPECT_EQ(UsageMessage([&] { OptimizeSetup(a); }), "--slope = 0.9: must lie in (-0.5, 0.5) radians");
}

ProblemArgs TwoPoints() {
  ProblemArgs a;
  a.points = {{0.5, 0.5, 0.0}, {1.5, 0.5, 0.1}};
  a.knots = {6, 12};
  return a;
}

TEST(BuildProblemsTest, OneProblemPerPointWithTheSharedFlags) {
  ProblemArgs a = TwoPoints();
  a.work_weights = {4, 1 / 1.2};
  a.smoothing = 0.02;
  a.force_max = 50;
  const ProblemSetup s = BuildProblems(a);
  ASSERT_EQ(s.problems.size(), 2u);
  EXPECT_EQ(s.problems[1].speed, 1.5);
  EXPECT_EQ(s.problems[1].slope, 0.1);
  for (const GaitProblem& p : s.problems) {
    EXPECT_EQ(p.intervals, 12);
    EXPECT_EQ(p.positive_work_weight, 4.0);
    EXPECT_EQ(p.negative_work_weight, 1 / 1.2);
    EXPECT_EQ(p.smoothing, 0.02);
    EXPECT_EQ(p.force_max, 50.0);
  }
  EXPECT_EQ(s.options.intervals, (std::vector<int>{6, 12}));
}

// Every point is checked, not only the first.
TEST(BuildProblemsTest, EveryPointIsChecked) {
  ProblemArgs a = TwoPoints();
  a.points.push_back({0.5, 2.5, 0.0});
  EXPECT_EQ(UsageMessage([&] { BuildProblems(a); }).rfind("--step = 2.5: must lie in (0, 2)", 0), 0u);
}

// A subcommand's own checks run where it always made them: after the grids, and between the
// problems and the solver's flags.
TEST(BuildProblemsTest, OwnChecksRunBetweenTheShared) {
  std::vector<std::string> order;
  OwnChecks own;
  own.after_grids = [&] { order.push_back("after_grids"); };
  own.before_solver = [&] { order.push_back("before_solver"); };
  BuildProblems(TwoPoints(), own);
  EXPECT_EQ(order, (std::vector<std::string>{"after_grids", "before_solver"}));

  ProblemArgs bad_grid = TwoPoints();
  bad_grid.knots = {1};
  order.clear();
  UsageMessage([&] { BuildProblems(bad_grid, own); });
  EXPECT_TRUE(order.empty());

  ProblemArgs bad_point = TwoPoints();
  bad_point.points[1].slope = 0.7;
  order.clear();
  UsageMessage([&] { BuildProblems(bad_point, own); });
  EXPECT_EQ(order, (std::vector<std::string>{"after_grids"}));

  ProblemArgs bad_solver = TwoPoints();
  bad_solver.solver = "snopt";
  order.clear();
  OwnChecks refuse;
  refuse.before_solver = [] { throw UsageError("own"); };
  EXPECT_EQ(UsageMessage([&] { BuildProblems(bad_solver, refuse); }), "own");
}

TEST(MapRangesTest, ParsesBothFormsAndChecksEachValue) {
  const auto [speeds, steps] = MapRanges("0.5:2.0:4", "0.5,1.5", "--speeds", "--step-lengths");
  EXPECT_EQ(speeds, (std::vector<double>{0.5, 1.0, 1.5, 2.0}));  // both ends included
  EXPECT_EQ(steps, (std::vector<double>{0.5, 1.5}));
  const auto message = [](const char* speeds, const char* steps) {
    return UsageMessage([&] { MapRanges(speeds, steps, "--map-speeds", "--map-steps"); });
  };
  EXPECT_EQ(message("0,1", "0.5"), "--map-speeds: speed 0 must be positive");
  EXPECT_EQ(message("1", "0.5,2"), "--map-steps: step 2 must lie in (0, 2)");
  EXPECT_EQ(message("0.01", "0.5"), "--map-speeds: V = 0.01 is below D/25 for D = 0.5");
  EXPECT_EQ(message("x", "0.5"), "--map-speeds: 'x' is not a finite number");
  EXPECT_EQ(message("1:0:5", "0.5"), "--map-speeds: stop 0 is below start 1");
  EXPECT_EQ(message("1", "0.5:1:0"), "--map-steps: count '0' must be a whole number >= 1 (zero cells)");
  // A value twice would be solved twice; out of order too is refused, naming the value.
  EXPECT_EQ(message("0.5,0.5,0.6", "0.5"),
            "--map-speeds: 0.5 is repeated; the values must be increasing, each once");
  EXPECT_EQ(message("0.5", "1.0,0.5"),
            "--map-steps: 0.5 follows 1.0; the values must be increasing, each once");
  EXPECT_EQ(message("0.5:0.5:3", "0.5"),
            "--map-speeds: 0.5 is repeated; the values must be increasing, each once");
}

// The keys of `collisional`'s JSON, recursively (a null gait stands for its object's keys).
void ExpectSameKeys(const nlohmann::json& level, const nlohmann::json& slope, const std::string& path) {
  ASSERT_TRUE(level.is_object() && slope.is_object()) << path;
  for (auto it = level.begin(); it != level.end(); ++it)
    EXPECT_TRUE(slope.contains(it.key())) << path + it.key();
  for (auto it = slope.begin(); it != slope.end(); ++it)
    EXPECT_TRUE(level.contains(it.key())) << path + it.key();
  for (auto it = level.begin(); it != level.end(); ++it) {
    if (it->is_object() && slope.contains(it.key()) && slope[it.key()].is_object())
      ExpectSameKeys(*it, slope[it.key()], path + it.key() + ".");
  }
}

TEST(CollisionalReportTest, OneShapeOnLevelGroundAndOnASlope) {
  CollisionalArgs args;
  args.speed = 0.5;
  args.step = 0.5;
  const nlohmann::json level = CollisionalReport(args);
  args.slope = -0.1;
  const nlohmann::json slope = CollisionalReport(args);
  ExpectSameKeys(level, slope, "");
  for (const char* gait : {"walking", "impulsive_running", "pendular_running", "passive_walking"}) {
    EXPECT_TRUE(level[gait].is_object()) << gait;
    EXPECT_TRUE(slope[gait].is_object()) << gait;
  }
  EXPECT_TRUE(level["flat_walking"].is_object());
  EXPECT_TRUE(slope["flat_walking"].is_null());  // not derived on a slope
  EXPECT_EQ(level["passive_walking"]["exists"], false);
  EXPECT_TRUE(level["walking"]["positive_work"].is_null());
  EXPECT_EQ(level["lower_bound"], 0.0);
  EXPECT_GT(level["optimal_cost"].get<double>(), 0.0);
}

TEST(JobsTest, ZeroIsAllCoresAndTheRangeIsChecked) {
  EXPECT_EQ(Jobs(3), 3);
  EXPECT_EQ(Jobs(kMaxJobs), kMaxJobs);
  EXPECT_EQ(Jobs(0), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_EQ(UsageMessage([] { Jobs(-1); }), "--jobs = -1: must lie in 0..1024 (0: all cores)");
  EXPECT_EQ(UsageMessage([] { Jobs(kMaxJobs + 1); }), "--jobs = 1025: must lie in 0..1024 (0: all cores)");
}

// The three kinds of error are told apart by type: bad input, a failing environment, and an
// interrupt, which is no runtime error at all (no catch of runtime_error swallows it).
TEST(ErrorTypesTest, EachKindIsItsOwnType) {
  static_assert(std::is_base_of_v<std::runtime_error, UsageError>);
  static_assert(std::is_base_of_v<std::runtime_error, EnvironmentError>);
  static_assert(!std::is_base_of_v<UsageError, EnvironmentError>);
  static_assert(!std::is_base_of_v<EnvironmentError, UsageError>);
  static_assert(std::is_base_of_v<std::exception, Interrupted>);
  static_assert(!std::is_base_of_v<std::runtime_error, Interrupted>);
  EXPECT_STREQ(Interrupted().what(), "interrupted");
  EXPECT_EQ(kExitUsage, 2);
  EXPECT_EQ(kExitEnvironment, 1);
  EXPECT_EQ(kExitInterrupted, 130);
  EXPECT_EQ(kExitInfeasible, 3);
  EXPECT_EQ(kExitFailed, 4);
}

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("gaitopt_app_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// A folder that was there when the flags were checked and is gone at write time: the environment.
using WriteOutputTest = ScratchDir;
TEST_F(WriteOutputTest, AFolderGoneAtWriteTimeIsAnEnvironmentError) {
  const std::string path = (dir_ / "out" / "gait.json").string();
  fs::create_directories(dir_ / "out");
  CheckWritable(path);
  fs::remove_all(dir_ / "out");
  try {
    WriteOutput(path, "{}\n");
    FAIL() << "no error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// A map folder holding another sweep's cells is refused before any work, naming the flag that
// differs with its value there and here; the folder is left as it was.
using MapFolderTest = ScratchDir;
TEST_F(MapFolderTest, AnotherSweepsCellsAreRefusedNamingTheFlag) {
  MapArgs args;
  args.speeds = "0.5,1.0";
  args.steps = "0.5";
  args.curve_steps = "";
  args.out_dir = (dir_ / "map").string();
  const MapSweeps plan = PlanMap(args);
  ASSERT_EQ(plan.specs.size(), 1u);
  CheckMapFolder(plan, kMapFlags);  // no cells yet
  SweepSpec other = plan.specs[0];
  other.solve.intervals = {6};
  { const SweepLedger ledger(other); }  // the header of a sweep with --knots 6
  std::ifstream in(other.cells_path);
  const std::string before((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string message = UsageMessage([&] { CheckMapFolder(plan, kMapFlags); });
  EXPECT_NE(message.find("cells.jsonl holds a sweep of other options (--knots: [6] there, [8,16,32] here)"),
            std::string::npos)
      << message;
  MapFlagNames run_names = kMapFlags;
  run_names["knots"] = "--grids";
  EXPECT_NE(UsageMessage([&] { CheckMapFolder(plan, run_names); }).find("(--grids: [6] there"),
            std::string::npos);
  std::ifstream again(other.cells_path);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>()), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "map"), fs::directory_iterator()), 1);
  // The same sweep resumes.
  fs::remove(other.cells_path);
  { const SweepLedger ledger(plan.specs[0]); }
  CheckMapFolder(plan, kMapFlags);
}

// A model named by --model that MuJoCo refuses is bad input.
TEST(LoadModelTest, ABadModelPathIsBadInput) {
  EXPECT_NE(UsageMessage([] { LoadModel("/nonexistent/m.xml"); }).find("cannot load MJCF"),
            std::string::npos);
  EXPECT_NE(LoadModel(""), nullptr);  // the shipped model
}

}  // namespace
}  // namespace gaitopt::cli
