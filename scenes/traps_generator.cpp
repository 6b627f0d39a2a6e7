// The `traps` family of generated scenes (generator.hpp): what a local rule
// gets stuck in, across the straight way to the goal.
#include "formsim/generator.hpp"

#include "field.hpp"

#include "formsim/registry.hpp"
#include "formsim/sim/rng.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace formsim::registry {

namespace {

using field::box;
using field::circle;
using field::Placed;
using field::round1;

// Traps of every kind, or pockets only (the same draws either way).
Scene trap_field(std::uint64_t seed, const std::string& family, bool pockets_only) {
  Rng rng(seed * 0xD1B54A32D192ED03ull + 7);
  auto u = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  const double width = round1(u(320, 420)), height = round1(u(230, 270));
  Scene s = field::triangle_field(family, seed, 240, width, height);
  const double y0 = s.formations[0].agents[0].y;
  s.formations[0].leader.goal = Vec2(round1(width - 20), round1(y0 + u(-20, 20)));

  const FormationSpec& f = s.formations[0].formation;
  const double leader_fits = 2 * (f.agent_radius + f.epsilon) + 2;  // a gap the leader passes
  const double formation_needs = f.spacing + 2 * (f.agent_radius + f.epsilon);
  // Traps stay within this of the straight way: above and below them the
  // formation always has room to go round.
  const double band = 55;
  std::vector<Placed> placed;
  auto add = [&](const Obstacle& o, const Vec2& c, double r) {
    s.obstacles.push_back(o);
    placed.push_back({c, r});
  };
  // Two or three traps, spread along the way.
  const int traps = static_cast<int>(u(2, 4));
  const double span = (width - 90) - 80;
  for (int t = 0; t < traps; ++t) {
    const double x = 80 + span * (t + 0.5) / traps + u(-10, 10);
    const double yc = y0 + u(-10, 10);
    const double gap = u(leader_fits, formation_needs - 4);  // the leader fits, the formation not
    const double drawn = u(0, 3);  // drawn for pockets too: the rest of the scene is the same
    const double kind = pockets_only ? 1.5 : drawn;
    if (kind < 1) {
      // A gate: two posts with a gap between them.
      const double r1 = u(5, 12), r2 = u(5, 12);
      add(circle({x, yc + 0.5 * gap + r1}, r1), {x, yc + 0.5 * gap + r1}, r1);
      add(circle({x, yc - 0.5 * gap - r2}, r2), {x, yc - 0.5 * gap - r2}, r2);
    } else if (kind < 2) {
      // A pocket: three walls open toward the start.
      const double h = u(40, 70), depth = u(25, 40), th = 4;
      add(box({x, yc}, {th, h}), {x, yc}, 0.5 * h);
      for (double side : {1.0, -1.0}) {
        const Vec2 c(x - 0.5 * depth, yc + side * 0.5 * h);
        add(box(c, {depth, th}), c, 0.5 * depth);
      }
    } else {
      // A wall across the way with a door the formation does not fit.
      const double half = u(30, 45), th = 4;
      for (double side : {1.0, -1.0}) {
        const double len = half - 0.5 * gap;
        const Vec2 c(x, yc + side * (0.5 * gap + 0.5 * len));
        add(box(c, {th, len}), c, 0.5 * len);
      }
    }
  }
  // Some scattered posts outside the band, as far apart as in the plain
  // family, to find the way round between.
  const double apart = formation_needs + 30;
  const int scattered = static_cast<int>(u(3, 9));
  for (int tries = 0, n = 0; tries < 5000 && n < scattered; ++tries) {
    const double r = u(3, 7);
    const Vec2 c(u(60, width - 40), u(r + 2, height - r - 2));
    if (std::abs(c.y() - y0) < band + 10 + r || (c - s.formations[0].leader.goal).norm() < r + 25)
      continue;
    bool ok = true;
    for (const Placed& p : placed) ok = ok && (c - p.c).norm() >= p.r + r + apart;
    if (!ok) continue;
    add(circle(c, r), c, r);
    ++n;
  }
  return s;
}

}  // namespace

Scene traps_scene(std::uint64_t seed) { return trap_field(seed, "traps", false); }

Scene pockets_scene(std::uint64_t seed) { return trap_field(seed, "pockets", true); }

}  // namespace formsim::registry
