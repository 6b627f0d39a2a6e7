// Camera, renderer and video sink of formsim_ui.
#include "formsim/io/atomic_file.hpp"
#include "formsim/registry.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/ui/camera.hpp"
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"
#include "frame_support.hpp"

#include "media_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>
#include <unistd.h>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace formsim;
using namespace formsim::ui;

namespace {

using formsim::test::ScopedEnv;
using formsim::test::TempDir;

Scene test_scene() {
  Scene s;
  s.name = "ui-test";
  s.bounds = Bounds{0, 0, 300, 220};
  s.formations[0].formation.agent_radius = 3;
  AgentSpec a1{"A1", Role::Leader, {}, 40, 110, 0, {}};
  AgentSpec a2{"A2", Role::Sbc, {"A1"}, 22.7, 120, 0, {}};
  AgentSpec a3{"A3", Role::Ssc, {"A1", "A2"}, 22.7, 100, 0, {}};
  s.formations[0].agents = {a1, a2, a3};
  s.formations[0].leader.goal = Vec2(280, 110);
  Obstacle c;
  c.kind = Obstacle::Kind::Circle;
  c.center = Vec2(150, 60);
  c.radius = 12;
  Obstacle b;
  b.kind = Obstacle::Kind::Box;
  b.center = Vec2(150, 160);
  b.size = Vec2(20, 30);
  b.angle_deg = 30;
  Obstacle p;
  p.kind = Obstacle::Kind::Polygon;
  p.points = {Vec2(200, 100), Vec2(220, 120), Vec2(195, 130)};
  s.obstacles = {c, b, p};
  return s;
}

using formsim::test::start_frame;

cv::Point pixel(const Camera& cam, const Vec2& w) {
  const cv::Point2d p = cam.to_pixel(w);
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

bool near_color(const cv::Vec3b& px, const Color& c, int tol = 12) {
  return std::abs(px[0] - c.b) <= tol && std::abs(px[1] - c.g) <= tol &&
         std::abs(px[2] - c.r) <= tol;
}

using test::read_video;
using test::VideoFacts;

}  // namespace

TEST(Camera, MapsBoundsCornersToImageCornersWithYFlipped) {
  // Bounds with the image's aspect: every corner lands on the margin.
  const WorldRect view{0, 0, 200, 100};
  const Camera cam(view, cv::Size(416, 216), 8);
  EXPECT_DOUBLE_EQ(cam.scale(), 2.0);
  const cv::Point2d top_left = cam.to_pixel({0, 100});
  const cv::Point2d bottom_right = cam.to_pixel({200, 0});
  EXPECT_NEAR(top_left.x, 8, 1e-9);
  EXPECT_NEAR(top_left.y, 8, 1e-9);
  EXPECT_NEAR(bottom_right.x, 408, 1e-9);
  EXPECT_NEAR(bottom_right.y, 208, 1e-9);
  // y up in the world is y down in the image.
  EXPECT_LT(cam.to_pixel({50, 80}).y, cam.to_pixel({50, 20}).y);
  const Vec2 back = cam.to_world(cam.to_pixel({37.5, 12.25}));
  EXPECT_NEAR(back.x(), 37.5, 1e-9);
  EXPECT_NEAR(back.y(), 12.25, 1e-9);
}

TEST(Camera, FitsSceneBoundsPreservingAspect) {
  const Scene s = test_scene();
  const cv::Size size(1280, 720);
  const int margin = 16;
  const Camera cam = Camera::fit(s, size, margin);
  const cv::Point2d tl = cam.to_pixel({0, 220});
  const cv::Point2d br = cam.to_pixel({300, 0});
  // Inside the image, within the margin on the constraining axis (height).
  EXPECT_GE(tl.x, margin - 1e-9);
  EXPECT_LE(br.x, size.width - margin + 1e-9);
  EXPECT_NEAR(tl.y, margin, 1e-9);
  EXPECT_NEAR(br.y, size.height - margin, 1e-9);
  // Aspect preserved and centred.
  EXPECT_NEAR((br.x - tl.x) / (br.y - tl.y), 300.0 / 220.0, 1e-9);
  EXPECT_NEAR(tl.x, size.width - br.x, 1e-9);
}

TEST(Camera, WithoutBoundsFramesAgentsObstaclesAndGoal) {
  Scene s = test_scene();
  s.bounds.reset();
  const cv::Size size(640, 480);
  const Camera cam = Camera::fit(s, size, 16);
  auto inside = [&](const Vec2& w) {
    const cv::Point2d p = cam.to_pixel(w);
    return p.x > 16 && p.x < size.width - 16 && p.y > 16 && p.y < size.height - 16;
  };
  for (const auto& a : s.formations[0].agents) EXPECT_TRUE(inside({a.x, a.y})) << a.id;
  EXPECT_TRUE(inside(s.formations[0].leader.goal));
  EXPECT_TRUE(inside({150, 60 - 12}));
  EXPECT_TRUE(inside({220, 120}));
}

TEST(Renderer, DrawsAgentsObstaclesAndPersistentContacts) {
  const Scene s = test_scene();
  const Theme theme = builtin_theme();
  const cv::Size size(640, 360);
  Renderer r(s, size, theme);
  Frame f = start_frame(s);
  cv::Mat img;
  r.draw(f, img);
  ASSERT_EQ(img.size(), size);
  ASSERT_EQ(img.type(), CV_8UC3);

  // Not blank: plenty of pixels differ from the background.
  cv::Mat diff;
  cv::absdiff(img, cv::Scalar(theme.background.bgr()), diff);
  cv::Mat gray;
  cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(gray > 20), 2000);

  const Camera& cam = r.camera();
  // Leader colour just behind the leader's centre (the heading tick points ahead).
  const double back = 0.5 * s.formations[0].formation.agent_radius;
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {40 - back, 110})), theme.leader))
      << img.at<cv::Vec3b>(pixel(cam, {40 - back, 110}));
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {22.7 - back, 120})), theme.followers[0]));
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {22.7 - back, 100})), theme.followers[1]));
  // Obstacles: circle, rotated box and polygon interiors.
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {150, 60})), theme.obstacle));
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {150, 160})), theme.obstacle));
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {205, 117})), theme.obstacle));

  // A contact is marked and stays marked on later frames.
  Frame g = f;
  g.step = 1;
  g.time = 0.01;
  ContactEvent c;
  c.point = Vec2(100, 40);
  g.new_contacts = {c};
  g.contacts_total = 1;
  r.draw(g, img);
  Frame h = g;
  h.step = 2;
  h.time = 0.02;
  h.new_contacts.clear();
  r.draw(h, img);
  EXPECT_TRUE(near_color(img.at<cv::Vec3b>(pixel(cam, {100, 40})), theme.contact, 40))
      << img.at<cv::Vec3b>(pixel(cam, {100, 40}));
}

TEST(Renderer, DrawsPlannerOverlaysAndTrails) {
  const Scene s = test_scene();
  const Theme theme = builtin_theme();
  Renderer r(s, cv::Size(640, 360), theme);
  cv::Mat img;
  Frame f = start_frame(s);
  for (int k = 0; k <= 40; ++k) {
    f.step = static_cast<std::uint64_t>(k);
    f.time = 0.1 * k;
    for (auto& a : f.agents) a.p.x() += 1.0;
    r.draw(f, img);
  }
  // The leader's trail (translucent leader colour) behind it.
  const cv::Vec3b trail = img.at<cv::Vec3b>(pixel(r.camera(), {60, 110}));
  EXPECT_GT(trail[2], trail[0]) << trail;  // leader colour is warm (r > b)

  f.planners.front().free_region = {Vec2(60, 95), Vec2(85, 95), Vec2(85, 125), Vec2(60, 125)};
  f.planners.front().swept_region = {Vec2(60, 95), Vec2(140, 95), Vec2(140, 125), Vec2(60, 125)};
  f.planners.front().sensed_points = {Vec2(138, 72)};
  f.planners.front().step = TableStep::Avoid;
  f.planners.front().goal_heading = 0;
  f.planners.front().chosen_heading = 0.5;
  cv::Mat with;
  r.draw(f, with);
  cv::Mat diff;
  cv::absdiff(img, with, diff);
  cv::Mat gray;
  cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(gray > 10), 300);
}

TEST(Renderer, DrawsTheCommandedSlotsAsRings) {
  // A reshaped shape: each agent's slot a ring in its colour, empty inside.
  const Scene s = test_scene();
  const Theme theme = builtin_theme();
  Renderer r(s, cv::Size(640, 360), theme);
  Frame f = start_frame(s);
  cv::Mat plain, with;
  r.draw(f, plain);
  const Vec2 slot(150, 60);  // open ground
  f.planners.front().commanded_slots = {slot};
  r.draw(f, with);
  const double ring_px = r.agent_radius_px();  // as large as the agents are drawn
  const cv::Point c = pixel(r.camera(), slot);
  const cv::Point on(c.x + static_cast<int>(std::lround(ring_px)), c.y);
  const cv::Vec3b before = plain.at<cv::Vec3b>(on), after = with.at<cv::Vec3b>(on);
  EXPECT_GT(cv::norm(cv::Vec3d(before) - cv::Vec3d(after)), 30.0) << before << " " << after;
  EXPECT_EQ(plain.at<cv::Vec3b>(c), with.at<cv::Vec3b>(c));  // hollow
}

TEST(Theme, ReadsYamlAndFallsBack) {
  TempDir dir;
  const fs::path file = dir.path / "theme.yaml";
  std::ofstream(file) << "version: 1\ncolors:\n  leader: \"#102030\"\n  followers: [\"#405060\"]\n"
                         "widths:\n  trail: 3\n";
  const Theme t = load_theme_file(file.string());
  EXPECT_EQ(to_string(t.leader), "#102030");
  ASSERT_EQ(t.followers.size(), 1u);
  EXPECT_EQ(to_string(t.followers[0]), "#405060");
  EXPECT_EQ(t.trail_width, 3);
  EXPECT_EQ(to_string(t.background), to_string(builtin_theme().background));

  std::ofstream(file) << "colors:\n  leeder: \"#102030\"\n";
  EXPECT_THROW(load_theme_file(file.string()), ThemeError);
  std::ofstream(file) << "colors:\n  leader: red\n";
  EXPECT_THROW(load_theme_file(file.string()), ThemeError);

  // The shipped theme parses.
  EXPECT_NO_THROW(load_default_theme());
}

TEST(Theme, FiguresAndSplitScreenColoursComeFromTheFile) {
  TempDir dir;
  const fs::path file = dir.path / "theme.yaml";
  std::ofstream(file) << "colors:\n  figure_ink: \"#010203\"\n"
                         "  figure_series: [\"#0A0B0C\", \"#0D0E0F\"]\n"
                         "widths:\n  split_label_opacity: 0.5\n";
  const Theme t = load_theme_file(file.string());
  EXPECT_EQ(to_string(t.figure_ink), "#010203");
  EXPECT_EQ(to_string(t.series_color(0)), "#0A0B0C");
  EXPECT_EQ(to_string(t.series_color(3)), "#0D0E0F");  // the series cycle
  EXPECT_EQ(t.split_label_opacity, 0.5);
  EXPECT_EQ(to_string(t.split_contacts), to_string(builtin_theme().split_contacts));
}

TEST(VideoSink, WritesMp4WithFrameCountAndSizeAndNoTempFile) {
  TempDir dir;
  const std::string out = (dir.path / "clip.mp4").string();
  const cv::Size size(320, 240);
  {
    VideoSink sink(out, size, 30);
    cv::Mat img(size, CV_8UC3);
    for (int k = 0; k < 45; ++k) {
      img.setTo(cv::Scalar(40, 120, 200));
      cv::circle(img, cv::Point(10 + 6 * k, 120), 20, cv::Scalar(250, 250, 250), cv::FILLED);
      sink.write(img);
    }
    EXPECT_EQ(sink.frames_written(), 45);
    EXPECT_EQ(sink.fourcc(), "avc1");  // libx264 is in Debian's libavcodec
    EXPECT_FALSE(fs::exists(out));     // nothing at the target until finish()
    sink.finish();
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"clip.mp4"});
  EXPECT_EQ(read_video(out), (VideoFacts{"h264", 320, 240, 30.0, 45}));
}

// Without libx264 the sink writes MPEG-4 part 2, and says so.
TEST(VideoSink, WithoutX264FallsBackToMp4v) {
  TempDir dir;
  const std::string out = dir / "clip.mp4";
  const ScopedEnv hide("FORMSIM_VIDEO_HIDE_ENCODERS", "libx264");
  testing::internal::CaptureStderr();
  {
    VideoSink sink(out, cv::Size(160, 120), 25);
    EXPECT_EQ(sink.fourcc(), "mp4v");
    EXPECT_EQ(sink.encoder(), "mpeg4");
    for (int k = 0; k < 10; ++k)
      sink.write(cv::Mat(cv::Size(160, 120), CV_8UC3, cv::Scalar(9 * k, 0, 0)));
    sink.finish();
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "formsim: note: libx264 is hidden by FORMSIM_VIDEO_HIDE_ENCODERS; writing " + out +
                     " as MPEG-4 part 2 (mp4v) instead of H.264\n");
  EXPECT_EQ(read_video(out), (VideoFacts{"mpeg4", 160, 120, 25.0, 10}));
}

TEST(VideoSink, NoEncoderThrowsAndLeavesNothing) {
  TempDir dir;
  const std::string out = dir / "clip.mp4";
  const ScopedEnv hide("FORMSIM_VIDEO_HIDE_ENCODERS", "mpeg4,libx264");
  try {
    VideoSink sink(out, cv::Size(160, 120), 30);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open video writer for " + out +
                                         " (tried avc1, mp4v): mpeg4 is hidden by "
                                         "FORMSIM_VIDEO_HIDE_ENCODERS");
  }
  EXPECT_TRUE(dir.entries().empty());
}

// A write error in mid-video (here the file size limit: write() fails with
// EFBIG) comes back from the encoder thread at finish(), and nothing is left
// behind. In a child process, since the limit holds for the whole process.
TEST(VideoSinkDeathTest, WriteErrorIsThrownByFinishAndLeavesNothing) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto child = [] {
    TempDir dir;
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    VideoSink sink(dir / "clip.mp4", cv::Size(320, 240), 30);
    cv::Mat img(sink.size(), CV_8UC3);
    cv::RNG rng(1);
    for (int k = 0; k < 30; ++k) {  // noise: megabytes of H.264
      rng.fill(img, cv::RNG::UNIFORM, 0, 256);
      sink.write(img);
    }
    try {
      sink.finish();
    } catch (const OutputError& e) {
      std::cerr << e.what() << "\n";
      return dir.entries().empty() ? 0 : 3;
    }
    return 2;
  };
  EXPECT_EXIT(std::_Exit(child()), testing::ExitedWithCode(0),
              "cannot write .*/clip.mp4: write failed: File too large");
}

TEST(VideoSink, WithoutFinishLeavesNothing) {
  TempDir dir;
  {
    VideoSink sink((dir.path / "abandoned.mp4").string(), cv::Size(160, 120), 30);
    sink.write(cv::Mat(cv::Size(160, 120), CV_8UC3, cv::Scalar(0, 0, 0)));
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(VideoSink, UnopenableWriterThrowsAndLeavesNothing) {
  TempDir dir;
  // A path under a regular file cannot be created, even by root.
  const fs::path blocker = dir.path / "not-a-dir";
  std::ofstream(blocker) << "x";
  const std::string out = (blocker / "clip.mp4").string();
  try {
    VideoSink sink(out, cv::Size(160, 120), 30);
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open video writer for " + out +
                                         " (tried avc1, mp4v): cannot create " + out +
                                         ": Not a directory");
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"not-a-dir"});
}

TEST(VideoRecorder, SamplesThirtyFramesPerSimulatedSecond) {
  TempDir dir;
  Scene s = registry::paper_triangle_base();
  s.time.duration = 2.0;
  Simulation sim(s);
  const std::string out = (dir.path / "run.mp4").string();
  VideoRecorder rec(sim, out, cv::Size(320, 180), builtin_theme());
  sim.add_observer(&rec);
  sim.run();
  rec.finish();
  const double expected = sim.frame().time * 30;
  EXPECT_NEAR(rec.sink().frames_written(), expected, 1.0 + 1e-9);
  EXPECT_EQ(read_video(out), (VideoFacts{"h264", 320, 180, 30.0, rec.sink().frames_written()}));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"run.mp4"});
}
