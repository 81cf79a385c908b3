// The gait file: a lossless round trip, and clear refusals of damaged files.
#include "io/gait_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

using nlohmann::json;

class GaitFileTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GaitProblem p;
    p.speed = 0.6;
    p.step_length = 0.6;
    SolveOptions o;
    o.intervals = {6, 12};
    o.starts = 2;
    result_ = new OptimizeResult(Optimize(p, o));
  }
  static void TearDownTestSuite() { delete result_; }

  static json Document() { return GaitFileToJson(MakeGaitFile(*result_, {{"test", true}})); }

  static std::string ErrorOf(const json& j) {
    try {
      GaitFileFromJson(j);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }

  static std::string Printed(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }

  static OptimizeResult* result_;
};
OptimizeResult* GaitFileTest::result_ = nullptr;

TEST_F(GaitFileTest, RoundTripIsLossless) {
  const json original = Document();
  const GaitFile parsed = GaitFileFromJson(json::parse(original.dump()));
  EXPECT_EQ(GaitFileToJson(parsed), original);
  EXPECT_EQ(parsed.decision, result_->z);
  EXPECT_EQ(parsed.cost, result_->trajectory.cost);
  EXPECT_EQ(parsed.gait, result_->features.label);
}

TEST_F(GaitFileTest, HasThePublicKeys) {
  const json j = Document();
  for (const char* key : {"schema", "speed", "step", "gait", "cost", "cost_extrapolated", "observed_order",
                          "status", "max_violation", "solves", "knots", "provenance"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"t", "x", "y", "xdot", "ydot", "F", "leg_length", "flight_time"}) {
    EXPECT_TRUE(j["knots"].contains(key)) << key;
  }
  EXPECT_EQ(j["solves"].size(), result_->solves.size());
  for (const char* key : {"knots", "start", "status", "cost", "violation", "iterations", "seconds"}) {
    EXPECT_TRUE(j["solves"][0].contains(key)) << key;
  }
}

TEST_F(GaitFileTest, RefusesAnotherSchema) {
  json j = Document();
  j["schema"] = "gaitopt.gait/0";
  EXPECT_NE(ErrorOf(j).find("schema"), std::string::npos);
}

TEST_F(GaitFileTest, RefusesMissingAndNonFiniteFields) {
  json missing = Document();
  missing.erase("speed");
  EXPECT_NE(ErrorOf(missing).find("missing field 'speed'"), std::string::npos);
  json nan = Document();
  nan["decision"][2] = std::nan("");  // serialised as null
  EXPECT_NE(ErrorOf(json::parse(nan.dump())).find("decision"), std::string::npos);
  json text = Document();
  text["step"] = "half";
  EXPECT_NE(ErrorOf(text).find("'step' is not a number"), std::string::npos);
}

TEST_F(GaitFileTest, RefusesKnotsThatDisagreeWithTheDecisionVector) {
  json j = Document();
  j["knots"]["y"][3] = j["knots"]["y"][3].get<double>() + 1e-6;
  EXPECT_NE(ErrorOf(j).find("knots.y[3]"), std::string::npos);
}

TEST_F(GaitFileTest, RefusesAnEditedNumberNamingTheFieldAndBothValues) {
  // Every stored number that is a function of z is recomputed on reading and must agree to 1e-9
  // (relative): an edit in the sixth digit is refused with one line naming the field, the stored
  // and the recomputed value; a change within the tolerance (a rebuild's rounding) is accepted.
  const json original = Document();
  const double cost = original["cost"].get<double>();
  json edited = original;
  edited["cost"] = cost * (1 + 1e-6);
  const std::string error = ErrorOf(edited);
  EXPECT_NE(error.find("field 'cost' = "), std::string::npos) << error;
  EXPECT_NE(error.find(Printed(cost * (1 + 1e-6))), std::string::npos) << error;
  EXPECT_NE(error.find(Printed(result_->trajectory.cost)), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  json rounded = original;
  rounded["cost"] = cost * (1 + 1e-11);
  EXPECT_EQ(ErrorOf(rounded), "");
  rounded["cost"] = cost * (1 - 1e-11);
  EXPECT_EQ(ErrorOf(rounded), "");

  const auto refused = [&](const std::string& field, const std::function<void(json&)>& edit) {
    json j = original;
    edit(j);
    const std::string e = ErrorOf(j);
    EXPECT_NE(e.find("field '" + field + "' = "), std::string::npos) << field << ": " << e;
  };
  const auto scale = [](json& v, double factor) { v = v.get<double>() * factor; };
  refused("positive_work", [&](json& j) { scale(j["positive_work"], 1.001); });
  refused("negative_work", [&](json& j) { scale(j["negative_work"], 0.999); });
  refused("knots.stance_time", [&](json& j) { scale(j["knots"]["stance_time"], 1 + 1e-8); });
  refused("features.flight_fraction", [&](json& j) { j["features"]["flight_fraction"] = 0.3; });
  refused("features.stance_fraction", [&](json& j) { scale(j["features"]["stance_fraction"], 0.99); });
  refused("features.pendular_fraction", [&](json& j) { j["features"]["pendular_fraction"] = 0.9; });
  refused("features.peak_force", [&](json& j) { scale(j["features"]["peak_force"], 2); });
  refused("features.force_pulses",
          [&](json& j) { j["features"]["force_pulses"] = j["features"]["force_pulses"].get<int>() + 1; });
  refused("gait", [&](json& j) { j["gait"] = "pendular_running"; });
  // Two grids: the linear fit through their costs, and no quadratic fit.
  ASSERT_EQ(original["grid_solutions"].size(), 2u);
  refused("cost_extrapolated", [&](json& j) { scale(j["cost_extrapolated"], 1 - 1e-6); });
  refused("cost_extrapolated", [&](json& j) { scale(j["grid_solutions"][0]["cost"], 1.01); });
  refused("cost_extrapolated_quadratic", [&](json& j) { j["cost_extrapolated_quadratic"] = cost; });
  refused("grid_solutions[1].cost", [&](json& j) { scale(j["grid_solutions"][1]["cost"], 1.01); });
  // The linear fit through N = 6, 12 on the even grid: C_inf = 2 C(12) - C(6), here by hand.
  const double c6 = original["grid_solutions"][0]["cost"].get<double>();
  EXPECT_NEAR(original["cost_extrapolated"].get<double>(), 2 * cost - c6, 1e-12);
  for (const double knots : {1e300, 6.5, 24.0, 1.0}) {
    json bad = original;
    bad["grid_solutions"][0]["knots"] = knots;
    EXPECT_NE(ErrorOf(bad).find("grid_solutions[0].knots"), std::string::npos)
        << knots << ": " << ErrorOf(bad);
  }
  // A file written before grid_solutions existed keeps its extrapolation unchecked.
  json old = original;
  old.erase("grid_solutions");
  scale(old["cost_extrapolated"], 1.01);
  EXPECT_EQ(ErrorOf(old), "");
}

TEST_F(GaitFileTest, TheQuadraticFitAndTheOrderAreRecomputedFromThreeGrids) {
  GaitProblem p = result_->problem;
  SolveOptions o;
  o.intervals = {4, 8, 16};
  o.starts = 1;
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  ASSERT_TRUE(r.cost_extrapolated_quadratic.has_value());
  const json original = GaitFileToJson(MakeGaitFile(r, {{"test", true}}));
  EXPECT_EQ(ErrorOf(original), "");
  // The quadratic fit through n = 4, 8, 16 (C = C_inf + a/n + b/n^2), by hand:
  // C_inf = (8 C(16) - 6 C(8) + C(4)) / 3.
  const json& g = original["grid_solutions"];
  const double quadratic =
      (8 * g[2]["cost"].get<double>() - 6 * g[1]["cost"].get<double>() + g[0]["cost"].get<double>()) / 3;
  EXPECT_NEAR(original["cost_extrapolated_quadratic"].get<double>(), quadratic, 1e-12);
  json edited = original;
  edited["cost_extrapolated_quadratic"] = quadratic * (1 + 1e-7);
  EXPECT_NE(ErrorOf(edited).find("field 'cost_extrapolated_quadratic' = "), std::string::npos)
      << ErrorOf(edited);
  if (original["observed_order"].is_number()) {
    json order = original;
    order["observed_order"] = original["observed_order"].get<double>() + 0.01;
    EXPECT_NE(ErrorOf(order).find("field 'observed_order' = "), std::string::npos) << ErrorOf(order);
  }
}

TEST_F(GaitFileTest, SegmentStartsRoundTripAndAreCheckedAgainstTheKnots) {
  // A gait held as z with segment starts (N = 12, 3 segments): the knots are those of z with the
  // restarts, so a moved start, or a count that does not divide N, is refused. A file without the
  // key, as written before it existed, reads as a single shot.
  OptimizeResult r = *result_;
  MassState moved = r.trajectory.knots[4];
  moved.x += 1e-3;
  r.segment_starts = {moved, r.trajectory.knots[8]};
  r.trajectory = EvaluateGait(r.problem, r.z, r.segment_starts);
  ASSERT_NE(r.trajectory.cost, result_->trajectory.cost);
  // The finest grid's solve is that gait, and the fit through the grids follows its cost.
  r.solves[r.best_per_grid.back()].segment_starts = r.segment_starts;
  r.cost_extrapolated = ExtrapolateCost({6, 12}, {r.solves[r.best_per_grid[0]].cost, r.trajectory.cost}, 1);
  const json original = GaitFileToJson(MakeGaitFile(r, {{"test", true}}));
  const GaitFile parsed = GaitFileFromJson(json::parse(original.dump()));
  EXPECT_EQ(GaitFileToJson(parsed), original);
  ASSERT_EQ(parsed.segment_starts.size(), 2u);
  EXPECT_EQ(parsed.segment_starts[0].x, moved.x);
  EXPECT_EQ(parsed.trajectory.cost, r.trajectory.cost);

  json tampered = original;
  tampered["segment_starts"][0]["x"] = moved.x + 1e-3;
  EXPECT_NE(ErrorOf(tampered).find("does not match the trajectory"), std::string::npos) << ErrorOf(tampered);
  json uneven = original;
  uneven["segment_starts"].push_back(uneven["segment_starts"][0]);
  uneven["segment_starts"].push_back(uneven["segment_starts"][0]);
  EXPECT_NE(ErrorOf(uneven).find("equal segments"), std::string::npos) << ErrorOf(uneven);
  json old = Document();
  old.erase("segment_starts");
  EXPECT_TRUE(GaitFileFromJson(old).segment_starts.empty());
}

TEST_F(GaitFileTest, AFileWithoutTheSmoothingSpeedReadsAsUnscaledSmoothing) {
  // Files written before the speed factor of the smoothing had none: smoothing_speed 0.
  json j = Document();
  EXPECT_EQ(GaitFileFromJson(j).problem.smoothing_speed, result_->problem.smoothing_speed);
  j["problem"].erase("smoothing_speed");
  const GaitFile old = GaitFileFromJson(j);
  EXPECT_EQ(old.problem.smoothing_speed, 0.0);
  EXPECT_EQ(old.problem.smoothing_per_h(), old.problem.smoothing);
}

TEST_F(GaitFileTest, TheEndRefinementRoundTripsAndAnOldFileHasTheEvenGrid) {
  GaitProblem p = result_->problem;
  p.end_refinement = 2;
  SolveOptions o;
  o.intervals = {6, 12};
  o.starts = 1;
  const json j = GaitFileToJson(MakeGaitFile(Optimize(p, o), {{"test", true}}));
  const GaitFile parsed = GaitFileFromJson(j);
  EXPECT_EQ(parsed.problem.end_refinement, 2);
  EXPECT_EQ(GaitFileToJson(parsed), j);
  // The knot times are the end-refined grid's: h/4 and h/2 at each end.
  const std::vector<double> t = j["knots"]["t"].get<std::vector<double>>();
  ASSERT_EQ(t.size(), 13u);
  EXPECT_NEAR(t[1] / t[12], 0.25 / 9.5, 1e-12);
  EXPECT_NEAR((t[12] - t[11]) / t[12], 0.25 / 9.5, 1e-12);
  // Without the key a file is on the even grid: the even file still reads, the end-refined one is
  // then refused, as its knot times no longer match.
  json even = Document();
  even["problem"].erase("end_refinement");
  EXPECT_EQ(GaitFileFromJson(even).problem.end_refinement, 0);
  json stripped = j;
  stripped["problem"].erase("end_refinement");
  EXPECT_NE(ErrorOf(stripped).find("knots.t"), std::string::npos) << ErrorOf(stripped);
  json bad = j;
  bad["problem"]["end_refinement"] = 2.5;
  EXPECT_NE(ErrorOf(bad).find("end_refinement"), std::string::npos) << ErrorOf(bad);
}

TEST_F(GaitFileTest, SlopeAndWorkWeightsRoundTripAndAnOldFileIsLevelAndUnweighted) {
  GaitProblem p = result_->problem;
  p.slope = -0.2;
  p.positive_work_weight = 4;
  p.negative_work_weight = 1 / 1.2;
  SolveOptions o;
  o.intervals = {6, 12};
  o.starts = 1;
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  const json j = GaitFileToJson(MakeGaitFile(r, {{"test", true}}));
  EXPECT_EQ(j["slope"], -0.2);
  EXPECT_EQ(j["problem"]["work_weights"], json({4.0, 1 / 1.2}));
  // C_w = B1 C + B2 |W-|/D, and |W-|/D = C - sin G (S2a) to the feasibility tolerance.
  const double c = j["cost"], c_negative = j["cost_negative"], c_weighted = j["cost_weighted"];
  EXPECT_NEAR(c_weighted, 4 * c + c_negative / 1.2, 1e-15);
  EXPECT_NEAR(c_negative, c - std::sin(-0.2), 1e-6);
  EXPECT_FALSE(j["cost_weighted_extrapolated"].is_null());
  const GaitFile parsed = GaitFileFromJson(j);
  EXPECT_EQ(parsed.problem.slope, -0.2);
  EXPECT_EQ(parsed.problem.negative_work_weight, 1 / 1.2);
  EXPECT_EQ(GaitFileToJson(parsed), j);
  // Without the keys a file is level and unweighted: a level file still reads, with C_w's fits
  // those of C; the slope's file is then refused, as its knots are no longer those of its z.
  json level = Document();
  for (const char* key : {"slope", "cost_weighted_extrapolated", "cost_weighted_extrapolated_quadratic"})
    level.erase(key);
  level["problem"].erase("work_weights");
  const GaitFile old = GaitFileFromJson(level);
  EXPECT_EQ(old.problem.slope, 0.0);
  EXPECT_TRUE(old.problem.unweighted());
  EXPECT_EQ(old.cost_weighted_extrapolated, old.cost_extrapolated);
  json stripped = j;
  stripped.erase("slope");
  EXPECT_NE(ErrorOf(stripped).find("knots"), std::string::npos) << ErrorOf(stripped);
  json steep = j;
  steep["slope"] = 0.6;
  EXPECT_NE(ErrorOf(steep).find("slope"), std::string::npos) << ErrorOf(steep);
}

TEST_F(GaitFileTest, ReadsWhatWasWrittenAtomically) {
  const std::string path = ::testing::TempDir() + "gait_file_test.json";
  WriteFileAtomically(path, Document().dump());
  EXPECT_EQ(GaitFileToJson(ReadGaitFile(path)), Document());
  EXPECT_THROW(WriteFileAtomically("/nonexistent-dir/x.json", "{}"), std::runtime_error);
  EXPECT_THROW(ReadGaitFile("/nonexistent-dir/x.json"), std::runtime_error);
}

// A directory given as a gait file is named as one, with its path, not in the C++ library's words.
TEST(GaitFileReadTest, ADirectoryIsRefusedByName) {
  const std::string dir = ::testing::TempDir();
  try {
    ReadGaitFile(dir);
    ADD_FAILURE() << "a directory was read as a gait file";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": is a directory, not a gait file");
  }
}

}  // namespace
}  // namespace gaitopt
