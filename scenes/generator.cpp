#include "formsim/generator.hpp"

#include "field.hpp"

#include "formsim/registry.hpp"
#include "formsim/scene/slots.hpp"
#include "formsim/sim/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace formsim::registry {

using field::Placed;
using field::round1;

Scene generated_scene(std::uint64_t seed) {
  Rng rng(seed * 0x9E3779B97F4A7C15ull + 1);
  auto u = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  const double width = round1(u(260, 400)), height = round1(u(180, 260));
  Scene s = field::triangle_field("generated", seed, 180, width, height);
  s.formations[0].leader.goal = Vec2(round1(width - 20), round1(u(0.3 * height, 0.7 * height)));

  const FormationSpec& f = s.formations[0].formation;
  // Wider than the free region (d + 2 (r + eps)) by room to turn in: the
  // formation turns no tighter than 1.5 d, so a gap just its width is a puzzle.
  const double gap = f.spacing + 2 * (f.agent_radius + f.epsilon) + 30;
  const int wanted = static_cast<int>(u(8, 26));
  std::vector<Placed> placed;
  for (int tries = 0; tries < 20000 && static_cast<int>(placed.size()) < wanted; ++tries) {
    const double r = u(3, 8);
    const Vec2 c(u(60, width - 40), u(r + 2, height - r - 2));
    if ((c - s.formations[0].leader.goal).norm() < r + 25) continue;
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
  return s;
}

namespace {

// SplitMix64: a tiny portable generator for the scaling scenes' scatter.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : x_(seed) {}
  double uniform(double lo, double hi) {
    std::uint64_t z = (x_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
  }

 private:
  std::uint64_t x_;
};

}  // namespace

Scene scaling_scene(int agents, int obstacles, std::uint64_t seed) {
  agents = std::max(agents, 1);
  obstacles = std::max(obstacles, 0);
  Scene s = paper_triangle_base();
  s.name = "scaling-";
  s.name.append(std::to_string(agents)).append("x").append(std::to_string(obstacles));
  s.time.seed = seed;
  s.time.duration = 1000;
  const double width = 3000, height = 1200;
  s.bounds = Bounds{0, 0, width, height};
  const FormationSpec& f = s.formations[0].formation;
  const double d = f.spacing;
  const double rank = std::sqrt(3.0) / 2 * d;

  // Followers in a grid behind the leader: `lanes` lanes d apart, filled
  // rank by rank from the middle lane outwards.
  const int followers = agents - 1;
  const int lanes =
      followers > 0 ? std::max(2, static_cast<int>(std::ceil(std::sqrt(followers)))) : 0;
  const int ranks = lanes > 0 ? (followers + lanes - 1) / lanes : 0;
  std::vector<int> order(static_cast<std::size_t>(lanes));  // lane indices, middle first
  for (int l = 0; l < lanes; ++l) order[static_cast<std::size_t>(l)] = l;
  auto lane_y = [&](int l) { return (l - 0.5 * (lanes - 1)) * d; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double ya = lane_y(a), yb = lane_y(b);
    if (std::abs(ya) != std::abs(yb)) return std::abs(ya) < std::abs(yb);
    return ya > yb;
  });

  const double x0 = 20 + ranks * rank, y0 = height / 2;
  s.formations[0].agents.clear();
  s.formations[0].agents.push_back({"A1", Role::Leader, {}, x0, y0, 0, std::nullopt});
  // id of the agent at (rank, lane); rank 0 is the leader's for every lane.
  std::vector<std::vector<std::string>> id(
      static_cast<std::size_t>(ranks + 1),
      std::vector<std::string>(static_cast<std::size_t>(lanes)));
  int next = 2;
  for (int c = 1; c <= ranks && next <= agents; ++c) {
    for (int k = 0; k < lanes && next <= agents; ++k, ++next) {
      const int l = order[static_cast<std::size_t>(k)];
      std::string name = "A";
      name.append(std::to_string(next));
      id[static_cast<std::size_t>(c)][static_cast<std::size_t>(l)] = name;
      const std::string front =
          c == 1 ? std::string("A1")
                 : id[static_cast<std::size_t>(c - 1)][static_cast<std::size_t>(l)];
      // The neighbour lane nearer the middle, when it is filled already.
      const double y = lane_y(l);
      const int side_lane = y > 0 ? l - 1 : y < 0 ? l + 1 : -1;
      std::string side;
      if (side_lane >= 0 && side_lane < lanes)
        side = id[static_cast<std::size_t>(c)][static_cast<std::size_t>(side_lane)];
      AgentSpec a{name, Role::Sbc, {front}, x0 - c * rank, y0 + y, 0, std::nullopt};
      // Slots in the leader's frame (every agent starts heading 0). Far out
      // in rank 1 the leader and the side neighbour are nearly collinear
      // with the follower, where eq. (3) is singular: SBC on the front then.
      const Vec2 self_slot(-c * rank, y);
      const Vec2 front_slot = c == 1 ? Vec2(0, 0) : Vec2(-(c - 1) * rank, y);
      const Vec2 side_slot(-c * rank, side_lane >= 0 ? lane_y(side_lane) : 0.0);
      if (!side.empty() &&
          std::abs(ssc_conditioning(front_slot, side_slot, self_slot, f.offset)) >= 2 * kSscGuard) {
        a.role = Role::Ssc;
        a.leaders = {front, side};
      }
      s.formations[0].agents.push_back(a);
    }
  }
  s.formations[0].leader.goal = Vec2(width - 200, y0);

  // A clear corridor along the route, the formation's width plus a margin;
  // obstacles everywhere else.
  const double half = (lanes > 0 ? 0.5 * (lanes - 1) * d : 0.0) + f.agent_radius + f.epsilon + 10;
  SplitMix u(seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(obstacles) * 7919u +
             static_cast<std::uint64_t>(agents));
  s.obstacles.reserve(static_cast<std::size_t>(obstacles));
  while (static_cast<int>(s.obstacles.size()) < obstacles) {
    const double r = round1(u.uniform(0.5, 1.5));
    const Vec2 c(round1(u.uniform(r + 1, width - r - 1)), round1(u.uniform(r + 1, height - r - 1)));
    if (std::abs(c.y() - y0) < half + r) continue;
    Obstacle o;
    o.kind = Obstacle::Kind::Circle;
    o.center = c;
    o.radius = r;
    s.obstacles.push_back(o);
  }
  return s;
}

}  // namespace formsim::registry
