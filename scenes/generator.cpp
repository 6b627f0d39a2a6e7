#include "formsim/generator.hpp"

#include "formsim/registry.hpp"
#include "formsim/sim/rng.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace formsim::registry {

namespace {

struct Placed {
  Vec2 c;
  double r;  // bounding radius
};

double round1(double v) { return std::round(v * 10) / 10; }

}  // namespace

Scene generated_scene(std::uint64_t seed) {
  Rng rng(seed * 0x9E3779B97F4A7C15ull + 1);
  auto u = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  Scene s = paper_triangle_base();
  s.name = "generated-" + std::to_string(seed);
  s.time.seed = seed;
  s.time.duration = 180;
  const double width = round1(u(260, 400)), height = round1(u(180, 260));
  s.bounds = Bounds{0, 0, width, height};
  const double y0 = round1(height / 2);
  const double dy = 10, dx = 17.3;
  s.agents[0].x = 22.3;
  s.agents[0].y = y0;
  s.agents[1].x = 22.3 - dx;
  s.agents[1].y = y0 + dy;
  s.agents[2].x = 22.3 - dx;
  s.agents[2].y = y0 - dy;
  s.leader.goal = Vec2(round1(width - 20), round1(u(0.3 * height, 0.7 * height)));
  // Rays 2 degrees apart: at the sensor's range they are closer than the
  // smallest obstacle is wide, so nothing slips between them unseen.
  s.leader.sensor.rays = 180;

  const FormationSpec& f = s.formation;
  // Wider than the free region (d + 2 (r + eps)) by a margin for the turns.
  const double gap = f.spacing + 2 * (f.agent_radius + f.epsilon) + 6;
  const int wanted = static_cast<int>(u(8, 26));
  std::vector<Placed> placed;
  for (int tries = 0; tries < 20000 && static_cast<int>(placed.size()) < wanted; ++tries) {
    const double r = u(3, 8);
    const Vec2 c(u(60, width - 40), u(r + 2, height - r - 2));
    if ((c - s.leader.goal).norm() < r + 25) continue;
    bool ok = true;
    for (const Placed& p : placed) ok = ok && (c - p.c).norm() >= p.r + r + gap;
    if (!ok) continue;
    Obstacle o;
    const double kind = u(0, 3);
    if (kind < 1) {
      o.kind = Obstacle::Kind::Circle;
      o.center = Vec2(round1(c.x()), round1(c.y()));
      o.radius = round1(r);
    } else if (kind < 2) {
      o.kind = Obstacle::Kind::Box;
      o.center = Vec2(round1(c.x()), round1(c.y()));
      // A box whose half-diagonal is r.
      const double a = u(0.3, 1.2);
      o.size = Vec2(round1(2 * r * std::cos(a)), round1(2 * r * std::sin(a)));
      o.angle_deg = std::round(u(0, 180));
    } else {
      o.kind = Obstacle::Kind::Polygon;
      // A convex triangle or quadrilateral inscribed in the circle of radius r.
      const int n = u(0, 1) < 0.5 ? 3 : 4;
      const double start = u(0, 2 * std::numbers::pi);
      for (int i = 0; i < n; ++i) {
        const double a = start + 2 * std::numbers::pi * i / n + u(-0.3, 0.3);
        o.points.emplace_back(round1(c.x() + r * std::cos(a)), round1(c.y() + r * std::sin(a)));
      }
    }
    placed.push_back({c, r + 0.2});
    s.obstacles.push_back(o);
  }
  Expect e;
  e.contacts = 0;
  s.expect = e;
  return s;
}

}  // namespace formsim::registry
