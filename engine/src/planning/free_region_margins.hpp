// The free-region planner's nested regions, as margins over the bodies
// (free_region_planner.cpp builds them, reshape.cpp rebuilds them).
#pragma once

#include "formsim/sensing/motion_tracker.hpp"

namespace formsim::margins {

// A shape this close to the free region counts as touching it: sliding along
// an obstacle's edge must not read as a collision.
inline constexpr double kTouch = 0.5;
// A heading not already held must be clear with the region grown by this
// much on every side (hysteresis).
inline constexpr double kSwitchMargin = 1.0;
// The last inner region: the bodies plus this.
inline constexpr double kBodyMargin = 0.1;
// In recovery, what is this much nearer than the free region's edge (or eq.
// (7)'s threshold) is held to the inner regions.
inline constexpr double kRecoverReach = 10.0;
// The shortest back-out worth driving (scene units).
inline constexpr double kMinBackOut = 2.0;
// A moving track slower than this (units/s) stands: another formation
// stopped, or a post that flickered in and out of the map (the trackers'
// own threshold for a standstill).
inline constexpr double kStandingSpeed = 0.4;
// Is a track's speed, less two standard deviations, over a standstill's
// (a mover the timing predicts, one a crossing is timed against)?
inline bool told_moving(const MotionTracker::Track& t) {
  return t.moving_known && t.velocity.norm() - 2 * t.sigma_vel > kStandingSpeed;
}

}  // namespace formsim::margins
