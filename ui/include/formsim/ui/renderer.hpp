// Off-screen renderer: Scene + Frame -> BGR image, OpenCV only. It never
// touches Box2D. Static obstacles (and the moving ones' paths) live in a
// cached background layer; moving obstacles are drawn on every frame where
// the frame says they are; trails and contact marks accumulate from the
// frames it is given.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"
#include "formsim/ui/camera.hpp"
#include "formsim/ui/captions.hpp"
#include "formsim/ui/theme.hpp"

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace formsim::ui {

struct RenderOptions {
  bool trails = true;
  bool formation_edges = true;
  bool planner_overlays = true;
  bool contacts = true;
  bool hud = true;
  // Agents are drawn this many times their true radius (drawing only);
  // 0: default_agent_scale of their true size at this image's scale.
  double agent_scale = 0;
  bool legend = false;  // a box naming the overlays drawn so far, top right
  std::string title;    // when not empty, a band above the scene holds it
  // The image height the theme's widths and text are scaled for (0: the
  // image's own): a compare panel is scaled for the whole frame.
  int unit_height = 0;
};

// Agents narrower than this at 720 pixels high are hard to see in a talk;
// like the theme's widths it grows with the image (21 px at 1080).
inline constexpr double kMinAgentPixels = 14;
// The scale that draws an agent `diameter_px` across at least
// kMinAgentPixels * `unit` (the image's height / 720), and never shrinks it.
double default_agent_scale(double diameter_px, double unit = 1);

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
  void set_options(const RenderOptions& o);
  const RenderOptions& options() const { return options_; }
  // Replaces the scene (the editor changed it); the background is redrawn.
  void set_scene(const Scene& scene);
  void set_camera(const Camera& camera);
  const Camera& camera() const { return camera_; }
  cv::Size size() const { return size_; }
  const Theme& theme() const { return theme_; }
  // The scale agents are drawn at, and their drawn radius in pixels.
  double agent_scale() const;
  double agent_radius_px() const;
  // What the overlays drawn since the last reset() were, for the legend.
  const LegendItems& legend_items() const { return drawn_; }
  double unit() const;  // px(1): pixels per pixel of a 720-pixel-high image

 private:
  void ensure_background();
  void draw_background(cv::Mat& img) const;
  void draw_obstacle(const Obstacle& o, const Color& fill, cv::Mat& img) const;
  void draw_motion_path(const Obstacle& o, cv::Mat& img) const;
  void draw_moving(const Frame& frame,
                   cv::Mat& img) const;  // the moving obstacles, where they are now
  // `leader`: the index in frame.agents of the leader whose planner it is.
  void draw_planner(const PlannerView& view, const Frame& frame, cv::Mat& img, std::size_t leader);
  void draw_hud(const Frame& frame, cv::Mat& img);
  void fit_camera();
  int hud_line_height() const;
  int title_band() const;
  void extend_trail(std::size_t agent, int thickness);
  void blend_trail(std::size_t agent, const cv::Scalar& color, cv::Mat& img) const;
  double px(double width_at_720) const;  // theme width -> pixels at this size

  Scene scene_;
  std::vector<AgentSpec> agents_;  // every formation's, in Frame::agents order
  cv::Size size_;
  Theme theme_;
  Camera camera_;
  RenderOptions options_;
  LegendItems drawn_;
  std::string planner_name_;
  std::vector<std::vector<int>> leader_index_;  // per agent: indices of its leaders

  cv::Mat background_;  // grid, bounds and obstacles, drawn once per camera
  bool background_valid_ = false;
  std::vector<std::vector<cv::Point>> goal_disks_;  // one per formation, with the background
  // Sensed points, hundreds a frame, are stamped from antialiased disks drawn
  // with the background, one per quarter-pixel offset, not one cv::circle each.
  std::array<cv::Mat, 16> dot_stamps_;
  int dot_half_ = 0;  // stamp centre offset, pixels
  void stamp_dot(cv::Mat& img, cv::Point fixed_point, const cv::Scalar& color) const;

  // Each trail's antialiased coverage, kept between frames in square tiles
  // that exist only where the trail has been: a frame draws only the
  // segments added since the last one, then blends the tiles.
  struct TrailTiles {
    std::vector<int> slot;           // tile index (row-major) -> index in tiles, or -1
    std::vector<cv::Mat> tiles;      // CV_8UC1, kTrailTile square
    std::vector<cv::Point> origins;  // each tile's top-left pixel
    std::size_t drawn = 0;           // trail points drawn into the tiles
  };
  static constexpr int kTrailTile = 32;
  std::vector<TrailTiles> trail_tiles_;

  // Reused per frame so drawing allocates nothing once warm: the coverage
  // mask of translucent shapes, the points of the shape at hand, the HUD
  // (four lines and a Table 1 step per formation).
  cv::Mat mask_;
  std::vector<cv::Point> pts_;
  std::vector<std::string> hud_lines_;

  // Text as antialiased coverage, drawn again only when its string changes:
  // most HUD lines stay the same for many frames.
  struct TextStamp {
    std::string text;
    double scale = 0;
    int thickness = 0;
    cv::Size size;     // cv::getTextSize
    cv::Mat coverage;  // CV_8UC1
    cv::Point offset;  // coverage's top-left from the text origin
  };
  std::vector<TextStamp> text_stamps_;  // one per HUD line
  const TextStamp& text_stamp(std::size_t slot, std::string_view text, double scale, int thickness);
  static void stamp_text(cv::Mat& img, const TextStamp& t, cv::Point org, const cv::Scalar& color);

  std::vector<std::vector<Vec2>> trails_;  // world points per agent
  std::vector<Vec2> contacts_;             // world points
  std::optional<std::uint64_t> last_step_;
  double last_time_ = -1;
};

}  // namespace formsim::ui
