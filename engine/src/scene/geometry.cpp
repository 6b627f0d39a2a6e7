#include "formsim/scene/geometry.hpp"

#include <box2d/b2_common.h>
#include <box2d/b2_settings.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace formsim::geom {

namespace {
constexpr double kPi = 3.14159265358979323846;

double diag2(const std::vector<Vec2>& pts) {
  Vec2 lo = pts.front(), hi = pts.front();
  for (const Vec2& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).squaredNorm();
}

// Orientation of c relative to ab with a scale-aware dead band.
int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = cross(b - a, c - a);
  const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), 1e-300});
  if (std::abs(v) <= 1e-12 * scale) return 0;
  return v > 0 ? 1 : -1;
}

bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec2>& pts) {
  double a = 0;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) a += cross(pts[i], pts[(i + 1) % n]);
  return 0.5 * a;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d);
  const int o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

bool polygon_is_simple(const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2& c = pts[j];
      const Vec2& d = pts[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) {
        // Adjacent edges share one vertex; they must not overlap beyond it.
        const Vec2 shared = j == i + 1 ? b : a;
        const Vec2 p = j == i + 1 ? a : b;  // far end of edge i
        const Vec2 q = j == i + 1 ? d : c;  // far end of edge j
        if (orient(shared, p, q) == 0 && (p - shared).dot(q - shared) > 0) return false;
        continue;
      }
      if (segments_intersect(a, b, c, d)) return false;
    }
  }
  return true;
}

bool polygon_is_convex(const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return false;
  const double area = signed_area(pts);
  if (area == 0) return false;
  const double sign = area > 0 ? 1.0 : -1.0;
  const double tol = 1e-9 * diag2(pts);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e1 = pts[(i + 1) % n] - pts[i];
    const Vec2 e2 = pts[(i + 2) % n] - pts[(i + 1) % n];
    if (sign * cross(e1, e2) < -tol) return false;
  }
  return true;
}

std::string polygon_defect(const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return "has " + std::to_string(n) + " vertices; a polygon needs at least 3";
  if (n > static_cast<std::size_t>(b2_maxPolygonVertices))
    return "has " + std::to_string(n) + " vertices; Box2D polygons have at most " +
           std::to_string(b2_maxPolygonVertices) + " (split it into several obstacles)";
  for (std::size_t i = 0; i < n; ++i)
    if (!pts[i].allFinite()) return "vertex " + std::to_string(i) + " is not finite";
  const double weld = static_cast<double>(b2_linearSlop);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if ((pts[i] - pts[j]).norm() < weld)
        return "vertices " + std::to_string(i) + " and " + std::to_string(j) +
               " coincide (closer than Box2D's linear slop " + num(weld) + ")";
  {
    // All vertices on one line (within a relative tolerance): no area at all.
    std::size_t far = 0;
    for (std::size_t i = 1; i < n; ++i)
      if ((pts[i] - pts[0]).squaredNorm() > (pts[far] - pts[0]).squaredNorm()) far = i;
    const Vec2 dir = (pts[far] - pts[0]).normalized();
    double off = 0;
    for (const Vec2& p : pts) off = std::max(off, std::abs(cross(dir, p - pts[0])));
    if (off <= 1e-6 * (pts[far] - pts[0]).norm())
      return "is degenerate: its area is ~0 (all vertices on one line)";
  }
  if (!polygon_is_simple(pts))
    return "is self-intersecting (its edges cross); list the vertices in order around the shape";
  const double area = std::abs(signed_area(pts));
  if (area <= std::max(1e-6 * diag2(pts), 1e-12)) return "is degenerate: its area is ~0";
  if (!polygon_is_convex(pts))
    return "is not convex; Box2D needs convex polygons (split it into convex pieces)";
  return {};
}

bool point_in_circle(const Vec2& p, const Vec2& center, double radius) {
  return (p - center).squaredNorm() <= radius * radius;
}

double signed_distance_to_circle(const Vec2& p, const Vec2& center, double radius) {
  return (p - center).norm() - radius;
}

std::array<Vec2, 4> box_corners(const Vec2& center, const Vec2& size, double angle_deg) {
  const double a = angle_deg * kPi / 180.0;
  const Vec2 ux(std::cos(a), std::sin(a));
  const Vec2 uy(-std::sin(a), std::cos(a));
  const Vec2 hx = 0.5 * size.x() * ux, hy = 0.5 * size.y() * uy;
  return {center - hx - hy, center + hx - hy, center + hx + hy, center - hx + hy};
}

namespace {
Vec2 to_box_frame(const Vec2& p, const Vec2& center, double angle_deg) {
  const double a = angle_deg * kPi / 180.0;
  const Vec2 d = p - center;
  const double c = std::cos(a), s = std::sin(a);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}
}  // namespace

bool point_in_box(const Vec2& p, const Vec2& center, const Vec2& size, double angle_deg) {
  const Vec2 q = to_box_frame(p, center, angle_deg);
  return std::abs(q.x()) <= 0.5 * size.x() && std::abs(q.y()) <= 0.5 * size.y();
}

double signed_distance_to_box(const Vec2& p, const Vec2& center, const Vec2& size,
                              double angle_deg) {
  const Vec2 q = to_box_frame(p, center, angle_deg);
  const Vec2 d = q.cwiseAbs() - 0.5 * size;
  const double outside = d.cwiseMax(Vec2::Zero()).norm();
  const double inside = std::min(std::max(d.x(), d.y()), 0.0);
  return outside + inside;
}

bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n < 3) return false;
  bool in = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = pts[i];
    const Vec2& b = pts[j];
    if (distance_to_segment(p, a, b) == 0) return true;  // on the boundary
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) in = !in;
    }
  }
  return in;
}

double signed_distance_to_polygon(const Vec2& p, const std::vector<Vec2>& pts) {
  const std::size_t n = pts.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  if (n == 1) return (p - pts[0]).norm();
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    d = std::min(d, distance_to_segment(p, pts[i], pts[(i + 1) % n]));
  return point_in_polygon(p, pts) ? -d : d;
}

double signed_distance(const Vec2& p, const Obstacle& o) {
  switch (o.kind) {
    case Obstacle::Kind::Circle:
      return signed_distance_to_circle(p, o.center, o.radius);
    case Obstacle::Kind::Box:
      return signed_distance_to_box(p, o.center, o.size, o.angle_deg);
    case Obstacle::Kind::Polygon:
      return signed_distance_to_polygon(p, o.points);
  }
  return std::numeric_limits<double>::infinity();
}

bool point_in_obstacle(const Vec2& p, const Obstacle& o) { return signed_distance(p, o) <= 0; }

bool disk_overlaps_obstacle(const Vec2& center, double radius, const Obstacle& o) {
  return signed_distance(center, o) <= radius;
}

std::array<Vec2, 2> obstacle_aabb(const Obstacle& o) {
  switch (o.kind) {
    case Obstacle::Kind::Circle: {
      const Vec2 r(o.radius, o.radius);
      return {o.center - r, o.center + r};
    }
    case Obstacle::Kind::Box: {
      const auto c = box_corners(o.center, o.size, o.angle_deg);
      Vec2 lo = c[0], hi = c[0];
      for (const Vec2& p : c) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      return {lo, hi};
    }
    case Obstacle::Kind::Polygon: {
      if (o.points.empty()) return {Vec2::Zero(), Vec2::Zero()};
      Vec2 lo = o.points[0], hi = o.points[0];
      for (const Vec2& p : o.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      return {lo, hi};
    }
  }
  return {Vec2::Zero(), Vec2::Zero()};
}

const char* to_string(Obstacle::Kind kind) {
  switch (kind) {
    case Obstacle::Kind::Circle:
      return "circle";
    case Obstacle::Kind::Box:
      return "box";
    case Obstacle::Kind::Polygon:
      return "polygon";
  }
  return "?";
}

namespace {
// Monotone chain over pts, which it sorts in place.
void monotone_chain(std::vector<Vec2>& pts, std::vector<Vec2>& h) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto turn = [](const Vec2& o, const Vec2& a, const Vec2& b) { return cross(a - o, b - o); };
  h.resize(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && turn(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k > 1 ? k - 1 : k);
}
}  // namespace

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
  std::vector<Vec2> h;
  monotone_chain(pts, h);
  return h;
}

void convex_hull(const std::vector<Vec2>& pts, std::vector<Vec2>& scratch,
                 std::vector<Vec2>& hull) {
  scratch.assign(pts.begin(), pts.end());
  monotone_chain(scratch, hull);
}

}  // namespace formsim::geom
