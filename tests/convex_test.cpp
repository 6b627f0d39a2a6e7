// The planner's double-precision convex tests (planning/convex.hpp) against
// Box2D's own b2Distance and b2TestOverlap, on random convex polygons.
#include "formsim/planning/convex.hpp"
#include "box2d_reference.hpp"
#include "formsim/sim/rng.hpp"

#include <box2d/box2d.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace formsim {
namespace {

// A random convex polygon near `centre`: the hull of 3 to 8 points in a
// disk (as floats, so Box2D sees the very same vertices).
convex::Polygon random_polygon(Rng& rng, const Vec2& centre, double size) {
  Vec2 pts[convex::kMaxVertices];
  const int n = 3 + static_cast<int>(rng.uniform() * 6);
  for (int i = 0; i < n; ++i) {
    const double a = rng.uniform(0, 2 * std::numbers::pi), r = size * std::sqrt(rng.uniform());
    pts[i] = Vec2(static_cast<float>(centre.x() + r * std::cos(a)),
                  static_cast<float>(centre.y() + r * std::sin(a)));
  }
  convex::Polygon p;
  convex::make_hull(pts, n, 1e-3, p);
  return p;
}

b2PolygonShape to_box2d(const convex::Polygon& p) {
  b2Vec2 v[convex::kMaxVertices];
  for (int i = 0; i < p.count; ++i)
    v[i].Set(static_cast<float>(p.v[i].x()), static_cast<float>(p.v[i].y()));
  b2PolygonShape s;
  s.Set(v, p.count);
  return s;
}

bool usable(const convex::Polygon& p) {
  // Box2D's Set welds vertices closer than half its linear slop; keep to
  // polygons it builds unchanged, so both sides test the same shape.
  if (p.count < 3) return false;
  for (int i = 0; i < p.count; ++i)
    if ((p.v[i] - p.v[(i + 1) % p.count]).norm() < 0.05) return false;
  return true;
}

TEST(Convex, HullContainsItsPointsCounterClockwise) {
  Rng rng(1);  // seeded: every run tests the same shapes
  for (int t = 0; t < 500; ++t) {
    Vec2 pts[convex::kMaxVertices];
    for (Vec2& q : pts) q = Vec2(rng.uniform(-5, 5), rng.uniform(-5, 5));
    convex::Polygon p;
    convex::make_hull(pts, convex::kMaxVertices, 1e-3, p);
    ASSERT_GE(p.count, 3);
    for (const Vec2& q : pts) EXPECT_LE(convex::signed_distance(p, q), 1e-9);
    for (int i = 0; i < p.count; ++i) {
      const Vec2 e1 = p.v[(i + 1) % p.count] - p.v[i];
      const Vec2 e2 = p.v[(i + 2) % p.count] - p.v[(i + 1) % p.count];
      EXPECT_GT(e1.x() * e2.y() - e1.y() * e2.x(), 0) << "not strictly convex, counter-clockwise";
      EXPECT_NEAR(p.n[i].norm(), 1.0, 1e-12);
      EXPECT_NEAR(p.n[i].dot(e1), 0.0, 1e-9);
    }
  }
}

TEST(Convex, DegenerateInputGivesAnEmptyPolygon) {
  const Vec2 line[4] = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  convex::Polygon p;
  convex::make_hull(line, 4, 1e-3, p);
  EXPECT_EQ(p.count, 0);
  const Vec2 blob[3] = {{0, 0}, {1e-4, 0}, {0, 1e-4}};
  convex::make_hull(blob, 3, 1e-3, p);
  EXPECT_EQ(p.count, 0);
}

TEST(Convex, PolygonDistanceMatchesBox2D) {
  Rng rng(1);  // seeded: every run tests the same shapes
  int apart = 0, overlapping = 0;
  for (int t = 0; t < 3000; ++t) {
    const convex::Polygon a = random_polygon(rng, Vec2(100, 100), rng.uniform(0.5, 8));
    const convex::Polygon b = random_polygon(
        rng, Vec2(100 + rng.uniform(-12, 12), 100 + rng.uniform(-12, 12)), rng.uniform(0.5, 8));
    if (!usable(a) || !usable(b)) continue;
    const b2PolygonShape sa = to_box2d(a), sb = to_box2d(b);
    const double exact = convex::signed_distance(a, b, std::numeric_limits<double>::infinity());
    const double ref = test::box2d_distance(sa, sb, false);
    // Box2D's GJK runs in float: a few ulps of coordinates near 100.
    if (exact > 0) {
      ++apart;
      EXPECT_NEAR(exact, ref, 1e-3) << "case " << t;
    } else {
      ++overlapping;
      EXPECT_LE(ref, 1e-3) << "case " << t;
    }
    // The separating-axis shortcut is a lower bound of the distance.
    const double bound = convex::signed_distance(a, b, 0.5);
    if (exact > 0.5) {
      EXPECT_GT(bound, 0.5);
      EXPECT_LE(bound, exact + 1e-12);
    } else {
      EXPECT_EQ(bound, exact);
    }
    // And b2TestOverlap, with both polygons' skins, agrees away from touching.
    const b2Transform id(b2Vec2(0, 0), b2Rot(0));
    const double skins = 2 * b2_polygonRadius;
    if (std::abs(exact - skins) > 1e-3) {
      EXPECT_EQ(b2TestOverlap(&sa, 0, &sb, 0, id, id), exact < skins) << "case " << t;
    }
  }
  // The random set covers both outcomes well.
  EXPECT_GT(apart, 1000);
  EXPECT_GT(overlapping, 300);
}

TEST(Convex, PointDistanceMatchesBox2D) {
  Rng rng(1);  // seeded: every run tests the same shapes
  for (int t = 0; t < 3000; ++t) {
    const convex::Polygon a = random_polygon(rng, Vec2(50, -20), rng.uniform(0.5, 8));
    if (!usable(a)) continue;
    const Vec2 q(static_cast<float>(50 + rng.uniform(-10, 10)),
                 static_cast<float>(-20 + rng.uniform(-10, 10)));
    b2CircleShape point;
    point.m_p.Set(static_cast<float>(q.x()), static_cast<float>(q.y()));
    point.m_radius = 0;
    const double exact = convex::signed_distance(a, q);
    const double ref = test::box2d_distance(to_box2d(a), point, false);
    if (exact > 0) {
      EXPECT_NEAR(exact, ref, 1e-3) << "case " << t;
    } else {
      EXPECT_LE(ref, 1e-3) << "case " << t;
      // Inside, minus the depth: the distance to the nearest edge.
      double depth = std::numeric_limits<double>::infinity();
      for (int i = 0; i < a.count; ++i) depth = std::min(depth, -a.n[i].dot(q - a.v[i]));
      EXPECT_NEAR(exact, -depth, 1e-12);
    }
  }
}

TEST(Convex, BoxGapIsALowerBound) {
  Rng rng(1);  // seeded: every run tests the same shapes
  for (int t = 0; t < 1000; ++t) {
    const convex::Polygon a = random_polygon(rng, Vec2(0, 0), rng.uniform(0.5, 5));
    const convex::Polygon b =
        random_polygon(rng, Vec2(rng.uniform(-10, 10), rng.uniform(-10, 10)), 3);
    if (a.count == 0 || b.count == 0) continue;
    const double exact = convex::signed_distance(a, b, std::numeric_limits<double>::infinity());
    EXPECT_LE(convex::box_gap(a.lo, a.hi, b.lo, b.hi), std::max(exact, 0.0) + 1e-12);
  }
}

}  // namespace
}  // namespace formsim
