// Off-screen videos: what ffprobe reads back, frames that are not blank, a mass that moves forward,
// every stance on screen, the frame size honoured and the overlay's share of the frame.
#include "render/render.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "optimize/optimize.h"
#include "render/overlay.h"

namespace gaitopt::render {
namespace {

// Decoded RGB frames of a video or picture, width x height each, top row first.
std::string DecodeRgb(const std::string& path) {
  std::string out;
  FILE* p = ::popen(("ffmpeg -loglevel error -i '" + path + "' -f rawvideo -pix_fmt rgb24 -").c_str(), "r");
  if (!p) return out;
  char buf[65536];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ::pclose(p);
  return out;
}

// Pixels of the leg: blue (b/r >= 1.6 lit, b/g >= 1.6), unlike the sky (b/r 1.35, b/g 1.16), the
// ground and overlay (grey) and the mass (red).
int LegPixels(const unsigned char* px, int pixels) {
  int n = 0;
  for (int i = 0; i < pixels; ++i) {
    const int r = px[3 * i], g = px[3 * i + 1], b = px[3 * i + 2];
    n += b > 90 && b > 1.5 * r && b > 1.4 * g;
  }
  return n;
}

// Share of the pixels that differ (by more than 24 in a channel) between two pictures of one size.
double ShareDiffering(const std::string& a, const std::string& b) {
  if (a.size() != b.size() || a.empty()) return 1.0;
  size_t differing = 0;
  for (size_t i = 0; i < a.size(); i += 3) {
    bool d = false;
    for (size_t c = 0; c < 3; ++c) d |= std::abs(a[i + c] - b[i + c]) > 24;
    differing += d;
  }
  return differing / (a.size() / 3.0);
}

std::string Capture(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ::pclose(p);
  return out;
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::unsetenv("DISPLAY");  // no window system: OSMesa only
    model_ = new sim::Model(sim::Model::DefaultPath());
    problem_.speed = 0.5;
    problem_.step_length = 0.5;
    SolveOptions o;
    o.intervals = {8};
    o.starts = 1;
    const OptimizeResult r = Optimize(problem_, o);
    problem_ = r.problem;  // N = 8
    z_ = new Eigen::VectorXd(r.z);
  }
  static void TearDownTestSuite() {
    delete model_;
    delete z_;
  }
  static sim::Model* model_;
  static GaitProblem problem_;
  static Eigen::VectorXd* z_;
};
sim::Model* RenderTest::model_ = nullptr;
GaitProblem RenderTest::problem_;
Eigen::VectorXd* RenderTest::z_ = nullptr;

TEST_F(RenderTest, VideoHasTheExpectedStreamAndMovingNonBlankFrames) {
  const std::string path = ::testing::TempDir() + "render_test.mp4";
  VideoOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 10;
  o.slowmo = 1;  // the explicit override: 10 frames per time unit
  o.steps = 2;
  o.follow = false;  // a fixed camera, so that the mass moves across the picture
  const int frames = RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02, "C"}, o, path);
  // 2 steps of D/V = 1 at 10 frames per unit time, both ends included.
  EXPECT_EQ(frames, 21);
  EXPECT_EQ(Capture("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                    "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
                    path + "'"),
            "h264,320,240,21\n");

  const std::string raw = Capture("ffmpeg -loglevel error -i '" + path + "' -f rawvideo -pix_fmt rgb24 -");
  constexpr int kWidth = 320, kPixels = 320 * 240;
  const size_t frame_bytes = kPixels * 3;
  ASSERT_EQ(raw.size(), frame_bytes * 21);
  std::vector<double> mass_x;
  for (int f = 0; f < 21; ++f) {
    const unsigned char* px = reinterpret_cast<const unsigned char*>(raw.data()) + f * frame_bytes;
    double sum = 0, sum2 = 0, red_x = 0;
    int red = 0;
    for (int i = 0; i < kPixels; ++i) {
      const double luma = (px[3 * i] + px[3 * i + 1] + px[3 * i + 2]) / 3.0;
      sum += luma;
      sum2 += luma * luma;
      // The mass is the only red object in the scene (lit from the side, so often dark red).
      const int r = px[3 * i], g = px[3 * i + 1], b = px[3 * i + 2];
      if (r > 60 && r > 1.7 * g && r > 1.7 * b) red_x += i % kWidth, ++red;
    }
    const double mean = sum / kPixels;
    EXPECT_GT(sum2 / kPixels - mean * mean, 100.0) << "frame " << f << " is blank";
    ASSERT_GT(red, 3) << "no mass in frame " << f;
    mass_x.push_back(red_x / red);
  }
  // Forward by about two steps of 0.5 leg lengths across the frame.
  EXPECT_GT(mass_x.back() - mass_x.front(), 60.0);
  for (size_t f = 1; f < mass_x.size(); ++f) EXPECT_GE(mass_x[f], mass_x[f - 1] - 1.0) << "frame " << f;
}

TEST_F(RenderTest, StillIsAPng) {
  const std::string path = ::testing::TempDir() + "render_test.png";
  StillOptions o;
  o.width = 320;
  o.height = 120;
  RenderStill(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02, "C"}, o, path);
  EXPECT_EQ(
      Capture("ffprobe -v error -show_entries stream=codec_name,width,height -of csv=p=0 '" + path + "'"),
      "png,320,120\n");
}

// The row where the sky ends and the grey ground begins in column x of an RGB picture (top row 0).
int HorizonRow(const std::string& rgb, int width, int height, int x) {
  for (int y = 0; y < height; ++y) {
    const auto* p = reinterpret_cast<const unsigned char*>(rgb.data()) + 3 * (y * width + x);
    if (std::abs(p[0] - p[1]) < 14 && std::abs(p[1] - p[2]) < 14 && p[2] < 200) return y;
  }
  return height;
}

TEST_F(RenderTest, OnASlopeTheGroundIsTiltedOnScreen) {
  // The still of a gait on G = -0.3 (downhill to the right) shows the ground's edge against the
  // sky falling from left to right by about tan(0.3) of the width (the view is not orthographic:
  // asserted at a quarter of it); on level ground it is level to 2 pixels.
  StillOptions o;
  o.width = 320;
  o.height = 240;
  o.overlay = false;
  int drop[2] = {0, 0};
  for (int tilted = 0; tilted < 2; ++tilted) {
    GaitProblem p = problem_;
    SolveOptions so;
    so.intervals = {8};
    so.starts = 1;
    p.slope = tilted ? -0.3 : 0.0;
    const OptimizeResult r = Optimize(p, so);
    ASSERT_EQ(r.status, SolveStatus::kConverged);
    const std::string path = ::testing::TempDir() + "slope_still.png";
    RenderStill(*model_, r.problem, r.z, {"walking", 0.5, 0.5, 0.0, "C"}, o, path);
    const std::string rgb = DecodeRgb(path);
    ASSERT_EQ(rgb.size(), 320u * 240u * 3u);
    drop[tilted] = HorizonRow(rgb, 320, 240, 316) - HorizonRow(rgb, 320, 240, 3);
  }
  EXPECT_LE(std::abs(drop[0]), 2) << "level ground";
  EXPECT_GT(drop[1], 0.25 * std::tan(0.3) * 320) << "downhill";
}

TEST_F(RenderTest, FailuresLeaveNoFileBehind) {
  VideoOptions odd;
  odd.width = 161;
  const std::string path = ::testing::TempDir() + "render_odd.mp4";
  std::filesystem::remove(path);  // from an earlier run
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, odd, path), std::runtime_error);
  VideoOptions huge;
  huge.width = 4000;
  huge.height = 2000;
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, huge, path), std::runtime_error);
  // Far beyond any buffer: refused before anything is allocated for it (was std::bad_alloc).
  huge.width = huge.height = 100000;
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, huge, path), std::runtime_error);
  StillOptions huge_still;
  huge_still.width = huge_still.height = 100000;
  EXPECT_THROW(RenderStill(*model_, problem_, *z_, {}, huge_still, path), std::runtime_error);
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, VideoOptions(), "/nonexistent-dir/v.mp4"),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// VideoOptions::stop (the Python package's Ctrl-C): set after the third frame on one thread and on
// three, the video ends with Interrupted before the next frames and leaves neither it nor its
// temporary file.
TEST_F(RenderTest, TheStopFlagEndsTheVideoWithInterruptedAndNoFile) {
  for (const int threads : {1, 3}) {
    std::atomic<bool> stop{false};
    int written = 0;
    VideoOptions o;
    o.width = 160;
    o.height = 120;
    o.fps = 6;
    o.slowmo = 10;  // 61 frames
    o.steps = 1;
    o.threads = threads;
    o.stop = &stop;
    o.progress = [&](int done, int) {
      written = done;
      if (done == 3) stop = true;
    };
    const std::string dir = ::testing::TempDir() + "render_stop_" + std::to_string(threads);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02, "C"}, o, dir + "/v.mp4"),
                 Interrupted);
    // Frames already rendered by the other threads may still be written in order; no more.
    EXPECT_GE(written, 3);
    EXPECT_LE(written, 3 + threads);
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << threads << " threads";
  }
}

// The impulsive run at (1.5, 0.5): stance 1e-3, far shorter than a frame (1/120 time units at the
// default 4 s per unit). Every one of its three stances must be on screen (the leg is drawn only in
// stance), in a video of at least kMinVideoSeconds.
TEST(ImpulsiveRunVideoTest, DefaultSlowMotionShowsEveryStanceInAVideoOfFourSeconds) {
  ::unsetenv("DISPLAY");
  const sim::Model model(sim::Model::DefaultPath());
  GaitProblem p;
  p.speed = 1.5;
  p.step_length = 0.5;
  SolveOptions so;
  so.intervals = {8};
  so.starts = 1;
  const OptimizeResult r = Optimize(p, so);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  const double stance_time = r.z[DecisionLayout::stance_time(8)];
  ASSERT_LT(stance_time, 0.01);  // impulsive: the min-stance bound
  VideoOptions o;
  o.width = 160;
  o.height = 120;
  // 25 frames/s: touchdowns at k/3 time units fall between frames (100/3 frames per step), so a
  // stance is on screen only where the renderer puts it there.
  o.fps = 25;
  const std::string path = ::testing::TempDir() + "render_impulsive.mp4";
  const int frames = RenderVideo(model, r.problem, r.z, {"impulsive_running", 1.5, 0.5, 0.03, "C"}, o, path);
  // 3 steps of D/V = 1/3 at 4 video seconds per time unit and 25 frames/s: 100 intervals.
  EXPECT_EQ(frames, 101);
  const double seconds =
      std::stod(Capture("ffprobe -v error -show_entries format=duration -of csv=p=0 '" + path + "'"));
  EXPECT_GE(seconds, kMinVideoSeconds - 1e-9);
  const std::string raw = DecodeRgb(path);
  const int pixels = 160 * 120;
  ASSERT_EQ(raw.size(), static_cast<size_t>(frames) * pixels * 3);
  // Runs of consecutive frames with the leg on screen: one per stance.
  int runs = 0;
  bool previous = false;
  for (int f = 0; f < frames; ++f) {
    const bool leg =
        LegPixels(reinterpret_cast<const unsigned char*>(raw.data()) + f * pixels * 3, pixels) > 20;
    runs += leg && !previous;
    previous = leg;
  }
  EXPECT_EQ(runs, 3);
}

TEST(DefaultSlowmoTest, EveryVideoLastsFourSecondsAndRoundsUpByAtMostHalf) {
  for (const double step_time : {0.05, 0.2, 1.0 / 3, 1.0, 1.43, 4.0, 30.0}) {
    for (const int steps : {1, 3, 10}) {
      GaitProblem p;
      p.speed = 0.5 / step_time;
      p.step_length = 0.5;
      const double duration = steps * step_time;
      // A walk: stance is the whole step, always on screen.
      const double slowmo = DefaultSlowmo(p, step_time, steps, 30);
      EXPECT_GE(slowmo * duration, kMinVideoSeconds - 1e-9) << step_time << " " << steps;
      EXPECT_GE(slowmo, 1.0);
      // 1, 1.5, 2, ...: the smallest nice value is at most 1.5 times the needed one (or 1).
      EXPECT_LE(slowmo, std::max(1.0, 1.5 * kMinVideoSeconds / duration) * (1 + 1e-12))
          << step_time << " " << steps;
    }
  }
  GaitProblem walk;  // (0.5, 0.5): 3 steps of 1 time unit need 4/3, rounded to 1.5
  EXPECT_DOUBLE_EQ(DefaultSlowmo(walk, 1.0, 3, 30), 1.5);
  // A stance of 0.02 at 30 frames/s needs 1/(30 x 0.02) = 1.67 -> 2 s per unit for a frame in it
  // (a 6 s video, allowed).
  EXPECT_DOUBLE_EQ(DefaultSlowmo(walk, 0.02, 3, 30), 2.0);
  // The impulsive run: 1e-3 would need 40 s per unit, a 40 s video: kept at 4, impulses marked.
  GaitProblem impulsive;
  impulsive.speed = 1.5;
  EXPECT_DOUBLE_EQ(DefaultSlowmo(impulsive, 1e-3, 3, 30), 4.0);
}

// The still at the size asked for, its overlay a similar, small share of the frame at every size
// (MuJoCo's fonts at a fixed pixel size covered half of a 320x240 frame).
TEST_F(RenderTest, StillHonoursItsSizeAndScalesItsOverlay) {
  std::vector<double> shares;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{320, 240}, {640, 480}}) {
    StillOptions o;
    o.width = w;
    o.height = h;
    const std::string with = ::testing::TempDir() + "still_overlay.png",
                      without = ::testing::TempDir() + "still.png";
    RenderStill(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.019913, "C_inf (quadratic)"}, o, with);
    o.overlay = false;
    RenderStill(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.019913, "C_inf (quadratic)"}, o, without);
    EXPECT_EQ(Capture("ffprobe -v error -show_entries stream=width,height -of csv=p=0 '" + with + "'"),
              std::to_string(w) + "," + std::to_string(h) + "\n");
    const double share = ShareDiffering(DecodeRgb(with), DecodeRgb(without));
    EXPECT_GT(share, 0.005) << w << "x" << h << ": no overlay";
    EXPECT_LT(share, 0.08) << w << "x" << h;
    shares.push_back(share);
  }
  const auto [lo, hi] = std::minmax_element(shares.begin(), shares.end());
  EXPECT_LT(*hi / *lo, 2.0) << "the overlay does not scale with the frame";
}

// The video's overlay (text and force inset) at 320x240 and 640x480: the same share of the frame.
TEST_F(RenderTest, VideoOverlayScalesWithTheFrame) {
  std::vector<double> shares;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{320, 240}, {640, 480}}) {
    VideoOptions o;
    o.width = w;
    o.height = h;
    o.fps = 2;
    o.slowmo = 1;
    o.steps = 1;
    const std::string with = ::testing::TempDir() + "video_overlay.mp4",
                      without = ::testing::TempDir() + "video.mp4";
    RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.019913, "C_inf (quadratic)"}, o, with);
    o.overlay = false;
    RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.019913, "C_inf (quadratic)"}, o, without);
    const double share = ShareDiffering(DecodeRgb(with), DecodeRgb(without));
    EXPECT_GT(share, 0.05) << w << "x" << h << ": no overlay";
    EXPECT_LT(share, 0.3) << w << "x" << h;
    shares.push_back(share);
  }
  EXPECT_NEAR(shares[0] / shares[1], 1.0, 0.35);
}

// Frames on three threads, each with its own GL context and MuJoCo state, reassembled in order:
// the same video as on one thread (x264 is deterministic for the same frames).
TEST_F(RenderTest, ThreadsGiveTheSameFramesInTheSameOrder) {
  VideoOptions o;
  o.width = 160;
  o.height = 120;
  o.fps = 6;
  o.slowmo = 1;
  o.steps = 1;
  const std::string one = ::testing::TempDir() + "render_one.mp4",
                    three = ::testing::TempDir() + "render_three.mp4";
  o.threads = 1;
  ASSERT_EQ(RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02, "C"}, o, one), 7);
  o.threads = 3;
  ASSERT_EQ(RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02, "C"}, o, three), 7);
  const std::string a = DecodeRgb(one), b = DecodeRgb(three);
  ASSERT_EQ(a.size(), 7u * 160 * 120 * 3);
  EXPECT_TRUE(a == b) << "share of differing pixels " << ShareDiffering(a, b);
}

// The video's force inset reads in body weights (not "[mg]") and both its axes start at zero:
// MuJoCo puts the first tick at the range's start (flg_extend off), so the ticks read 0 first.
TEST_F(RenderTest, ForceInsetAxesStartAtZeroInBodyWeights) {
  const ForceProfile p = ForceOverOneStep(problem_, *z_);
  ASSERT_FALSE(p.time.empty());
  EXPECT_EQ(p.time.front(), 0.0);
  EXPECT_DOUBLE_EQ(p.time.back(), problem_.step_time());
  auto f = std::make_unique<mjvFigure>();
  FillForceFigure(*f, p, {0, 0, 640, 480});
  EXPECT_EQ(f->flg_extend, 0);
  EXPECT_EQ(f->range[0][0], 0.0f);
  EXPECT_FLOAT_EQ(f->range[0][1], static_cast<float>(problem_.step_time()));
  EXPECT_EQ(f->range[1][0], 0.0f);
  EXPECT_EQ(f->range[1][1], static_cast<float>(kForceScale));
  const std::string title = f->title;
  EXPECT_NE(title.find("body weights"), std::string::npos) << title;
  EXPECT_EQ(title.find("mg"), std::string::npos) << title;
  for (int i = 0; i < f->linepnt[0]; ++i) {
    EXPECT_GE(f->linedata[0][2 * i], 0.0f) << "point " << i << " before touchdown";
    EXPECT_LE(f->linedata[0][2 * i + 1], static_cast<float>(kForceScale)) << "point " << i;
  }
}

// The leg's width shows the force: in a walk's mid-stance (F ~ 0.75 mg) it is thinner than at the
// touchdown impulse of the first frame (F_0 ~ 30 mg, drawn at the widest).
TEST_F(RenderTest, LegIsThickerAtLargerForce) {
  VideoOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 4;
  o.slowmo = 1;
  o.steps = 1;
  o.overlay = false;
  o.follow = false;
  const std::string path = ::testing::TempDir() + "render_force.mp4";
  ASSERT_EQ(RenderVideo(*model_, problem_, *z_, {}, o, path), 5);
  const std::string raw = DecodeRgb(path);
  const int pixels = 320 * 240;
  ASSERT_EQ(raw.size(), 5u * pixels * 3);
  const auto leg = [&](int f) {
    return LegPixels(reinterpret_cast<const unsigned char*>(raw.data()) + f * pixels * 3, pixels);
  };
  const double f0 = (*z_)[DecisionLayout::kForce0], f_mid = (*z_)[DecisionLayout::kForce0 + 4];
  ASSERT_GT(f0, 2.0);     // an impulse at touchdown, above the width's scale (2 mg)
  ASSERT_LT(f_mid, 1.0);  // the pendular mid-stance
  // Widths kLegWidthMin + F/2 (kLegWidthMax - kLegWidthMin): 0.036 against ~0.018 at F ~ 0.7 mg.
  EXPECT_GT(leg(0), 1.5 * leg(2));
}

// Pixels of a series tendon's spring: green (kTendonRgba), unlike the leg (blue), the sky, the
// ground and overlay and the mass.
int TendonPixels(const unsigned char* px, int pixels) {
  int n = 0;
  for (int i = 0; i < pixels; ++i) {
    const int r = px[3 * i], g = px[3 * i + 1], b = px[3 * i + 2];
    n += g > 90 && g > 1.4 * r && g > 1.3 * b;
  }
  return n;
}

TEST_F(RenderTest, ASeriesTendonIsDrawnAsASpringThatShortensWithTheForce) {
  // The same motion with a tendon of k = 2: the spring from the foot is 0.5 - F/k long, 0.02 (its
  // shortest) under the touchdown impulse F_0 > 2 and about 0.15 at mid-stance's F ~ 0.7 mg; the
  // rigid leg has no spring at all.
  VideoOptions o;
  o.width = 320;
  o.height = 240;
  o.fps = 4;
  o.slowmo = 1;
  o.steps = 1;
  o.overlay = false;
  o.follow = false;
  GaitProblem tendon = problem_;
  tendon.tendon_stiffness = 2;
  const int pixels = 320 * 240;
  const auto frames = [&](const GaitProblem& p, const std::string& name) {
    const std::string path = ::testing::TempDir() + name;
    EXPECT_EQ(RenderVideo(*model_, p, *z_, {}, o, path), 5);
    return DecodeRgb(path);
  };
  const std::string spring = frames(tendon, "render_tendon.mp4"),
                    rigid = frames(problem_, "render_rigid.mp4");
  ASSERT_EQ(spring.size(), 5u * pixels * 3);
  ASSERT_EQ(rigid.size(), 5u * pixels * 3);
  const auto green = [&](const std::string& raw, int f) {
    return TendonPixels(reinterpret_cast<const unsigned char*>(raw.data()) + f * pixels * 3, pixels);
  };
  const double f_mid = (*z_)[DecisionLayout::kForce0 + 4];
  ASSERT_LT(f_mid, 1.0);
  // Measured at 320 x 240: 12, 30, 40, 29, 8 spring pixels over the five frames, none in the rigid leg's.
  EXPECT_GT(green(spring, 2), 20);
  EXPECT_GT(green(spring, 2), 2 * green(spring, 0));
  for (int f = 0; f < 5; ++f) EXPECT_EQ(green(rigid, f), 0) << "frame " << f;
}

TEST(FindOnPathTest, FindsShellAndNotNonsense) {
  EXPECT_FALSE(FindOnPath("sh").empty());
  EXPECT_TRUE(FindOnPath("no-such-program-gaitopt").empty());
}

}  // namespace
}  // namespace gaitopt::render
