// Pure 2D geometry on scene shapes (no Box2D world needed): point-in and
// signed distance to circles, boxes and polygons, polygon checks that match
// what Box2D 2.4 accepts, and disk-vs-obstacle overlap. Used by the scene
// validator, the editor and the planners.
//
// Conventions: signed distances are negative inside a shape (minus the
// penetration depth), zero on its boundary, positive outside. Box angles are
// degrees, as in the scene model. Polygons may be given in either winding.
#pragma once

#include "formsim/scene/scene.hpp"

#include <array>
#include <string>
#include <vector>

namespace formsim::geom {

// z of the 2D cross product a x b.
double cross(const Vec2& a, const Vec2& b);

// Shoelace area: positive for counter-clockwise vertex order.
double signed_area(const std::vector<Vec2>& pts);

// Distance from p to the closed segment ab.
double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b);

// True when the closed segments ab and cd share at least one point.
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

// True when no two non-adjacent edges of the closed polygon touch or cross
// (and adjacent edges do not fold back onto each other).
bool polygon_is_simple(const std::vector<Vec2>& pts);

// True when the polygon turns the same way at every vertex (collinear
// vertices allowed). Meaningful for simple polygons; a self-intersecting
// "star" can turn one way everywhere, so check polygon_is_simple too.
bool polygon_is_convex(const std::vector<Vec2>& pts);

// Why Box2D 2.4 (b2PolygonShape, convex, <= b2_maxPolygonVertices) would not
// take this polygon as given; empty when it is fine. Checks, in this order:
// vertex count, finite coordinates, coinciding vertices, self-intersection,
// degenerate (near-zero) area, non-convexity.
std::string polygon_defect(const std::vector<Vec2>& pts);

// Convex hull (monotone chain), counter-clockwise, collinear points dropped.
std::vector<Vec2> convex_hull(std::vector<Vec2> pts);
// The same into `hull`, with `scratch` for the sorted copy: no allocation
// once both have grown.
void convex_hull(const std::vector<Vec2>& pts, std::vector<Vec2>& scratch, std::vector<Vec2>& hull);

// Circle.
bool point_in_circle(const Vec2& p, const Vec2& center, double radius);
double signed_distance_to_circle(const Vec2& p, const Vec2& center, double radius);

// Box of full size `size` centred at `center`, rotated by angle_deg.
std::array<Vec2, 4> box_corners(const Vec2& center, const Vec2& size, double angle_deg);
bool point_in_box(const Vec2& p, const Vec2& center, const Vec2& size, double angle_deg);
double signed_distance_to_box(const Vec2& p, const Vec2& center, const Vec2& size,
                              double angle_deg);

// Polygon (closed; any winding; inside by the even-odd rule).
bool point_in_polygon(const Vec2& p, const std::vector<Vec2>& pts);
double signed_distance_to_polygon(const Vec2& p, const std::vector<Vec2>& pts);

// Any obstacle of the scene model.
double signed_distance(const Vec2& p, const Obstacle& obstacle);
bool point_in_obstacle(const Vec2& p, const Obstacle& obstacle);
// True when a disk of `radius` at `center` overlaps or touches the obstacle.
bool disk_overlaps_obstacle(const Vec2& center, double radius, const Obstacle& obstacle);
// Axis-aligned bounding box of an obstacle: {min, max}.
std::array<Vec2, 2> obstacle_aabb(const Obstacle& obstacle);

const char* to_string(Obstacle::Kind kind);  // "circle", "box", "polygon"

}  // namespace formsim::geom
