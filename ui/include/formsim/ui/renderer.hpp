// Off-screen renderer: Scene + Frame -> BGR image, OpenCV only. It never
// touches Box2D. Static obstacles (and the moving ones' paths) live in a
// cached background layer; moving obstacles are drawn on every frame where
// the frame says they are; trails and contact marks accumulate from the
// frames it is given.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"
#include "formsim/ui/camera.hpp"
#include "formsim/ui/theme.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace formsim::ui {

struct RenderOptions {
  bool trails = true;
  bool formation_edges = true;
  bool planner_overlays = true;
  bool contacts = true;
  bool hud = true;
};

class Renderer {
 public:
  Renderer(const Scene& scene, cv::Size size, const Theme& theme);

  // Accumulates the frame (trail points, new contacts) and draws it into
  // `out` (reallocated to size() x CV_8UC3 if needed).
  void draw(const Frame& frame, cv::Mat& out);
  // Accumulates without drawing, for frames that are not shown (a video
  // samples 30 frames per simulated second but every step's contacts count).
  // Calling it and then draw() on the same frame accumulates it once.
  void accumulate(const Frame& frame);
  // Forgets trails and contact marks (a new run).
  void reset();

  void set_planner_name(std::string name) { planner_name_ = std::move(name); }
  void set_options(const RenderOptions& o) { options_ = o; }
  const RenderOptions& options() const { return options_; }
  // Replaces the scene (the editor changed it); the background is redrawn.
  void set_scene(const Scene& scene);
  void set_camera(const Camera& camera);
  const Camera& camera() const { return camera_; }
  cv::Size size() const { return size_; }
  const Theme& theme() const { return theme_; }

 private:
  void ensure_background();
  void draw_background(cv::Mat& img) const;
  void draw_obstacle(const Obstacle& o, const Color& fill, cv::Mat& img) const;
  void draw_motion_path(const Obstacle& o, cv::Mat& img) const;
  void draw_moving(const Frame& frame, cv::Mat& img) const;  // the moving obstacles, where they are now
  void draw_planner(const PlannerView& view, const Frame& frame, cv::Mat& img) const;
  void draw_hud(const Frame& frame, cv::Mat& img) const;
  double px(double width_at_720) const;  // theme width -> pixels at this size

  Scene scene_;
  cv::Size size_;
  Theme theme_;
  Camera camera_;
  RenderOptions options_;
  std::string planner_name_;
  std::vector<std::vector<int>> leader_index_;  // per agent: indices of its leaders

  cv::Mat background_;
  bool background_valid_ = false;

  std::vector<std::vector<Vec2>> trails_;  // world points per agent
  std::vector<Vec2> contacts_;             // world points
  std::optional<std::uint64_t> last_step_;
  double last_time_ = -1;
};

}  // namespace formsim::ui
