// Where a moving obstacle is: its shape translated by
// motion_offset(o, t) from its place in the scene. Pure functions of the
// scene model, shared by the physics (which drives kinematic bodies along
// them), the validator, the renderer and the editor.
#pragma once

#include "formsim/scene/scene.hpp"

#include <vector>

namespace formsim {

// A moving obstacle's displacement from its scene position at some instant.
struct ObstacleShift {
  int obstacle = 0;  // index into Scene::obstacles
  Vec2 offset{0, 0};
};

// The point a motion moves: a circle's or box's centre, a polygon's vertex mean.
Vec2 obstacle_reference(const Obstacle& o);
// Displacement from the scene position at time t (zero for a static obstacle).
Vec2 motion_offset(const Obstacle& o, double t);
// Nominal speed (|velocity|, or the path speed); zero for a static obstacle.
double motion_speed(const Obstacle& o);
// The fastest obstacle of the scene; zero when none moves.
double max_obstacle_speed(const Scene& scene);
// A waypoint path's nodes: the reference point, then the waypoints (and the
// reference point again when it loops). Empty for velocity motion.
std::vector<Vec2> motion_path(const Obstacle& o);
// The waypoint path's length (one lap when it loops).
double motion_path_length(const Obstacle& o);
// The obstacle's geometry moved by `by` (its motion is left as it is).
Obstacle translated(const Obstacle& o, const Vec2& by);

}  // namespace formsim
