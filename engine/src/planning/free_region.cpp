#include "formsim/planning/free_region.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

namespace {

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }

Vec2 to_world(const Pose& pose, const Vec2& local) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return pose.p + Vec2(c * local.x() - s * local.y(), s * local.x() + c * local.y());
}

void rect_corners(const FreeRegion& r, const Pose& pose, b2Vec2* out) {
  const Vec2 local[4] = {{r.xmax, r.ymax}, {r.xmin, r.ymax}, {r.xmin, r.ymin}, {r.xmax, r.ymin}};
  for (int i = 0; i < 4; ++i) out[i] = to_b2(to_world(pose, local[i]));
}

b2AABB aabb_of(const b2Vec2* pts, int n, float grow) {
  b2AABB box;
  box.lowerBound = box.upperBound = pts[0];
  for (int i = 1; i < n; ++i) {
    box.lowerBound = b2Min(box.lowerBound, pts[i]);
    box.upperBound = b2Max(box.upperBound, pts[i]);
  }
  box.lowerBound -= b2Vec2(grow, grow);
  box.upperBound += b2Vec2(grow, grow);
  return box;
}

bool shape_clear(const b2Shape& shape, const b2AABB& box, const ObstacleMemory& memory,
                 const ShapeFilter& filter) {
  const b2Transform id = b2Transform(b2Vec2(0, 0), b2Rot(0));
  bool clear = true;
  memory.for_each_shape_in(box, [&](const b2Fixture& f) {
    if (clear && filter.admits(&f) && b2TestOverlap(&shape, 0, f.GetShape(), 0, id, id))
      clear = false;
  });
  return clear;
}

// b2PolygonShape::Set's gift wrapping asserts on nearly collinear input (as a
// zero-length sweep gives). This builds the convex hull itself (monotone
// chain, collinear and near-duplicate points dropped) and fills the shape.
void set_hull(b2PolygonShape& shape, const b2Vec2* in, int n) {
  b2Vec2 pts[16];
  n = std::min(n, 16);
  std::copy(in, in + n, pts);
  std::sort(pts, pts + n, [](const b2Vec2& a, const b2Vec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  auto cross = [](const b2Vec2& o, const b2Vec2& a, const b2Vec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  b2Vec2 hull[32];
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower hull
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 1e-6f) --k;
    hull[k++] = pts[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper hull
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 1e-6f) --k;
    hull[k++] = pts[i];
  }
  int m = std::max(k - 1, 0);  // the last point repeats the first
  // Drop vertices closer than Box2D's linear slop to the previous one.
  int w = 0;
  for (int i = 0; i < m; ++i)
    if (w == 0 || b2DistanceSquared(hull[i], hull[w - 1]) > 4 * b2_linearSlop * b2_linearSlop)
      hull[w++] = hull[i];
  if (w > 1 && b2DistanceSquared(hull[w - 1], hull[0]) <= 4 * b2_linearSlop * b2_linearSlop) --w;
  if (w < 3 || w > b2_maxPolygonVertices) {
    // Degenerate (or, impossibly for two rectangles, too many): use the bounding box.
    b2Vec2 lo = pts[0], hi = pts[0];
    for (int i = 1; i < n; ++i) {
      lo = b2Min(lo, pts[i]);
      hi = b2Max(hi, pts[i]);
    }
    const b2Vec2 half = 0.5f * (hi - lo) + b2Vec2(b2_linearSlop, b2_linearSlop);
    shape.SetAsBox(half.x, half.y, 0.5f * (lo + hi), 0.0f);
    return;
  }
  shape.m_count = w;
  b2Vec2 c(0, 0);
  for (int i = 0; i < w; ++i) {
    shape.m_vertices[i] = hull[i];
    b2Vec2 edge = hull[(i + 1) % w] - hull[i];
    shape.m_normals[i] = b2Cross(edge, 1.0f);
    shape.m_normals[i].Normalize();
    c += hull[i];
  }
  shape.m_centroid = (1.0f / static_cast<float>(w)) * c;
}

// The region at a pose as a Box2D shape (polygon or disk) with its AABB.
struct PlacedRegion {
  b2PolygonShape poly;
  b2CircleShape disk;
  bool is_poly = true;
  b2AABB box;
  const b2Shape* shape() const { return is_poly ? static_cast<const b2Shape*>(&poly) : &disk; }
};

bool points_clear(const Vec2& leader, const Vec2& centre, const ObstacleMemory& memory,
                  double threshold) {
  const Vec2 ls_vec = centre - leader;
  const double l_s = ls_vec.norm();
  auto clear_of = [&](const std::vector<Vec2>& points) {
    for (const Vec2& pt : points) {
      const Vec2 lo_vec = pt - leader;
      const double l_o = lo_vec.norm();
      if (l_o - l_s > threshold) continue;  // cannot be within the threshold of the centre
      const double angle =
          l_o > 0 && l_s > 0 ? std::acos(std::clamp(lo_vec.dot(ls_vec) / (l_o * l_s), -1.0, 1.0)) : 0;
      if (eq7_distance(l_o, l_s, angle) < threshold) return false;
    }
    return true;
  };
  // The remembered points, and (issue 8) points along the moving bodies' predicted sweeps.
  return clear_of(memory.points()) && clear_of(memory.moving_points());
}

}  // namespace

bool ShapeFilter::admits(const b2Fixture* f) const {
  if (!list) return true;
  const bool listed = std::find(list->begin(), list->end(), f) != list->end();
  return only ? listed : !listed;
}

Vec2 FreeRegion::middle() const {
  return shape == Shape::Circle ? centre : Vec2(0.5 * (xmin + xmax), 0.5 * (ymin + ymax));
}

void FreeRegion::outline(const Pose& leader, std::vector<Vec2>& out) const {
  out.clear();
  if (shape == Shape::Rectangle) {
    const Vec2 local[4] = {{xmax, ymax}, {xmin, ymax}, {xmin, ymin}, {xmax, ymin}};
    for (const Vec2& l : local) out.push_back(to_world(leader, l));
    return;
  }
  constexpr int kSamples = 24;
  for (int i = 0; i < kSamples; ++i) {
    const double a = 2 * std::numbers::pi * i / kSamples;
    out.push_back(to_world(leader, centre + radius * Vec2(std::cos(a), std::sin(a))));
  }
}

void FreeRegion::append_flanks(const Pose& leader, std::vector<Vec2>& left,
                               std::vector<Vec2>& right) const {
  if (shape == Shape::Rectangle) {
    left.push_back(to_world(leader, {xmin, ymax}));
    left.push_back(to_world(leader, {xmax, ymax}));
    right.push_back(to_world(leader, {xmin, ymin}));
    right.push_back(to_world(leader, {xmax, ymin}));
  } else {
    left.push_back(to_world(leader, centre + Vec2(0, radius)));
    right.push_back(to_world(leader, centre - Vec2(0, radius)));
  }
}

FreeRegion make_free_region(const std::vector<Vec2>& slots, double grow, FreeRegion::Shape shape) {
  FreeRegion r;
  r.shape = shape;
  r.xmin = r.xmax = slots.front().x();
  r.ymin = r.ymax = slots.front().y();
  for (const Vec2& s : slots) {
    r.xmin = std::min(r.xmin, s.x());
    r.xmax = std::max(r.xmax, s.x());
    r.ymin = std::min(r.ymin, s.y());
    r.ymax = std::max(r.ymax, s.y());
  }
  r.centre = Vec2(0.5 * (r.xmin + r.xmax), 0.5 * (r.ymin + r.ymax));
  double reach = 0;
  for (const Vec2& s : slots) reach = std::max(reach, (s - r.centre).norm());
  r.radius = reach + grow;
  r.xmin -= grow;
  r.xmax += grow;
  r.ymin -= grow;
  r.ymax += grow;
  return r;
}

double eq7_distance(double l_o, double l_s, double theta_l2) {
  return std::sqrt(std::max(0.0, l_o * l_o + l_s * l_s - 2 * l_o * l_s * std::cos(theta_l2)));
}

bool sweep_clear(const FreeRegion& region, const Pose& a, const Pose& b,
                 const ObstacleMemory& memory, RegionTest test, double paper_threshold,
                 ShapeFilter filter) {
  if (test == RegionTest::Paper) {
    return points_clear(a.p, to_world(a, region.middle()), memory, paper_threshold) &&
           points_clear(b.p, to_world(b, region.middle()), memory, paper_threshold);
  }
  if (region.shape == FreeRegion::Shape::Rectangle) {
    // The convex hull of the two placements covers the sweep of a short move
    // (b2PolygonShape::Set computes the hull of the 8 corners).
    b2Vec2 pts[8];
    rect_corners(region, a, pts);
    rect_corners(region, b, pts + 4);
    b2PolygonShape hull;
    set_hull(hull, pts, 8);
    return shape_clear(hull, aabb_of(pts, 8, 0.1f), memory, filter);
  }
  // Circle: a capsule, as two disks and the box between them.
  const Vec2 ca = to_world(a, region.centre), cb = to_world(b, region.centre);
  const float r = static_cast<float>(region.radius);
  for (const Vec2& c : {ca, cb}) {
    b2CircleShape disk;
    disk.m_p = to_b2(c);
    disk.m_radius = r;
    b2AABB box;
    box.lowerBound = disk.m_p - b2Vec2(r, r);
    box.upperBound = disk.m_p + b2Vec2(r, r);
    if (!shape_clear(disk, box, memory, filter)) return false;
  }
  const Vec2 along = cb - ca;
  if (along.norm() < 0.05) return true;  // the two disks cover it; the box would be degenerate
  const Vec2 n = Vec2(-along.y(), along.x()).normalized() * region.radius;
  b2Vec2 pts[4] = {to_b2(ca + n), to_b2(cb + n), to_b2(cb - n), to_b2(ca - n)};
  b2PolygonShape box;
  set_hull(box, pts, 4);
  return shape_clear(box, aabb_of(pts, 4, 0.1f), memory, filter);
}

static PlacedRegion place(const FreeRegion& region, const Pose& pose, double grow) {
  PlacedRegion out;
  if (region.shape == FreeRegion::Shape::Rectangle) {
    b2Vec2 pts[4];
    rect_corners(region, pose, pts);
    set_hull(out.poly, pts, 4);
    out.box = aabb_of(pts, 4, static_cast<float>(grow));
  } else {
    out.disk.m_p = to_b2(to_world(pose, region.centre));
    out.disk.m_radius = static_cast<float>(region.radius);
    out.is_poly = false;
    const float reach = static_cast<float>(region.radius + grow);
    out.box.lowerBound = out.disk.m_p - b2Vec2(reach, reach);
    out.box.upperBound = out.disk.m_p + b2Vec2(reach, reach);
  }
  return out;
}

void overlapping_shapes(const FreeRegion& region, const Pose& pose, const ObstacleMemory& memory,
                        std::vector<const b2Fixture*>& out) {
  out.clear();
  const PlacedRegion placed = place(region, pose, 0.0);
  const b2Transform id = b2Transform(b2Vec2(0, 0), b2Rot(0));
  memory.for_each_shape_in(placed.box, [&](const b2Fixture& f) {
    if (b2TestOverlap(placed.shape(), 0, f.GetShape(), 0, id, id)) out.push_back(&f);
  });
}

double region_distance(const FreeRegion& region, const Pose& pose, const ObstacleMemory& memory,
                       double upto, Vec2& away) {
  away = Vec2(0, 0);
  const PlacedRegion placed = place(region, pose, upto);
  double best = upto;
  const b2Transform id = b2Transform(b2Vec2(0, 0), b2Rot(0));
  memory.for_each_shape_in(placed.box, [&](const b2Fixture& f) {
    b2DistanceInput in;
    in.proxyA.Set(placed.shape(), 0);
    in.proxyB.Set(f.GetShape(), 0);
    in.transformA = id;
    in.transformB = id;
    in.useRadii = true;
    b2SimplexCache cache;
    cache.count = 0;
    b2DistanceOutput out;
    b2Distance(&out, &cache, &in);
    if (out.distance < best) {
      best = out.distance;
      const Vec2 d(out.pointA.x - out.pointB.x, out.pointA.y - out.pointB.y);
      if (d.norm() > 1e-6) away = d.normalized();
    }
  });
  return best;
}

}  // namespace formsim
