// The interactive editor's state and actions, without a window: the scene
// model being edited, the selection, the camera (pan/zoom), the simulation
// speed and the dirty flag. The window layer (editor.cpp) only maps HighGUI
// events to these methods, so everything here is unit-testable.
//
// Every edit is applied to a copy of the scene and checked with
// validate_scene; an edit that would make the scene invalid is refused (the
// previous model is kept) and status() says why. Each accepted edit bumps
// revision(), which tells the window layer to rebuild the Simulation.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/ui/camera.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace formsim::ui {

struct Selection {
  // Waypoint: one waypoint of a moving obstacle's path.
  enum class Kind { None, Obstacle, Agent, Goal, Waypoint };
  Kind kind = Kind::None;
  int index = -1;     // obstacle or agent index (in its formation); -1 otherwise
  int waypoint = -1;  // Waypoint: index into the obstacle's motion.waypoints
  int formation = 0;  // Agent, Goal: the index of their formation in Scene::formations
  bool operator==(const Selection& o) const {
    return kind == o.kind && index == o.index && waypoint == o.waypoint && formation == o.formation;
  }
  bool operator!=(const Selection& o) const { return !(*this == o); }
};

// The agent `s` selects, or nullptr when it selects none (or no longer exists).
const AgentSpec* selected_agent(const Scene& scene, const Selection& s);

class EditorModel {
 public:
  // `scene` must be valid. `path` is where save() writes.
  EditorModel(Scene scene, std::string path, cv::Size image = {1280, 720});

  // --- the model --------------------------------------------------------
  const Scene& scene() const { return scene_; }
  const std::string& path() const { return path_; }
  bool dirty() const { return dirty_; }
  std::uint64_t revision() const { return revision_; }  // bumps on each accepted edit
  const std::string& status() const { return status_; }
  void set_status(std::string s) { status_ = std::move(s); }

  // --- hit testing (world coordinates) ------------------------------------
  // What is under `p`, within `tolerance` scene units: agents first (the
  // nearest of any formation), then a goal (the first formation's whose disk
  // holds p), then moving obstacles' waypoints, then obstacles (the nearest; the
  // last drawn on ties).
  Selection hit_test(const Vec2& p, double tolerance = 0) const;
  int obstacle_at(const Vec2& p, double tolerance = 0) const;  // -1: none

  const Selection& selection() const { return selection_; }
  void select(const Selection& s) { selection_ = s; }

  // --- editing ------------------------------------------------------------
  // Left-drag: begin selects what is under p (false if nothing); drag_to
  // moves it by (p - start) from where it was when the drag began; dragging
  // a leader moves its whole formation; dragging a waypoint reshapes its
  // obstacle's path. Refused moves keep the last valid
  // position. end_drag finishes.
  bool begin_drag(const Vec2& p, double tolerance = 0);
  bool drag_to(const Vec2& p);
  void end_drag();
  bool dragging() const { return dragging_; }

  // Adds an obstacle centred at p and selects it.
  bool add_circle(const Vec2& p, double radius = 5);
  bool add_box(const Vec2& p, Vec2 size = {10, 10}, double angle_deg = 0);
  // Removes the obstacle under p (within tolerance). False if none.
  bool delete_at(const Vec2& p, double tolerance = 0);
  bool delete_selected();
  // Scales the selected obstacle about its centre (circle radius, box size,
  // polygon about its centroid).
  bool resize_selected(double factor);
  // Rotates the selected box (or polygon) by deg, counter-clockwise.
  bool rotate_selected(double deg);
  // The registered planners in turn (free_region -> leader_only -> straight
  // -> ... -> free_region); returns the new name. Changes every formation's
  // leader.planner to the one after the first formation's, with that
  // planner's default options (it is saved with the scene).
  std::string cycle_planner();
  // Replaces the scene wholesale if valid (used by tests and undo-like code).
  bool apply(const Scene& candidate, const std::string& what);

  // --- files --------------------------------------------------------------
  // Writes the scene atomically to path() and clears the dirty flag. Throws
  // on I/O failure (status() says so too).
  void save();
  // SCENE.autosave.yaml beside the scene ("dir/paper.yaml" ->
  // "dir/paper.autosave.yaml").
  std::string autosave_path() const;
  // Writes autosave_path() without clearing dirty; returns the path.
  std::string autosave();

  // --- camera -------------------------------------------------------------
  const Camera& camera() const { return camera_; }
  cv::Size image_size() const { return image_; }
  void fit_view();                                        // whole scene in view
  void pan_pixels(double dx, double dy);                  // content moves by (dx, dy) px
  void zoom_at(const cv::Point2d& pixel, double factor);  // keeps `pixel` fixed
  Vec2 to_world(const cv::Point2d& pixel) const { return camera_.to_world(pixel); }
  double pixels_to_world(double px) const { return px / camera_.scale(); }

  // --- simulation pacing --------------------------------------------------
  // Sim seconds per wall second, one of 0.25, 0.5, 1, 2, 4, 8.
  double speed() const { return speed_; }
  void faster();
  void slower();
  // Physics steps to run for `wall_dt` seconds of wall time at speed();
  // fractional steps carry over. At most `max_steps` per call (the rest is
  // dropped, so a slow machine runs slower instead of falling behind).
  int steps_for(double wall_dt, int max_steps = 2000);
  void reset_pacing() { step_debt_ = 0; }

 private:
  bool move_selection_to(const Vec2& delta);  // from drag_origin_
  void set_camera(const Vec2& center, double scale);

  Scene scene_;
  std::string path_;
  bool dirty_ = false;
  std::uint64_t revision_ = 0;
  std::string status_;
  Selection selection_;

  bool dragging_ = false;
  Vec2 drag_start_{0, 0};
  Scene drag_origin_;

  cv::Size image_;
  Camera camera_;
  Vec2 center_{0, 0};
  double scale_ = 1;

  double speed_ = 1;
  double step_debt_ = 0;
};

}  // namespace formsim::ui
