#include "formsim/planning/convex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formsim::convex {

namespace {

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// max over a's faces of the gap between the face and b's vertices.
double face_gap(const Polygon& a, const Polygon& b) {
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < a.count; ++i) {
    double m = std::numeric_limits<double>::infinity();
    for (int j = 0; j < b.count; ++j) m = std::min(m, a.n[i].dot(b.v[j] - a.v[i]));
    best = std::max(best, m);
  }
  return best;
}

// Distance from a's vertices to b's edges (both disjoint).
double vertex_edge_distance(const Polygon& a, const Polygon& b) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < a.count; ++i)
    for (int j = 0; j < b.count; ++j)
      best = std::min(best, segment_distance(a.v[i], b.v[j], b.v[(j + 1) % b.count]));
  return best;
}

}  // namespace

void finish(Polygon& p) {
  if (p.count < 3) {
    p.count = 0;
    return;
  }
  double lx = p.v[0].x(), ly = p.v[0].y(), hx = lx, hy = ly;
  for (int i = 0; i < p.count; ++i) {
    const Vec2& a = p.v[i];
    const Vec2& b = p.v[i + 1 < p.count ? i + 1 : 0];
    const double ex = b.x() - a.x(), ey = b.y() - a.y();
    const double inv = 1.0 / std::sqrt(ex * ex + ey * ey);
    p.n[i] = Vec2(ey * inv, -ex * inv);
    lx = std::min(lx, a.x());
    ly = std::min(ly, a.y());
    hx = std::max(hx, a.x());
    hy = std::max(hy, a.y());
  }
  p.lo = Vec2(lx, ly);
  p.hi = Vec2(hx, hy);
}

void make_hull(const Vec2* in, int count, double weld, Polygon& out) {
  // Andrew's monotone chain on plain doubles; insertion sort is quickest for
  // so few points.
  struct P {
    double x, y;
  };
  auto before = [](const P& a, const P& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
  auto cross = [](const P& o, const P& a, const P& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  P pts[kMaxVertices];
  const int n = std::clamp(count, 0, kMaxVertices);
  for (int i = 0; i < n; ++i) {
    const P p{in[i].x(), in[i].y()};
    int j = i;
    for (; j > 0 && before(p, pts[j - 1]); --j) pts[j] = pts[j - 1];
    pts[j] = p;
  }
  P h[2 * kMaxVertices];
  int k = 0;
  for (int i = 0; i < n; ++i) {  // lower hull
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {  // upper hull
    while (k >= lower && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  const int m = std::max(k - 1, 0);  // the last point repeats the first
  const double weld2 = weld * weld;
  auto apart = [&](const P& a, const P& b) {
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) > weld2;
  };
  int w = 0;
  P kept[kMaxVertices];
  for (int i = 0; i < m && w < kMaxVertices; ++i)
    if (w == 0 || apart(h[i], kept[w - 1])) kept[w++] = h[i];
  if (w > 1 && !apart(kept[w - 1], kept[0])) --w;
  out.count = w;
  for (int i = 0; i < w; ++i) out.v[i] = Vec2(kept[i].x, kept[i].y);
  finish(out);
}

double signed_distance(const Polygon& p, const Vec2& point) {
  // Inside, the largest face gap is minus the depth; outside, the nearest
  // point lies on an edge that faces the point.
  double sep = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.count; ++i) sep = std::max(sep, p.n[i].dot(point - p.v[i]));
  if (sep <= 0) return sep;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.count; ++i)
    if (p.n[i].dot(point - p.v[i]) > 0)
      best = std::min(best, segment_distance(point, p.v[i], p.v[(i + 1) % p.count]));
  return best;
}

double signed_distance(const Polygon& a, const Polygon& b, double enough) {
  // Separating axes: for convex polygons the largest face gap is minus the
  // penetration depth when they overlap, and a lower bound of the distance
  // when they do not.
  const double sep = std::max(face_gap(a, b), face_gap(b, a));
  if (sep <= 0 || sep > enough) return sep;
  return std::min(vertex_edge_distance(a, b), vertex_edge_distance(b, a));
}

}  // namespace formsim::convex
