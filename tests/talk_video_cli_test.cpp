// The options that make run's and compare's videos fit for a talk, as a user
// gives them: --agent-scale, --legend/--no-legend, --title.
#include "media_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace {

using formsim::test::quote;
using formsim::test::Result;
using formsim::test::run_formsim;
using formsim::test::TempDir;

std::string scene(const std::string& stem) {
  return quote((fs::path(FORMSIM_SCENES_DIR) / (stem + ".yaml")).string());
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// The frame at `at` seconds of a one-second open-field video made with
// `options`, or an empty image without ffmpeg.
cv::Mat first_frame(const TempDir& dir, const std::string& name, const std::string& options,
                    double at = 0) {
  const fs::path video = dir.path / (name + ".mp4"), png = dir.path / (name + ".png");
  const Result r = run_formsim("run " + scene("open-field") +
                               " -q --set time.duration=1 --size 640x360 --video " +
                               quote(video.string()) + " " + options);
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string cmd = "ffmpeg -v error -y -ss " + std::to_string(at) + " -i " +
                          quote(video.string()) + " -frames:v 1 " + quote(png.string()) +
                          " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return {};
  return formsim::test::read_png(png);
}

}  // namespace

TEST(TalkVideoCli, HelpNamesTheOptions) {
  for (const char* sub : {"run", "compare"}) {
    const Result h = run_formsim(std::string(sub) + " --help");
    ASSERT_EQ(h.code, 0) << sub;
    for (const char* option : {"--agent-scale", "--legend", "--no-legend", "--title"})
      EXPECT_NE(h.out.find(option), std::string::npos) << sub << " " << option;
  }
  const Result edit = run_formsim("edit --help");
  EXPECT_NE(edit.out.find("--agent-scale"), std::string::npos) << edit.out;
}

TEST(TalkVideoCli, AgentScaleAtOrBelowZeroIsOneLineExit2) {
  for (const char* sub : {"run", "compare", "edit"})
    for (const char* bad : {"0", "-1", "abc", "inf"}) {
      const Result r =
          run_formsim(std::string(sub) + " " + scene("open-field") + " -q --agent-scale " + bad);
      EXPECT_EQ(r.code, 2) << sub << " " << bad << ": " << r.err;
      EXPECT_EQ(r.err.rfind("formsim: --agent-scale: expected a number above 0", 0), 0u) << r.err;
      EXPECT_EQ(lines(r.err), 1) << r.err;
    }
}

TEST(TalkVideoCli, TitleIsForVideosNotTheWindow) {
  const Result r = run_formsim("run " + scene("open-field") + " --window --title x");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
}

TEST(TalkVideoCli, VideosTakeTheOptions) {
  TempDir dir;
  const cv::Mat plain = first_frame(dir, "plain", "--no-legend");
  if (plain.empty()) GTEST_SKIP() << "no ffmpeg to read the video back";
  const cv::Mat titled = first_frame(dir, "titled", "--legend=false --title Talk");
  const cv::Mat big = first_frame(dir, "big", "--no-legend --agent-scale 4");
  const cv::Mat untitled = first_frame(dir, "untitled", "--legend --title ''");  // empty is fine
  ASSERT_EQ(titled.size(), plain.size());
  auto differs = [](const cv::Mat& a, const cv::Mat& b, cv::Rect where) {
    cv::Mat d;
    cv::absdiff(a(where), b(where), d);
    return cv::norm(d, cv::NORM_L1) / where.area();
  };
  // The title's band at the top centre (the HUD is top left).
  EXPECT_GT(differs(plain, titled, cv::Rect(200, 0, 240, 20)), 2.0);
  EXPECT_LT(differs(plain, untitled, cv::Rect(200, 0, 240, 20)), 1.0);
  // Larger agents change the frame; at frame 0 no overlay is drawn yet.
  EXPECT_GT(differs(plain, big, cv::Rect(0, 0, plain.cols, plain.rows)), 0.05);
  // Once the planner has drawn, the legend is there by default, top right.
  const cv::Mat later = first_frame(dir, "later", "", 0.5);
  const cv::Mat later_plain = first_frame(dir, "later-plain", "--no-legend", 0.5);
  EXPECT_GT(differs(later, later_plain, cv::Rect(460, 0, 180, 60)), 2.0);

  const fs::path video = dir.path / "cmp.mp4";
  const Result c = run_formsim("compare " + scene("open-field") +
                               " -q --set time.duration=0.2 --size 640x360 --no-legend "
                               "--agent-scale 2 --title Compare --video " +
                               quote(video.string()));
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_GT(fs::file_size(video), 0u);
}

TEST(TalkVideoCli, TheTraceDoesNotDependOnHowTheVideoLooks) {
  TempDir dir;
  const fs::path bare = dir.path / "bare.csv", drawn = dir.path / "drawn.csv";
  const std::string run = "run " + scene("paper") + " -q --set time.duration=3 --trace ";
  ASSERT_EQ(run_formsim(run + quote(bare.string())).code, 0);
  const Result r = run_formsim(run + quote(drawn.string()) + " --size 320x180 --agent-scale 5 " +
                               "--title T --video " + quote((dir.path / "v.mp4").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string a = formsim::test::slurp(bare), b = formsim::test::slurp(drawn);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}
