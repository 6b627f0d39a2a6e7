#include "moving_obstacles.hpp"

#include "obstacle_fixtures.hpp"

#include <box2d/box2d.h>

namespace formsim {

MovingObstacles::MovingObstacles(b2World& world, const Scene& scene) {
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    if (!o.motion) continue;
    const Vec2 ref = obstacle_reference(o);
    b2BodyDef def;
    def.type = b2_kinematicBody;
    def.position.Set(static_cast<float>(ref.x()), static_cast<float>(ref.y()));
    b2Body* body = world.CreateBody(&def);
    // The shape in the body's frame: the obstacle moved so its reference point is the origin.
    add_obstacle(body, translated(o, -ref), static_cast<int>(i));
    const b2Vec2 placed = body->GetPosition();
    movers_.push_back({static_cast<int>(i), o, ref, Vec2(placed.x, placed.y), body});
  }
}

void MovingObstacles::drive(double time_after, double dt) {
  for (const Mover& m : movers_) {
    const Vec2 target = m.start + motion_offset(m.obstacle, time_after);
    const b2Vec2 now = m.body->GetPosition();
    // Aim at the path point itself rather than integrate the path's velocity:
    // float rounding cannot accumulate.
    const Vec2 v = (target - Vec2(now.x, now.y)) / dt;
    m.body->SetLinearVelocity(b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())));
  }
}

void MovingObstacles::shifts(std::vector<ObstacleShift>& out) const {
  out.clear();
  for (const Mover& m : movers_) {
    const b2Vec2 p = m.body->GetPosition();
    out.push_back({m.index, Vec2(p.x, p.y) - m.placed});
  }
}

}  // namespace formsim
