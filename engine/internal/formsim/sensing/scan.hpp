// One sweep of the leader's range sensor, as a real sensor reports it: per
// ray, its bearing and the range of its return, or no return. Nothing about
// what was hit (no shape, no body, no identity) is in it; the obstacle map
// of the `points` sensor model (point_map.hpp) is built from scans alone.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace formsim {

struct Scan {
  double time = 0;               // s
  Vec2 origin{0, 0};             // the sensor, world frame
  double max_range = 0;          // a ray without return saw free space up to here
  double heading = 0;            // ray k points at heading + k 2 pi / size() (before bearing noise)
  std::vector<double> bearings;  // world frame, rad, as reported (with bearing noise)
  std::vector<double> ranges;    // the return's range; max_range without one
  std::vector<char> hit;         // 1 when the ray returned

  std::size_t size() const { return bearings.size(); }
  // The return of ray k, world frame.
  Vec2 point(std::size_t k) const {
    return origin + ranges[k] * Vec2(std::cos(bearings[k]), std::sin(bearings[k]));
  }
  void clear() {
    bearings.clear();
    ranges.clear();
    hit.clear();
  }
};

}  // namespace formsim
