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

// Obstacles with their figures rounded to 0.1 (angles to a degree), as a
// scene file would hold them.
inline Obstacle circle(const Vec2& c, double r) {
  Obstacle o;
  o.kind = Obstacle::Kind::Circle;
  o.center = Vec2(round1(c.x()), round1(c.y()));
  o.radius = round1(r);
  return o;
}

inline Obstacle box(const Vec2& c, const Vec2& size, double angle_deg = 0) {
  Obstacle o;
  o.kind = Obstacle::Kind::Box;
  o.center = Vec2(round1(c.x()), round1(c.y()));
  o.size = Vec2(round1(size.x()), round1(size.y()));
  o.angle_deg = std::round(angle_deg);
  return o;
}

// Named family-seed, seeded with seed, bounds [0, 0, width, height], the
// leader at (22.3, height / 2) and its followers 17.3 behind, 10 either side,
// a sensor of 180 rays, and `expect: {contacts: 0}`.
inline Scene triangle_field(const std::string& family, std::uint64_t seed, double duration,
                            double width, double height) {
  Scene s = paper_triangle_base();
  s.name = family + "-" + std::to_string(seed);
  s.time.seed = seed;
  s.time.duration = duration;
  s.bounds = Bounds{0, 0, width, height};
  const double y0 = round1(height / 2);
  s.formations[0].agents[0].x = 22.3;
  s.formations[0].agents[0].y = y0;
  s.formations[0].agents[1].x = 22.3 - 17.3;
  s.formations[0].agents[1].y = y0 + 10;
  s.formations[0].agents[2].x = 22.3 - 17.3;
  s.formations[0].agents[2].y = y0 - 10;
  // Rays 2 degrees apart: at the sensor's range they are closer than the
  // smallest obstacle is wide, so nothing slips between them unseen.
  s.formations[0].leader.sensor.rays = 180;
  // What a generated scene asserts: no contact.
  Expect e;
  e.contacts = 0;
  s.expect = e;
  return s;
}

}  // namespace formsim::registry::field
