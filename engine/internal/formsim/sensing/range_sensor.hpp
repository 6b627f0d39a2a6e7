// The leader's range sensor: `rays` rays over 360 degrees out to `range`, at
// `rate_hz`. Rays are cast only against the obstacle fixtures whose bounds
// meet the sensor's disk, found with one broadphase query, so the cost
// follows what can be hit rather than the size of the world. A cast gives a
// Scan (bearings and ranges, with the scene's seeded noise and dropout);
// only the oracle sensor model also reads which fixture each ray hit.
#pragma once

#include "formsim/control/unicycle.hpp"
#include "formsim/scene/scene.hpp"
#include "formsim/sensing/scan.hpp"
#include "formsim/sim/rng.hpp"

#include <vector>

class b2Fixture;

namespace formsim {

class PhysicsWorld;
class ObstacleMemory;
struct FixtureTag;

// The tracker key of a moving body's fixture (a moving obstacle or an agent).
int moving_key(const FixtureTag& tag);

class RangeSensor {
 public:
  // `seed` drives the noise and the dropout (spec.noise, bearing_noise_deg, dropout).
  RangeSensor(const SensorSpec& spec, double dt, std::uint64_t seed = 1);

  // True when a scan is due at this step (the first step scans).
  bool due(std::uint64_t step) const { return step % period_steps_ == 0; }
  // Casts the rays from `pose` at `time`: `out` gets what the sensor returns.
  void cast(const PhysicsWorld& world, const Pose& pose, double time, Scan& out);
  // The oracle model: the obstacles the last cast's returned rays hit go to
  // `memory` whole (moving ones to its tracker, with their true pose), and
  // the returns to `points` (world).
  void reveal(ObstacleMemory& memory, std::vector<Vec2>& points) const;
  // cast() and reveal() at once.
  void scan(const PhysicsWorld& world, const Pose& pose, ObstacleMemory& memory,
            std::vector<Vec2>& points);
  int rays_cast_last() const { return rays_cast_; }
  // The agents [first, first + count) of the physics world are the sensing
  // leader's own formation, which its rays pass through; any other agent (of
  // another formation) is seen and tracked as a moving thing. By
  // default every agent is its own.
  void set_own_agents(int first, int count) {
    own_first_ = first;
    own_end_ = first + count;
  }

 private:
  SensorSpec spec_;
  Rng rng_;
  std::uint64_t period_steps_;
  std::vector<const b2Fixture*> candidates_;
  std::vector<double> best_;
  std::vector<int> best_fixture_;
  std::vector<Vec2> best_point_;
  std::vector<Vec2> ray_dirs_;  // unit, ray k at k * 2 pi / rays from the heading
  Scan scan_;                   // scan()'s
  int rays_cast_ = 0;
  int own_first_ = 0;
  int own_end_ = 1 << 30;
};

}  // namespace formsim
