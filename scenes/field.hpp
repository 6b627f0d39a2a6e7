// What the generated families share: the paper's triangle heading +x at
// mid-height of a field of the given size, and the bookkeeping of what has
// been placed on it.
#pragma once

#include "formsim/registry.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace formsim::registry::field {

struct Placed {
  Vec2 c;
  double r;  // bounding radius
};

inline double round1(double v) { return std::round(v * 10) / 10; }

// Named family-seed, seeded with seed, bounds [0, 0, width, height], the
// leader at (22.3, height / 2) and its followers 17.3 behind, 10 either side.
inline Scene triangle_field(const std::string& family, std::uint64_t seed, double duration,
                            double width, double height) {
  Scene s = paper_triangle_base();
  s.name = family + "-" + std::to_string(seed);
  s.time.seed = seed;
  s.time.duration = duration;
  s.bounds = Bounds{0, 0, width, height};
  const double y0 = round1(height / 2);
  s.agents[0].x = 22.3;
  s.agents[0].y = y0;
  s.agents[1].x = 22.3 - 17.3;
  s.agents[1].y = y0 + 10;
  s.agents[2].x = 22.3 - 17.3;
  s.agents[2].y = y0 - 10;
  return s;
}

}  // namespace formsim::registry::field
