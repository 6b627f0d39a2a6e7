// How a placed (or swept) free region is tested against the leader's known
// shapes (free_region.cpp). Box2D's b2TestOverlap on the region's polygon is
// the reference, but it costs a hull, a b2PolygonShape and a GJK in float
// per test. Exact tests in double (convex.hpp, and RectSweep for the sweep of
// a rectangle) decide instead, unless a shape is within kBand of touching;
// only then does b2TestOverlap decide, so every verdict is Box2D's own.
#pragma once

#include "formsim/control/sincos.hpp"
#include "formsim/planning/convex.hpp"
#include "formsim/planning/free_region.hpp"
#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <bit>
#include <cmath>
#include <cstdint>

namespace formsim::region_overlap {

// Box2D polygons carry this skin around their outline, and b2TestOverlap counts it.
constexpr double kSkin = b2_polygonRadius;
// kBand covers set_hull's welding (which only shrinks its polygon, by under
// 0.01), convex::make_hull's weld (kWeld), the float rounding of the corners
// and of Box2D's GJK (both well under 1e-3).
constexpr double kBand = 0.03;
constexpr double kWeld = 1e-3;
// set_hull falls back to a bounding box when welding leaves a sliver: the
// exact tests stay away from regions this thin.
constexpr double kThin = 0.1;
// shapes_near's slack: about one sweep segment, so that consecutive sweeps
// along one path share a broadphase query.
constexpr float kQuerySlack = 8.0f;

inline b2Vec2 to_b2(const Vec2& v) {
  return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y()));
}
inline Vec2 to_vec(const b2Vec2& v) { return Vec2(v.x, v.y); }

// A leader pose with its rotation computed once, not per corner.
struct Placement {
  Vec2 p{0, 0};
  double c = 1, s = 0;
  Vec2 to_world(const Vec2& local) const {
    return p + Vec2(c * local.x() - s * local.y(), s * local.x() + c * local.y());
  }
};
inline Placement placement(const Pose& pose) {
  Placement at{pose.p};
  sincos_of(pose.theta, at.s, at.c);
  return at;
}
// The same, remembering the last few rotations: the planner tests each pose
// several times (nested regions; consecutive sweeps share an end).
inline Placement cached_placement(const Pose& pose) {
  // Keyed by theta's exact bits, so a hit is the very same rotation.
  struct Entry {
    std::uint64_t key;
    double c, s;
    bool used;
  };
  thread_local Entry cache[4] = {};
  thread_local int next = 0;
  const std::uint64_t key = std::bit_cast<std::uint64_t>(pose.theta);
  for (const Entry& e : cache)
    if (e.used && e.key == key) return {pose.p, e.c, e.s};
  const Placement at = placement(pose);
  cache[next] = {key, at.c, at.s, true};
  next = (next + 1) % 4;
  return at;
}

// The rectangle's corners at a placement, counter-clockwise from front left.
inline void rect_corners(const FreeRegion& r, const Placement& at, b2Vec2* out) {
  out[0] = to_b2(at.to_world({r.xmax, r.ymax}));
  out[1] = to_b2(at.to_world({r.xmin, r.ymax}));
  out[2] = to_b2(at.to_world({r.xmin, r.ymin}));
  out[3] = to_b2(at.to_world({r.xmax, r.ymin}));
}
inline b2AABB aabb_of(const b2Vec2* pts, int n, float grow) {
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
// The convex hull of the points as a Box2D polygon (its bounding box when degenerate).
void set_hull(b2PolygonShape& shape, const b2Vec2* in, int n);

enum class Verdict { Clear, Overlap, Unsure };

// The sweep of a rectangular region between two placements (the hull of its
// 8 corners, pts), tested without building the hull: separating axes of the
// two rectangles and of the shape prove it clear, overlap with either
// rectangle proves it blocked; Unsure leaves it to the hull.
class RectSweep {
 public:
  // Keeps references: the arguments must outlive the sweep.
  RectSweep(const FreeRegion& region, const Placement& a, const Placement& b, const b2Vec2* pts)
      : region_(region), a_(a), b_(b), pts_(pts) {}
  // `blocked_first`: the shape likely overlaps (it blocked a sweep like
  // this before), so that is tested first; the verdict is the same.
  Verdict classify(const convex::Shape& shape, bool blocked_first = false);

 private:
  struct Rect {
    Vec2 p, e1, e2;  // placement: origin and axes
  };
  void prepare();       // on the first shape the boxes do not separate
  void make_extents();  // lo_, hi_: on the first shape not tested blocked first
  bool meets_placement(const convex::Shape& s, double skins) const;
  double rect_gap(const Rect& r, const convex::Shape& s) const;
  double rect_distance(const Rect& r, const convex::Polygon& poly) const;  // exact
  double hull_low(const Vec2& axis);  // min over the corners (pts) of axis . corner
  const FreeRegion& region_;
  const Placement &a_, &b_;
  const b2Vec2* pts_;
  bool prepared_ = false, extents_made_ = false;
  bool corners_made_ = false;  // d_, for hull_low
  Vec2 d_[8];
  Rect r_[2];
  Vec2 axis_[4];
  double lo_[4], hi_[4];  // the corners' extent along axis_
  double x0_ = 0, x1_ = 0, y0_ = 0, y1_ = 0;
};

// The polygon region (the hull of pts) against every admitted known shape
// near them: RectSweep (when given) and the exact tests first, then Box2D's,
// on set_hull's polygon built only when needed. `fast` false leaves every
// shape the boxes do not separate to Box2D. on(fixture) is called for each
// overlapping shape, in the broadphase's order, until it returns false.
// With a witness, the shape it names (one that overlapped a sweep like this
// before) is tested first, and the witness names each shape then found to
// overlap.
template <class OnOverlap>
void polygon_overlaps(const b2Vec2* pts, int n, bool fast, RectSweep* sweep,
                      const ObstacleMemory& memory, const ShapeFilter& filter, OnOverlap&& on,
                      int* witness = nullptr);

// The same for a disk of the region.
template <class OnOverlap>
void disk_overlaps(const Vec2& centre, float radius, const ObstacleMemory& memory,
                   const ShapeFilter& filter, OnOverlap&& on);

// Does the disk meet any of the known shapes `near` (indices into the
// memory)? As disk_overlaps, over a list gathered once for many disks.
bool disk_meets(const Vec2& c, float radius, const ObstacleMemory& memory,
                const std::vector<int>& near);

// --- implementation of the templates ---

// A shape whose box is this far from the region's box is clear (a lower bound).
inline bool boxes_apart(const Vec2& lo, const Vec2& hi, double skin, const convex::Shape& s) {
  return s.kind != convex::Shape::Kind::Other &&
         convex::box_gap(lo, hi, s.lo, s.hi) - skin - s.skin > kBand;
}
Verdict classify(const convex::Polygon& region, const convex::Shape& s);
Verdict classify(const Vec2& centre, double radius, const convex::Shape& s);
void hull_of(const b2Vec2* pts, int n, convex::Polygon& out);
bool box2d_overlap(const b2Shape& region, const b2Fixture& f);

template <class OnOverlap>
void polygon_overlaps(const b2Vec2* pts, int n, bool fast, RectSweep* sweep,
                      const ObstacleMemory& memory, const ShapeFilter& filter, OnOverlap&& on,
                      int* witness) {
  const b2AABB tight = aabb_of(pts, n, 0.0f);
  const Vec2 lo = to_vec(tight.lowerBound), hi = to_vec(tight.upperBound);
  // The broadphase box: the points' box grown by b2_aabbExtension.
  b2AABB box = tight;
  box.lowerBound -= b2Vec2(0.1f, 0.1f);
  box.upperBound += b2Vec2(0.1f, 0.1f);
  convex::Polygon hull;
  bool hull_made = false;
  b2PolygonShape exact;
  bool exact_made = false;
  auto overlaps = [&](int index, const KnownShape& k, bool blocked_before) {
    // The box bound holds for set_hull's polygon too: it lies in the points'
    // box, or in that box grown by b2_linearSlop when degenerate.
    if (boxes_apart(lo, hi, kSkin, k.exact) || !filter.admits(memory, index, k.fixture))
      return false;
    Verdict v = Verdict::Unsure;
    if (fast && sweep) v = sweep->classify(k.exact, blocked_before);
    if (fast && v == Verdict::Unsure) {
      if (!hull_made) {
        hull_of(pts, n, hull);
        hull_made = true;
      }
      v = classify(hull, k.exact);
    }
    if (v == Verdict::Unsure) {
      if (!exact_made) {
        set_hull(exact, pts, n);
        exact_made = true;
      }
      v = box2d_overlap(exact, *k.fixture) ? Verdict::Overlap : Verdict::Clear;
    }
    return v == Verdict::Overlap;
  };
  int tested = -1;
  if (witness && *witness >= 0)
    if (const KnownShape* k = memory.shape_if(*witness)) {
      tested = *witness;
      if (overlaps(tested, *k, true) && !on(k->fixture)) return;
    }
  for (const int index : memory.shapes_near(box, kQuerySlack)) {
    if (index == tested) continue;
    const KnownShape& k = memory.shape(index);
    if (!overlaps(index, k, false)) continue;
    if (witness) *witness = index;
    if (!on(k.fixture)) return;
  }
}

template <class OnOverlap>
void disk_overlaps(const Vec2& centre, float radius, const ObstacleMemory& memory,
                   const ShapeFilter& filter, OnOverlap&& on) {
  b2CircleShape disk;
  disk.m_p = to_b2(centre);
  disk.m_radius = radius;
  const Vec2 c = to_vec(disk.m_p);
  b2AABB box;
  box.lowerBound = disk.m_p - b2Vec2(radius, radius);
  box.upperBound = disk.m_p + b2Vec2(radius, radius);
  for (const int index : memory.shapes_near(box, kQuerySlack)) {
    const KnownShape& k = memory.shape(index);
    if (boxes_apart(c, c, radius, k.exact) || !filter.admits(memory, index, k.fixture)) continue;
    Verdict v = classify(c, radius, k.exact);
    if (v == Verdict::Unsure)
      v = box2d_overlap(disk, *k.fixture) ? Verdict::Overlap : Verdict::Clear;
    if (v == Verdict::Overlap && !on(k.fixture)) return;
  }
}

}  // namespace formsim::region_overlap
