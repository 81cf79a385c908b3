// The gait file: a lossless round trip, and clear refusals of damaged files.
#include "optimizer/gait_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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

TEST_F(GaitFileTest, ReadsWhatWasWrittenAtomically) {
  const std::string path = ::testing::TempDir() + "gait_file_test.json";
  WriteFileAtomically(path, Document().dump());
  EXPECT_EQ(GaitFileToJson(ReadGaitFile(path)), Document());
  EXPECT_THROW(WriteFileAtomically("/nonexistent-dir/x.json", "{}"), std::runtime_error);
  EXPECT_THROW(ReadGaitFile("/nonexistent-dir/x.json"), std::runtime_error);
}

}  // namespace
}  // namespace gaitopt
