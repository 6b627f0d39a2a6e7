// The `shapes`, `moving` and `mazes` families of generated scenes
// (generator.hpp): the open field with other formations, with patrols across
// the way, and walls across the whole field with one door each.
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

using namespace field;  // the shared builders: box, circle, Placed, round1

// One follower: its id, role, references and slot (leader frame, x forward).
struct Member {
  const char* id;
  Role role;
  std::vector<std::string> leaders;
  Vec2 slot;
};

struct Shape {
  const char* name;
  double spacing;
  std::vector<Member> followers;
};

// The shipped formations (scenes/formation-*.yaml), and a wedge whose rear
// rank follows the front rank by SBC.
const std::vector<Shape>& shapes() {
  static const std::vector<Shape> all = {
      {"triangle",
       20,
       {{"A2", Role::Sbc, {"A1"}, {-17.32, 10}}, {"A3", Role::Ssc, {"A1", "A2"}, {-17.32, -10}}}},
      {"column",
       12,
       {{"A2", Role::Sbc, {"A1"}, {-12, 0}},
        {"A3", Role::Sbc, {"A2"}, {-24, 0}},
        {"A4", Role::Sbc, {"A3"}, {-36, 0}}}},
      {"line-abreast",
       15,
       {{"A2", Role::Sbc, {"A1"}, {0, 15}}, {"A3", Role::Sbc, {"A1"}, {0, -15}}}},
      {"diamond",
       20,
       {{"A2", Role::Sbc, {"A1"}, {-17.32, 10}},
        {"A3", Role::Ssc, {"A1", "A2"}, {-17.32, -10}},
        {"A4", Role::Ssc, {"A2", "A3"}, {-34.64, 0}}}},
      {"wedge-ssc",
       15,
       {{"A2", Role::Sbc, {"A1"}, {-12.99, 7.5}},
        {"A3", Role::Ssc, {"A1", "A2"}, {-12.99, -7.5}},
        {"A4", Role::Ssc, {"A2", "A3"}, {-25.98, 15}},
        {"A5", Role::Ssc, {"A3", "A2"}, {-25.98, -15}}}},
      {"wedge-sbc",
       15,
       {{"A2", Role::Sbc, {"A1"}, {-12.99, 7.5}},
        {"A3", Role::Ssc, {"A1", "A2"}, {-12.99, -7.5}},
        {"A4", Role::Sbc, {"A2"}, {-25.98, 15}},
        {"A5", Role::Sbc, {"A3"}, {-25.98, -15}}}},
  };
  return all;
}

}  // namespace

Scene shapes_scene(std::uint64_t seed) {
  // The open field of the same seed, with the formation seed % 6 of
  // shapes() heading +x, its rearmost agent 5 from the field's west edge.
  Scene s = generated_scene(seed);
  const Shape& shape = shapes()[seed % shapes().size()];
  s.name = "shapes-" + std::to_string(seed);
  s.formations[0].formation.spacing = shape.spacing;
  double depth = 0;
  for (const Member& m : shape.followers) depth = std::max(depth, -m.slot.x());
  const double x0 = round1(5 + depth), y0 = s.formations[0].agents[0].y;
  s.formations[0].agents.resize(1);
  s.formations[0].agents[0].x = x0;
  for (const Member& m : shape.followers)
    s.formations[0].agents.push_back({m.id, m.role, m.leaders, round1(x0 + m.slot.x()),
                                      round1(y0 + m.slot.y()), 0, std::nullopt});
  return s;
}

Scene moving_scene(std::uint64_t seed) {
  // One to three patrols across the straight way, back and forth between
  // points 50 to 80 either side of it at 2 to 4 units/s, and posts scattered
  // as in the open field, clear of the patrols' lines.
  Rng rng(seed * 0xA0761D6478BD642Full + 3);
  auto u = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  const double width = round1(u(280, 400)), height = round1(u(200, 260));
  Scene s = field::triangle_field("moving", seed, 180, width, height);
  const double y0 = s.formations[0].agents[0].y;
  s.formations[0].leader.goal = Vec2(round1(width - 20), round1(y0 + u(-30, 30)));
  const FormationSpec& f = s.formations[0].formation;
  const double gap = f.spacing + 2 * (f.agent_radius + f.epsilon) + 30;
  std::vector<Placed> placed;
  std::vector<double> lanes;  // the patrols' x
  const int patrols = static_cast<int>(u(1, 4));
  for (int k = 0; k < patrols; ++k) {
    const double x = round1(90 + (width - 170) * (k + 0.5) / patrols + u(-10, 10));
    const double r = u(4, 7), reach = u(50, 80);
    const double top = std::min(y0 + reach, height - r - 3), bottom = std::max(y0 - reach, r + 3);
    const bool down = u(0, 1) < 0.5;
    Obstacle o = circle({x, down ? top : bottom}, r);
    ObstacleMotion m;
    m.kind = ObstacleMotion::Kind::Waypoints;
    m.waypoints = {o.center, Vec2(o.center.x(), round1(down ? bottom : top))};
    m.speed = round1(u(2, 4));
    m.loop = true;
    o.motion = m;
    s.obstacles.push_back(o);
    lanes.push_back(x);
    placed.push_back({o.center, r});
  }
  const int wanted = static_cast<int>(u(4, 14));
  for (int tries = 0, n = 0; tries < 20000 && n < wanted; ++tries) {
    const double r = u(3, 7);
    const Vec2 c(u(60, width - 40), u(r + 2, height - r - 2));
    if ((c - s.formations[0].leader.goal).norm() < r + 25) continue;
    bool ok = true;
    for (const double x : lanes) ok = ok && std::abs(c.x() - x) >= r + 7 + gap;
    for (const Placed& p : placed) ok = ok && (c - p.c).norm() >= p.r + r + gap;
    if (!ok) continue;
    s.obstacles.push_back(circle(c, r));
    placed.push_back({c, r + 0.2});
    ++n;
  }
  return s;
}

Scene mazes_scene(std::uint64_t seed) {
  // Two or three walls across the whole field, 4 thick, each with one door
  // 8 to 20 wider than the formation's free region; consecutive doors lie
  // on opposite halves, so the way zig-zags.
  Rng rng(seed * 0xE7037ED1A0B428DBull + 5);
  auto u = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  const double width = round1(u(320, 420)), height = round1(u(200, 260));
  Scene s = field::triangle_field("mazes", seed, 240, width, height);
  const FormationSpec& f = s.formations[0].formation;
  const double needs = f.spacing + 2 * (f.agent_radius + f.epsilon);
  const int walls = static_cast<int>(u(2, 4));
  bool upper = u(0, 1) < 0.5;
  for (int k = 0; k < walls; ++k) {
    const double x = round1(90 + (width - 160) * (k + 0.5) / walls);
    const double door = u(needs + 8, needs + 20);
    const double centre =
        upper ? u(0.6 * height, height - 0.5 * door - 15) : u(0.5 * door + 15, 0.4 * height);
    const double lo = centre - 0.5 * door, hi = centre + 0.5 * door;
    s.obstacles.push_back(box({x, 0.5 * lo}, {4, lo}));
    s.obstacles.push_back(box({x, 0.5 * (hi + height)}, {4, height - hi}));
    upper = !upper;
  }
  s.formations[0].leader.goal = Vec2(round1(width - 20), round1(u(0.3 * height, 0.7 * height)));
  return s;
}

const std::vector<Family>& families() {
  static const std::vector<Family> all = {
      {"open", "posts scattered wider apart than the formation", generated_scene},
      {"traps",
       "gates, pockets and walls with doors across the way that the leader fits and the formation "
       "does not",
       traps_scene},
      {"pockets", "U-shaped pockets open toward the start across the way", pockets_scene},
      {"mazes", "walls across the whole field, each with one door the formation fits, zig-zagging",
       mazes_scene},
      {"shapes",
       "the open field with a triangle, column, line abreast, diamond or wedge (SSC or SBC rear "
       "rank)",
       shapes_scene},
      {"moving", "patrols crossing the way back and forth, and scattered posts", moving_scene},
  };
  return all;
}

}  // namespace formsim::registry
