// Internal: the moving obstacles as Box2D kinematic bodies. Box2D
// reports contacts between dynamic agents and kinematic bodies, and none
// between kinematic and static bodies, so they pass through walls and each
// other. Each step sets a body's velocity so that it lands on its path
// (motion_offset) at the end of the step: the path is followed without drift.
#pragma once

#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/scene/scene.hpp"

#include <vector>

class b2World;
class b2Body;

namespace formsim {

class MovingObstacles {
 public:
  MovingObstacles(b2World& world, const Scene& scene);
  // Velocities for the coming step of dt ending at time_after.
  void drive(double time_after, double dt);
  void shifts(std::vector<ObstacleShift>& out) const;

 private:
  struct Mover {
    int index;
    Obstacle obstacle;  // as in the scene, with its motion
    Vec2 start;         // its reference point at t = 0
    Vec2 placed;        // where the body started, in float: shifts start at exactly zero
    b2Body* body;
  };
  std::vector<Mover> movers_;
};

}  // namespace formsim
