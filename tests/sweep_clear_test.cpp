// The free region's tests against the leader's memory (planning/free_region.hpp)
// decide with exact double-precision geometry and leave only near-touching
// cases to Box2D. Here every verdict is checked against Box2D alone: the
// sweep as b2PolygonShape::Set of the corners and b2TestOverlap, on random
// circles, boxes and polygons.
#include "box2d_reference.hpp"
#include "formsim/planning/free_region.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sim/rng.hpp"

#include <box2d/box2d.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace formsim {
namespace {

const b2Transform kId(b2Vec2(0, 0), b2Rot(0));

// A field of random obstacles in [0, kSide]^2, all recorded in a memory.
constexpr double kSide = 200;
struct Field {
  std::vector<std::unique_ptr<b2Shape>> shapes;
  std::unique_ptr<ObstacleMemory> memory;

  explicit Field(Rng& rng, int n) {
    for (int i = 0; i < n; ++i) {
      const b2Vec2 c(static_cast<float>(rng.uniform(0, kSide)),
                     static_cast<float>(rng.uniform(0, kSide)));
      const double kind = rng.uniform();
      if (kind < 0.35) {
        auto s = std::make_unique<b2CircleShape>();
        s->m_p = c;
        s->m_radius = static_cast<float>(rng.uniform(0.5, 4));
        shapes.push_back(std::move(s));
      } else if (kind < 0.7) {
        auto s = std::make_unique<b2PolygonShape>();
        s->SetAsBox(static_cast<float>(rng.uniform(0.3, 5)),
                    static_cast<float>(rng.uniform(0.3, 5)), c,
                    static_cast<float>(rng.uniform(0, std::numbers::pi)));
        shapes.push_back(std::move(s));
      } else {
        b2Vec2 v[3];
        for (b2Vec2& q : v)
          q = c + b2Vec2(static_cast<float>(rng.uniform(-4, 4)),
                         static_cast<float>(rng.uniform(-4, 4)));
        // Box2D's Set needs a proper triangle (2.4.1 substitutes a box otherwise).
        if (std::abs(b2Cross(v[1] - v[0], v[2] - v[0])) < 1.0f) continue;
        auto s = std::make_unique<b2PolygonShape>();
        s->Set(v, 3);
        shapes.push_back(std::move(s));
      }
    }
    memory = std::make_unique<ObstacleMemory>(static_cast<int>(shapes.size()), 0);
    for (std::size_t i = 0; i < shapes.size(); ++i)
      memory->record_hit(false, static_cast<int>(i), *shapes[i], Vec2(0, 0));
  }
};

Vec2 to_world(const Pose& pose, const Vec2& l) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return pose.p + Vec2(c * l.x() - s * l.y(), s * l.x() + c * l.y());
}

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }

// The reference: the region's sweep as Box2D shapes, and its verdict against
// every shape; `margin` is how near touching the nearest call was: the
// smallest |core distance - skins| (shapes whose cores overlap are blocked
// beyond doubt).
struct Reference {
  bool clear = true;
  double margin = 1e9;
  void test(const b2Shape& region, const std::vector<std::unique_ptr<b2Shape>>& shapes) {
    for (const auto& s : shapes) {
      const double core = test::box2d_distance(region, *s, false);
      if (core > 0) margin = std::min(margin, std::abs(core - region.m_radius - s->m_radius));
      if (b2TestOverlap(&region, 0, s.get(), 0, kId, kId)) clear = false;
    }
  }
};

Pose random_pose(Rng& rng) {
  return {Vec2(rng.uniform(-5, kSide + 5), rng.uniform(-5, kSide + 5)), rng.uniform(-3.2, 3.2)};
}

// A short move as the planner makes one: up to 6 along, up to 0.2 rad of turn.
Pose moved(Rng& rng, const Pose& a) {
  const double turn = rng.uniform(-0.2, 0.2), len = rng.uniform(0, 6);
  return {a.p + len * heading(a.theta + turn / 2), a.theta + turn};
}

// The paper triangle's slots for d = 20, as the planner builds its region.
FreeRegion paper_region(FreeRegion::Shape shape, double grow) {
  const double h = std::sqrt(3.0) / 2 * 20;
  return make_free_region({Vec2(0, 0), Vec2(-h, 10), Vec2(-h, -10)}, grow, shape);
}

TEST(SweepClear, RectangleSweepAgreesWithBox2D) {
  Rng rng(2);  // seeded: every run tests the same shapes
  Field field(rng, 40);
  for (double grow : {4.8, 1.9}) {
    const FreeRegion region = paper_region(FreeRegion::Shape::Rectangle, grow);
    int checked = 0, blocked = 0;
    for (int t = 0; t < 2000; ++t) {
      const Pose a = random_pose(rng), b = moved(rng, a);
      b2Vec2 pts[8];
      int k = 0;
      for (const Pose& p : {a, b})
        for (const Vec2& l : {Vec2(region.xmax, region.ymax), Vec2(region.xmin, region.ymax),
                              Vec2(region.xmin, region.ymin), Vec2(region.xmax, region.ymin)})
          pts[k++] = to_b2(to_world(p, l));
      b2PolygonShape hull;  // the rectangles are never thin: a proper hull
      hull.Set(pts, 8);
      Reference ref;
      ref.test(hull, field.shapes);
      if (ref.margin < 0.05) continue;  // near touching: either verdict is Box2D's own
      ++checked;
      blocked += ref.clear ? 0 : 1;
      EXPECT_EQ(sweep_clear(region, a, b, *field.memory), ref.clear)
          << "case " << t << " grow " << grow;
    }
    EXPECT_GT(checked, 1000);
    EXPECT_GT(blocked, checked / 5);
    EXPECT_LT(blocked, checked - checked / 5);
  }
}

// A witness (the shape that blocked a sweep like this before) is tested
// first and changes no verdict, whatever it names: a shape that blocks, one
// that does not, or none at all; after a blocked sweep it names a shape that
// blocks that sweep alone, and a sweep left out of a filter is not blamed.
TEST(SweepClear, AWitnessChangesNoVerdict) {
  Rng rng(3);
  Field field(rng, 40);
  const FreeRegion region = paper_region(FreeRegion::Shape::Rectangle, 4.8);
  int witness = -1, blocked = 0, named = 0;
  for (int t = 0; t < 3000; ++t) {
    const Pose a = random_pose(rng), b = moved(rng, a);
    const bool clear = sweep_clear(region, a, b, *field.memory);
    // Now and then a name that is no shape: a stale index, or a sweep's.
    constexpr int kNoSweep = (1 << 30) + 5;  // a sweep's index, and there are none
    static_assert(ObstacleMemory::is_sweep(kNoSweep));
    if (t % 7 == 3) witness = t % 2 ? 100000 : kNoSweep;
    const int before = witness;
    EXPECT_EQ(sweep_clear(region, a, b, *field.memory, {}, &witness), clear) << "case " << t;
    if (clear) {
      EXPECT_EQ(witness, before) << "case " << t;
      continue;
    }
    ++blocked;
    const KnownShape* k = field.memory->shape_if(witness);
    ASSERT_NE(k, nullptr) << "case " << t;
    const std::vector<const b2Fixture*> alone = {k->fixture};
    EXPECT_FALSE(sweep_clear(region, a, b, *field.memory, {&alone, true, nullptr})) << "case " << t;
    int left_out = witness;
    named += left_out != before;
    EXPECT_EQ(sweep_clear(region, a, b, *field.memory, {&alone, false, nullptr}, &left_out),
              sweep_clear(region, a, b, *field.memory, {&alone, false, nullptr}))
        << "case " << t;
  }
  EXPECT_GT(blocked, 500);
  EXPECT_GT(named, 100);  // the witness was taken up from the sweeps
}

TEST(SweepClear, CircleSweepAgreesWithBox2D) {
  Rng rng(2);  // seeded: every run tests the same shapes
  Field field(rng, 40);
  const FreeRegion region = paper_region(FreeRegion::Shape::Circle, 4.8);
  int checked = 0;
  for (int t = 0; t < 2000; ++t) {
    const Pose a = random_pose(rng), b = moved(rng, a);
    // A capsule: the two disks and the box between them.
    const Vec2 ca = to_world(a, region.centre), cb = to_world(b, region.centre);
    Reference ref;
    for (const Vec2& c : {ca, cb}) {
      b2CircleShape disk;
      disk.m_p = to_b2(c);
      disk.m_radius = static_cast<float>(region.radius);
      ref.test(disk, field.shapes);
    }
    if ((cb - ca).norm() >= 0.05) {
      const Vec2 n = Vec2(ca.y() - cb.y(), cb.x() - ca.x()).normalized() * region.radius;
      const b2Vec2 pts[4] = {to_b2(ca + n), to_b2(cb + n), to_b2(cb - n), to_b2(ca - n)};
      b2PolygonShape box;
      box.Set(pts, 4);
      ref.test(box, field.shapes);
    }
    if (ref.margin < 0.05) continue;
    ++checked;
    EXPECT_EQ(sweep_clear(region, a, b, *field.memory), ref.clear) << "case " << t;
  }
  EXPECT_GT(checked, 1000);
}

TEST(SweepClear, OverlappingShapesAndDistanceAgreeWithBox2D) {
  Rng rng(2);  // seeded: every run tests the same shapes
  Field field(rng, 40);
  const FreeRegion region = paper_region(FreeRegion::Shape::Rectangle, 4.8);
  std::vector<const b2Fixture*> found;
  for (int t = 0; t < 1000; ++t) {
    const Pose pose = random_pose(rng);
    b2Vec2 pts[4];
    int k = 0;
    for (const Vec2& l : {Vec2(region.xmax, region.ymax), Vec2(region.xmin, region.ymax),
                          Vec2(region.xmin, region.ymin), Vec2(region.xmax, region.ymin)})
      pts[k++] = to_b2(to_world(pose, l));
    b2PolygonShape placed;
    placed.Set(pts, 4);
    Reference ref;
    ref.test(placed, field.shapes);
    if (ref.margin < 0.05) continue;
    // The same number of shapes met (the memory holds copies of them).
    int meets = 0;
    double nearest = 3.0;
    for (const auto& s : field.shapes) {
      meets += b2TestOverlap(&placed, 0, s.get(), 0, kId, kId) ? 1 : 0;
      nearest = std::min(nearest, test::box2d_distance(placed, *s, true));
    }
    overlapping_shapes(region, pose, *field.memory, found);
    EXPECT_EQ(static_cast<int>(found.size()), meets) << "case " << t;
    Vec2 away;
    EXPECT_NEAR(region_distance(region, pose, *field.memory, 3.0, away), nearest, 1e-3)
        << "case " << t;
  }
}

// A skinned polygon (the point map's tiles have a skin of 0.25) whose corner
// faces the region's corner across the diagonal: along the faces' normals the
// two look nearer than they are, and their skins need not meet.
TEST(SweepClear, ACornerFacingACornerAgreesWithBox2D) {
  const FreeRegion region = paper_region(FreeRegion::Shape::Rectangle, 4.8);
  const Pose from{Vec2(-0.5, 0), 0}, to{Vec2(0, 0), 0};
  b2Vec2 pts[4];
  int k = 0;
  for (const Vec2& l : {Vec2(region.xmax, region.ymax), Vec2(region.xmin, region.ymax),
                        Vec2(region.xmin, region.ymin), Vec2(region.xmax, region.ymin)})
    pts[k++] = to_b2(to_world(to, l));
  b2PolygonShape placed;  // the sweep's front end, where the box comes nearest
  placed.Set(pts, 4);
  for (float skin : {0.25f, 0.6f}) {
    int checked = 0, clear = 0;
    for (double gap = 0; gap < 1.0; gap += 0.005) {
      const Vec2 corner(region.xmax, region.ymax);
      b2PolygonShape box;  // axis-aligned: its corner points back at the region's
      box.SetAsBox(1, 1, to_b2(corner + Vec2(gap, gap) / std::sqrt(2.0) + Vec2(1, 1)), 0);
      box.m_radius = skin;
      const double core = test::box2d_distance(placed, box, false);
      if (std::abs(core - placed.m_radius - skin) < 0.05) continue;
      ObstacleMemory memory(1, 0);
      memory.record_hit(false, 0, box, Vec2(0, 0));
      const bool ref = !b2TestOverlap(&placed, 0, &box, 0, kId, kId);
      ++checked;
      clear += ref ? 1 : 0;
      EXPECT_EQ(sweep_clear(region, from, to, memory), ref) << "skin " << skin << " gap " << gap;
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(clear, 50);
  }
}

}  // namespace
}  // namespace formsim
