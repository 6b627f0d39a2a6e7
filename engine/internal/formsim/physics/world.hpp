// The Box2D world: all static obstacles (and the walls of `bounds`) as
// fixtures of ONE static body, which keeps b2World::Step cheap with many
// obstacles; each moving obstacle as a kinematic body driven along its
// motion; agents as dynamic disks driven by velocity commands every step.
#pragma once

#include "formsim/control/unicycle.hpp"
#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/sim/contact_event.hpp"

#include <memory>
#include <vector>

class b2World;
class b2Body;
class b2Fixture;

namespace formsim {

class MovingObstacles;

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const Scene& scene);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  int agent_count() const { return static_cast<int>(agents_.size()); }
  Pose agent_pose(int agent) const;
  // The unicycle command for the next step: linear velocity v e(theta), angular w.
  void set_command(int agent, const Command& u);
  // One fixed step; contacts begun during it are appended to new_contacts().
  void step(double dt, std::uint64_t step_index, double time_after);
  const std::vector<ContactEvent>& new_contacts() const { return new_contacts_; }
  // Where the moving obstacles are now, as displacements from their scene positions.
  void obstacle_shifts(std::vector<ObstacleShift>& out) const;

  // Smallest distance from the agent's surface to any obstacle or wall surface,
  // looking only at fixtures within `upto` of the agent (Box2D broadphase);
  // returns `upto` when none is nearer. Negative values are not reported: 0 on overlap.
  double clearance(int agent, double upto) const;

  b2World& world() { return *world_; }
  const b2World& world() const { return *world_; }
  b2Body* obstacle_body() const { return static_body_; }

 private:
  class ContactRecorder;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<ContactRecorder> recorder_;
  std::unique_ptr<MovingObstacles> moving_;
  b2Body* static_body_ = nullptr;
  std::vector<b2Body*> agents_;
  std::vector<ContactEvent> new_contacts_;
  double agent_radius_ = 0;
};

// What a fixture stands for, stored in its user data.
struct FixtureTag {
  enum class Kind : unsigned { Agent = 1, Obstacle = 2, Wall = 3 };
  Kind kind;
  int index;
};
FixtureTag fixture_tag(const b2Fixture* fixture);

}  // namespace formsim
