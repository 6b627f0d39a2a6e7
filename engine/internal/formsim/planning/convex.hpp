// Small convex polygons in double precision, for the free region's tests
// against the leader's memory (free_region.cpp): hulls of a few points and
// signed distances by separating axes, with no trigonometry and no Box2D.
//
// Conventions as in scene/geometry.hpp: a signed distance is the distance
// between disjoint sets, and minus the penetration depth when they overlap.
#pragma once

#include "formsim/scene/scene.hpp"

#include <algorithm>

namespace formsim::convex {

// Box2D's b2_maxPolygonVertices: the hull of two placed rectangles has at most 8.
constexpr int kMaxVertices = 8;

struct Polygon {
  int count = 0;            // 0: empty (degenerate input)
  Vec2 v[kMaxVertices];     // vertices, counter-clockwise
  Vec2 n[kMaxVertices];     // n[i]: outward unit normal of the edge v[i] -> v[i+1]
  Vec2 lo{0, 0}, hi{0, 0};  // bounding box
};

// A shape as Box2D's overlap and distance tests see it: a core (a point for
// a circle, the outline for a polygon) and a skin around it (the circle's
// radius, or b2_polygonRadius for a polygon).
struct Shape {
  enum class Kind { Circle, Polygon, Other } kind = Kind::Other;
  Vec2 centre{0, 0};        // circle
  Polygon poly;             // polygon
  Vec2 lo{0, 0}, hi{0, 0};  // bounding box of the core
  double skin = 0;
};

// Fills the normals and the bounding box of p.v[0..p.count), counter-clockwise.
void finish(Polygon& p);

// The convex hull of pts[0..count) (count <= kMaxVertices): collinear points
// dropped, and every vertex within `weld` of the vertex kept before it (so
// that no edge is too short for its normal to mean anything). Fewer than 3
// vertices left gives an empty polygon.
void make_hull(const Vec2* pts, int count, double weld, Polygon& out);

// Signed distance from a point to the polygon.
double signed_distance(const Polygon& p, const Vec2& point);

// Signed distance between two polygons. When they are apart by more than
// `enough`, any lower bound above `enough` may be returned instead (the
// separating-axis gap, which is exact when a face is nearest).
double signed_distance(const Polygon& a, const Polygon& b, double enough);

// Lower bound of the distance between two boxes (negative when they overlap).
// Inline: the planner's tests call it for every shape near them.
inline double box_gap(const Vec2& lo_a, const Vec2& hi_a, const Vec2& lo_b, const Vec2& hi_b) {
  return std::max(std::max(lo_b.x() - hi_a.x(), lo_a.x() - hi_b.x()),
                  std::max(lo_b.y() - hi_a.y(), lo_a.y() - hi_b.y()));
}

}  // namespace formsim::convex
