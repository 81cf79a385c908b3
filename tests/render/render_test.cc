// Off-screen videos: what ffprobe reads back, frames that are not blank, a mass that moves forward.
#include "render/render.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace gaitopt::render {
namespace {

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
  o.steps = 2;
  o.follow = false;  // a fixed camera, so that the mass moves across the picture
  const int frames = RenderVideo(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02}, o, path);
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
  RenderStill(*model_, problem_, *z_, {"walking", 0.5, 0.5, 0.02}, o, path);
  EXPECT_EQ(
      Capture("ffprobe -v error -show_entries stream=codec_name,width,height -of csv=p=0 '" + path + "'"),
      "png,320,120\n");
}

TEST_F(RenderTest, FailuresLeaveNoFileBehind) {
  VideoOptions odd;
  odd.width = 161;
  const std::string path = ::testing::TempDir() + "render_odd.mp4";
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, odd, path), std::runtime_error);
  VideoOptions huge;
  huge.width = 4000;
  huge.height = 2000;
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, huge, path), std::runtime_error);
  EXPECT_THROW(RenderVideo(*model_, problem_, *z_, {}, VideoOptions(), "/nonexistent-dir/v.mp4"),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(FindOnPathTest, FindsShellAndNotNonsense) {
  EXPECT_FALSE(FindOnPath("sh").empty());
  EXPECT_TRUE(FindOnPath("no-such-program-gaitopt").empty());
}

}  // namespace
}  // namespace gaitopt::render
