#include "region_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formsim::region_overlap {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Verdict verdict_of(double gap) {
  return gap > kBand ? Verdict::Clear : gap < -kBand ? Verdict::Overlap : Verdict::Unsure;
}

}  // namespace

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

Verdict classify(const convex::Polygon& region, const convex::Shape& s) {
  if (s.kind == convex::Shape::Kind::Other || region.count == 0) return Verdict::Unsure;
  const double skins = kSkin + s.skin;
  const double d = s.kind == convex::Shape::Kind::Circle
                       ? convex::signed_distance(region, s.centre)
                       : convex::signed_distance(region, s.poly, skins + kBand);
  return verdict_of(d - skins);
}

Verdict classify(const Vec2& centre, double radius, const convex::Shape& s) {
  if (s.kind == convex::Shape::Kind::Other) return Verdict::Unsure;
  const double d = s.kind == convex::Shape::Kind::Circle ? (centre - s.centre).norm()
                                                         : convex::signed_distance(s.poly, centre);
  return verdict_of(d - radius - s.skin);
}

void hull_of(const b2Vec2* pts, int n, convex::Polygon& out) {
  Vec2 d[convex::kMaxVertices];
  n = std::min(n, convex::kMaxVertices);
  for (int i = 0; i < n; ++i) d[i] = to_vec(pts[i]);
  convex::make_hull(d, n, kWeld, out);
}

bool box2d_overlap(const b2Shape& region, const b2Fixture& f) {
  // Memory shapes sit on a body at the origin: both in world coordinates.
  const b2Transform id(b2Vec2(0, 0), b2Rot(0));
  return b2TestOverlap(&region, 0, f.GetShape(), 0, id, id);
}

void RectSweep::prepare() {
  prepared_ = true;
  x0_ = region_.xmin;
  x1_ = region_.xmax;
  y0_ = region_.ymin;
  y1_ = region_.ymax;
  r_[0] = {a_.p, Vec2(a_.c, a_.s), Vec2(-a_.s, a_.c)};
  r_[1] = {b_.p, Vec2(b_.c, b_.s), Vec2(-b_.s, b_.c)};
  axis_[0] = r_[0].e1;
  axis_[1] = r_[0].e2;
  axis_[2] = r_[1].e1;
  axis_[3] = r_[1].e2;
}

void RectSweep::make_extents() {
  extents_made_ = true;
  // The corners' extent along each axis, from the placements: a corner is
  // p + x e1 + y e2 with x in {x0, x1}, y in {y0, y1}. This reads the exact
  // corners, not their float roundings in pts_; kBand covers the difference.
  for (int k = 0; k < 4; ++k) {
    lo_[k] = kInf;
    hi_[k] = -kInf;
    for (const Rect& r : r_) {
      const double t = axis_[k].dot(r.p), k1 = axis_[k].dot(r.e1), k2 = axis_[k].dot(r.e2);
      lo_[k] = std::min(lo_[k], t + std::min(x0_ * k1, x1_ * k1) + std::min(y0_ * k2, y1_ * k2));
      hi_[k] = std::max(hi_[k], t + std::max(x0_ * k1, x1_ * k1) + std::max(y0_ * k2, y1_ * k2));
    }
  }
}

double RectSweep::hull_low(const Vec2& axis) {
  if (!corners_made_) {
    for (int i = 0; i < 8; ++i) d_[i] = to_vec(pts_[i]);
    corners_made_ = true;
  }
  double m = kInf;
  for (const Vec2& d : d_) m = std::min(m, axis.dot(d));
  return m;
}

double RectSweep::rect_gap(const Rect& r, const convex::Shape& s) const {
  // The signed distance from the shape's core to one placed rectangle when
  // they overlap (separating axes of both), a lower bound when apart.
  if (s.kind == convex::Shape::Kind::Circle) {
    const Vec2 q = s.centre - r.p;
    const double x = q.dot(r.e1), y = q.dot(r.e2);
    const double dx = std::max(x0_ - x, x - x1_), dy = std::max(y0_ - y, y - y1_);
    if (dx <= 0 && dy <= 0) return std::max(dx, dy);
    return std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  }
  const convex::Polygon& poly = s.poly;
  double xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
  double sep = -kInf;
  for (int j = 0; j < poly.count; ++j) {
    const Vec2 q = poly.v[j] - r.p;
    const double x = q.dot(r.e1), y = q.dot(r.e2);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
    // The shape's face j against the rectangle's nearest corner.
    const Vec2& m = poly.n[j];
    const double k1 = m.dot(r.e1), k2 = m.dot(r.e2);
    sep = std::max(sep, -m.dot(q) + std::min(x0_ * k1, x1_ * k1) + std::min(y0_ * k2, y1_ * k2));
  }
  sep = std::max(sep, std::max(xmin - x1_, x0_ - xmax));
  return std::max(sep, std::max(ymin - y1_, y0_ - ymax));
}

double RectSweep::rect_distance(const Rect& r, const convex::Polygon& poly) const {
  convex::Polygon rect;
  rect.count = 4;
  rect.v[0] = r.p + x1_ * r.e1 + y1_ * r.e2;
  rect.v[1] = r.p + x0_ * r.e1 + y1_ * r.e2;
  rect.v[2] = r.p + x0_ * r.e1 + y0_ * r.e2;
  rect.v[3] = r.p + x1_ * r.e1 + y0_ * r.e2;
  convex::finish(rect);
  return convex::signed_distance(rect, poly, kInf);
}

bool RectSweep::meets_placement(const convex::Shape& s, double skins) const {
  // Overlapping either placement, which the hull contains. A polygon's gap
  // is exact only while the cores overlap: apart, the faces' normals
  // underestimate it (corner facing corner), so within the skins the
  // distance itself decides.
  const bool circle = s.kind == convex::Shape::Kind::Circle;
  for (const Rect& r : r_) {
    const double g = rect_gap(r, s);
    if (g - skins < -kBand && (circle || g <= 0 || rect_distance(r, s.poly) - skins < -kBand))
      return true;
  }
  return false;
}

Verdict RectSweep::classify(const convex::Shape& s, bool blocked_first) {
  if (s.kind == convex::Shape::Kind::Other) return Verdict::Unsure;
  if (!prepared_) prepare();
  const double skins = kSkin + s.skin;
  const bool circle = s.kind == convex::Shape::Kind::Circle;
  // A shape that meets a placement is no shape apart from the hull: either
  // test may come first.
  if (blocked_first && meets_placement(s, skins)) return Verdict::Overlap;
  if (!extents_made_) make_extents();
  // Clear: apart along one of the rectangles' axes (the hull's extent along
  // an axis is its corners').
  double gap = -kInf;
  for (int k = 0; k < 4; ++k) {
    double smin, smax;
    if (circle) {
      smin = smax = axis_[k].dot(s.centre);
    } else {
      smin = kInf;
      smax = -kInf;
      for (int j = 0; j < s.poly.count; ++j) {
        const double t = axis_[k].dot(s.poly.v[j]);
        smin = std::min(smin, t);
        smax = std::max(smax, t);
      }
    }
    gap = std::max(gap, std::max(smin - hi_[k], lo_[k] - smax));
  }
  if (gap - skins > kBand) return Verdict::Clear;
  if (!blocked_first && meets_placement(s, skins)) return Verdict::Overlap;
  // Clear: apart along one of the shape's faces, or, for a circle, along the
  // direction to either rectangle's nearest point.
  if (circle) {
    for (const Rect& r : r_) {
      const Vec2 q = s.centre - r.p;
      const Vec2 near =
          r.p + std::clamp(q.dot(r.e1), x0_, x1_) * r.e1 + std::clamp(q.dot(r.e2), y0_, y1_) * r.e2;
      const Vec2 dir = s.centre - near;
      const double len = dir.norm();
      if (len <= 0) continue;
      const Vec2 u = dir / len;
      gap = std::max(gap, u.dot(s.centre) + hull_low(-u));
    }
  } else {
    for (int j = 0; j < s.poly.count; ++j)
      gap = std::max(gap, hull_low(s.poly.n[j]) - s.poly.n[j].dot(s.poly.v[j]));
  }
  return gap - skins > kBand ? Verdict::Clear : Verdict::Unsure;
}

bool disk_meets(const Vec2& c, float radius, const ObstacleMemory& memory,
                const std::vector<int>& near) {
  b2CircleShape disk;
  disk.m_p = to_b2(c);
  disk.m_radius = radius;
  const Vec2 centre = to_vec(disk.m_p);
  for (const int index : near) {
    const KnownShape& k = memory.shape(index);
    if (boxes_apart(centre, centre, radius, k.exact)) continue;
    Verdict v = classify(centre, radius, k.exact);
    if (v == Verdict::Unsure)
      v = box2d_overlap(disk, *k.fixture) ? Verdict::Overlap : Verdict::Clear;
    if (v == Verdict::Overlap) return true;
  }
  return false;
}

}  // namespace formsim::region_overlap
