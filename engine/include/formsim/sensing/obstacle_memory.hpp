// What the leader knows of the world: the obstacle points its rays have hit
// and the shapes of the obstacles those rays recognised. The planners see
// only this memory, never the scene's obstacle list (the world is partially
// unknown). The shapes live in a private Box2D world so the planner's
// queries use Box2D's broadphase and exact overlap tests.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sensing/motion_tracker.hpp"

#include <memory>
#include <vector>

class b2World;
class b2Body;
class b2Shape;
class b2Fixture;
struct b2AABB;
struct b2Transform;

namespace formsim {

class ObstacleMemory {
 public:
  // `obstacles` and `walls`: how many of each the world has (ids only).
  ObstacleMemory(int obstacles, int walls, double point_cell = 0.5);
  ~ObstacleMemory();
  ObstacleMemory(const ObstacleMemory&) = delete;
  ObstacleMemory& operator=(const ObstacleMemory&) = delete;

  // A ray hit `point` on obstacle (or wall) `index`, whose shape is `shape`.
  void record_hit(bool wall, int index, const b2Shape& shape, const Vec2& point);
  // A ray hit `point` on a body that moves (issue 8), identified by `key`,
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
  const std::vector<Vec2>& points() const { return points_; }
  int known_shapes() const { return known_; }
  // Calls f(const b2Fixture&) for every known shape whose AABB meets `box`.
  template <class F>
  void for_each_shape_in(const b2AABB& box, F&& f) const;
  void query(const b2AABB& box, std::vector<const b2Fixture*>& out) const;

 private:
  std::unique_ptr<b2World> world_;
  b2Body* body_ = nullptr;
  std::vector<char> seen_obstacle_;
  std::vector<char> seen_wall_;
  int known_ = 0;
  double cell_;
  std::vector<Vec2> points_;
  std::vector<long long> point_keys_;  // sorted grid keys of points_
  MotionTracker tracker_;
  std::vector<Vec2> moving_points_;
};

template <class F>
void ObstacleMemory::for_each_shape_in(const b2AABB& box, F&& f) const {
  thread_local std::vector<const b2Fixture*> hits;
  hits.clear();
  query(box, hits);
  for (const b2Fixture* fx : hits) f(*fx);
}

}  // namespace formsim
