// What the leader knows of the world, its obstacle map: the obstacle points
// its rays have hit, the shapes it holds obstacles to be, and the moving
// things it tracks. The planners see only this memory, never the scene's
// obstacle list (the world is partially unknown). Under the points sensor
// model the shapes are made from the points alone (point_map.hpp); under the
// oracle model a ray's hit recognises its obstacle's whole shape. The shapes
// live in a private Box2D world so the planner's queries use Box2D's
// broadphase and exact overlap tests.
#pragma once

#include "formsim/planning/convex.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/sensing/motion_tracker.hpp"
#include "formsim/sensing/point_grid.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

class b2World;
class b2Body;
class b2Shape;
class b2Fixture;
struct b2AABB;
struct b2Transform;

namespace formsim {

// A recognised shape: its fixture in the memory's world, and the same shape
// in double precision for the planners' exact tests.
struct KnownShape {
  const b2Fixture* fixture = nullptr;
  convex::Shape exact;
};

class ObstacleMemory {
 public:
  // Points the memory makes room for at construction (a long run's worth).
  static constexpr std::size_t kPointReserve = 4096;

  // `obstacles` and `walls`: how many of each the world has (ids only).
  ObstacleMemory(int obstacles, int walls, double point_cell = 0.5);
  ~ObstacleMemory();
  ObstacleMemory(const ObstacleMemory&) = delete;
  ObstacleMemory& operator=(const ObstacleMemory&) = delete;

  // The oracle model: a ray hit `point` on obstacle (or wall) `index`, whose
  // shape is `shape`.
  void record_hit(bool wall, int index, const b2Shape& shape, const Vec2& point);
  // The points model's shapes: `shape` (world coordinates) in slot `slot`,
  // replacing what was there, or in a new slot when `slot` < 0. Returns the slot.
  int put_shape(int slot, const b2Shape& shape);
  void remove_shape(int slot);
  // The points model's tracks (point_tracker.hpp) write to the tracker, then
  // publish their sweeps as update_motion() does.
  MotionTracker& tracker() { return tracker_; }
  void publish_motion(double time, const Vec2& leader, double leader_speed);
  b2Body& tracker_body() { return *body_; }
  // A ray hit `point` on a body that moves, identified by `key`,
  // with `shape` in its frame and the body at `xf`. It is tracked, not
  // remembered: see MotionTracker.
  void record_moving_hit(int key, const b2Shape& shape, const b2Transform& xf, const Vec2& point);
  // After each scan, at `time`, the leader at `leader` cruising at
  // `leader_speed`: the moving bodies' predicted sweeps replace the previous
  // ones among the shapes the planner sees.
  void update_motion(double time, const Vec2& leader, double leader_speed);
  // Sample points of those sweeps (the eq. (7) test reads points, not shapes).
  const std::vector<Vec2>& moving_points() const { return moving_points_; }
  const MotionTracker& motion() const { return tracker_; }

  // Points, de-duplicated on a grid of `point_cell`.
  const std::vector<Vec2>& points() const { return grid_.all(); }
  PointGrid& grid() { return grid_; }
  const PointGrid& grid() const { return grid_; }
  int known_shapes() const { return known_; }
  // The tile size of the points' grid.
  static constexpr double kTile = 4.0;
  const KnownShape& shape(int index) const {
    return index >= kSweepBase ? sweep_shapes_[static_cast<std::size_t>(index - kSweepBase)]
                               : shapes_[static_cast<std::size_t>(index)];
  }
  // shape(index) while it is there (a shape named at one decision may have
  // gone by the next), else null.
  const KnownShape* shape_if(int index) const {
    const KnownShape* k = nullptr;
    if (index >= kSweepBase) {
      if (static_cast<std::size_t>(index - kSweepBase) < sweep_shapes_.size())
        k = &sweep_shapes_[static_cast<std::size_t>(index - kSweepBase)];
    } else if (index >= 0 && static_cast<std::size_t>(index) < shapes_.size()) {
      k = &shapes_[static_cast<std::size_t>(index)];
    }
    return k && k->fixture ? k : nullptr;
  }
  // Does the AABB of a known shape come within r of c? The query stops at
  // the first that does.
  bool any_shape_within(const Vec2& c, double r) const;
  // Indices (for shape()) of the known shapes whose broadphase bounds meet
  // `box`, in the broadphase's order, and maybe a few more nearby (callers
  // test every shape exactly). A planner's decision asks for many boxes close
  // together, so one query over `box` grown by `slack` answers every later
  // box inside it, until a new shape is recorded; the last few such queries
  // are kept. Valid until the next call.
  const std::vector<int>& shapes_near(const b2AABB& box, float slack) const;
  // The same indices for `box` alone, into `out`, leaving shapes_near's
  // answer as it is.
  void shapes_in(const b2AABB& box, std::vector<int>& out) const;
  // Is shape `index` a moving thing's predicted sweep (or its disk where it
  // stands, until its motion is known), not a part of the map?
  static constexpr bool is_sweep(int index) { return index >= kSweepBase; }
  // The track (its place in motion().tracks()) whose sweep shape `index` is.
  std::size_t sweep_track(int index) const {
    return sweep_track_[static_cast<std::size_t>(index - kSweepBase)];
  }
  // Changes whenever the set of known shapes (or of predicted sweeps) does:
  // an answer about the shapes computed at one version holds until the next.
  // Versions are unique across memories, so no two memories ever share one.
  std::uint64_t shapes_version() const { return shapes_version_; }

 private:
  std::unique_ptr<b2World> world_;
  b2Body* body_ = nullptr;
  std::vector<char> seen_obstacle_;
  std::vector<char> seen_wall_;
  int known_ = 0;
  std::vector<KnownShape> shapes_;  // by fixture user data
  // The moving things' predicted sweeps (update_motion), from index kSweepBase.
  static constexpr int kSweepBase = 1 << 30;
  std::vector<KnownShape> sweep_shapes_;
  std::vector<std::size_t> sweep_track_;  // per sweep shape
  std::vector<int> free_slots_;           // put_shape's slots whose shape was removed
  PointGrid grid_;
  MotionTracker tracker_;
  std::vector<Vec2> moving_points_;
  // shapes_near's last few queries: each one's box (lower x, y, upper x, y)
  // and its answer. A decision's sweeps go round the leader and out to the
  // ends of its paths: one box alone is missed at every other query.
  struct NearQuery {
    float box[4] = {0, 0, 0, 0};
    std::vector<int> shapes;
  };
  static constexpr std::size_t kNearQueries = 4;
  mutable std::array<NearQuery, kNearQueries> near_;
  mutable std::size_t near_count_ = 0, near_next_ = 0;
  std::uint64_t shapes_version_ = new_version();
  static std::uint64_t new_version();
  void refresh_sweeps();
};

}  // namespace formsim
