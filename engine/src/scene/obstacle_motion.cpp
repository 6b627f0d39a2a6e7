#include "formsim/scene/obstacle_motion.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

Vec2 obstacle_reference(const Obstacle& o) {
  if (o.kind != Obstacle::Kind::Polygon) return o.center;
  Vec2 c(0, 0);
  for (const Vec2& p : o.points) c += p;
  return o.points.empty() ? c : Vec2(c / static_cast<double>(o.points.size()));
}

std::vector<Vec2> motion_path(const Obstacle& o) {
  std::vector<Vec2> nodes;
  if (!o.motion || o.motion->kind != ObstacleMotion::Kind::Waypoints) return nodes;
  nodes.push_back(obstacle_reference(o));
  nodes.insert(nodes.end(), o.motion->waypoints.begin(), o.motion->waypoints.end());
  if (o.motion->loop) nodes.push_back(nodes.front());
  return nodes;
}

double motion_path_length(const Obstacle& o) {
  const std::vector<Vec2> nodes = motion_path(o);
  double len = 0;
  for (std::size_t i = 1; i < nodes.size(); ++i) len += (nodes[i] - nodes[i - 1]).norm();
  return len;
}

Vec2 motion_offset(const Obstacle& o, double t) {
  if (!o.motion) return Vec2(0, 0);
  const ObstacleMotion& m = *o.motion;
  if (m.kind == ObstacleMotion::Kind::Velocity) return m.velocity * t;
  const std::vector<Vec2> nodes = motion_path(o);
  const double total = motion_path_length(o);
  if (!(total > 0) || !(m.speed > 0)) return Vec2(0, 0);
  double s = m.speed * std::max(t, 0.0);
  s = m.loop ? std::fmod(s, total) : std::min(s, total);
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    const double leg = (nodes[i] - nodes[i - 1]).norm();
    if (s <= leg && leg > 0) return nodes[i - 1] + (s / leg) * (nodes[i] - nodes[i - 1]) - nodes[0];
    s -= leg;
  }
  return nodes.back() - nodes.front();  // the end of a path that does not loop
}

double motion_speed(const Obstacle& o) {
  if (!o.motion) return 0;
  return o.motion->kind == ObstacleMotion::Kind::Velocity ? o.motion->velocity.norm()
                                                          : o.motion->speed;
}

double max_obstacle_speed(const Scene& scene) {
  double v = 0;
  for (const Obstacle& o : scene.obstacles) v = std::max(v, motion_speed(o));
  return v;
}

Obstacle translated(const Obstacle& o, const Vec2& by) {
  Obstacle out = o;
  out.center += by;
  for (Vec2& p : out.points) p += by;
  return out;
}

}  // namespace formsim
