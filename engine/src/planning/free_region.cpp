#include "formsim/planning/free_region.hpp"

#include "formsim/scene/geometry.hpp"
#include "region_overlap.hpp"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace formsim {

using namespace region_overlap;

namespace {

// Eq. (7) at one placement: the distance from the point to the region's
// centre by the law of cosines.
bool eq7_clear(const Vec2& leader, const Vec2& centre, const Vec2& pt, double threshold) {
  const Vec2 ls_vec = centre - leader;
  const double l_s = ls_vec.norm();
  const Vec2 lo_vec = pt - leader;
  const double l_o = lo_vec.norm();
  if (l_o - l_s >= threshold) return true;  // cannot be within the threshold of the centre
  const double angle =
      l_o > 0 && l_s > 0 ? std::acos(std::clamp(lo_vec.dot(ls_vec) / (l_o * l_s), -1.0, 1.0)) : 0;
  return eq7_distance(l_o, l_s, angle) >= threshold;
}

bool inside(const FreeRegion& r, const Pose& pose, const Vec2& pt) {
  const Vec2 d = pt - pose.p;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  if (r.shape == FreeRegion::Shape::Circle) return (local - r.centre).norm() < r.radius;
  return local.x() > r.xmin && local.x() < r.xmax && local.y() > r.ymin && local.y() < r.ymax;
}

// Is pt inside the region swept from a to b: the hull of the two placements
// (a capsule for the circle)?
bool in_sweep(const FreeRegion& r, const Pose& a, const Pose& b, const Vec2& pt) {
  if (r.shape == FreeRegion::Shape::Circle) {
    const Vec2 ca = placement(a).to_world(r.centre), cb = placement(b).to_world(r.centre);
    const Vec2 ab = cb - ca;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((pt - ca).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (ca + t * ab - pt).norm() < r.radius;
  }
  std::vector<Vec2> corners, more;
  r.outline(a, corners);
  r.outline(b, more);
  corners.insert(corners.end(), more.begin(), more.end());
  const std::vector<Vec2> hull = geom::convex_hull(std::move(corners));
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    const Vec2 q = pt - hull[i];
    if (e.x() * q.y() - e.y() * q.x() <= 0) return false;  // hull is counter-clockwise
  }
  return true;
}

}  // namespace

bool ShapeFilter::admits_filtered(const ObstacleMemory& memory, int index,
                                  const b2Fixture* f) const {
  if (skip_tracks && ObstacleMemory::is_sweep(index) && (*skip_tracks)[memory.sweep_track(index)])
    return false;
  if (!list) return true;
  const bool listed = std::find(list->begin(), list->end(), f) != list->end();
  return only ? listed : !listed;
}

Vec2 FreeRegion::middle() const {
  return shape == Shape::Circle ? centre : Vec2(0.5 * (xmin + xmax), 0.5 * (ymin + ymax));
}

void FreeRegion::outline(const Pose& leader, std::vector<Vec2>& out) const {
  out.clear();
  const Placement at = placement(leader);
  if (shape == Shape::Rectangle) {
    const Vec2 local[4] = {{xmax, ymax}, {xmin, ymax}, {xmin, ymin}, {xmax, ymin}};
    for (const Vec2& l : local) out.push_back(at.to_world(l));
    return;
  }
  constexpr int kSamples = 24;
  static const std::array<Vec2, kSamples> unit = [] {
    std::array<Vec2, kSamples> u;
    for (int i = 0; i < kSamples; ++i) {
      const double a = 2 * std::numbers::pi * i / kSamples;
      u[i] = Vec2(std::cos(a), std::sin(a));
    }
    return u;
  }();
  for (const Vec2& u : unit) out.push_back(at.to_world(centre + radius * u));
}

void FreeRegion::append_flanks(const Pose& leader, std::vector<Vec2>& left,
                               std::vector<Vec2>& right) const {
  const Placement at = placement(leader);
  if (shape == Shape::Rectangle) {
    left.push_back(at.to_world({xmin, ymax}));
    left.push_back(at.to_world({xmax, ymax}));
    right.push_back(at.to_world({xmin, ymin}));
    right.push_back(at.to_world({xmax, ymin}));
  } else {
    left.push_back(at.to_world(centre + Vec2(0, radius)));
    right.push_back(at.to_world(centre - Vec2(0, radius)));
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

Eq7Circles eq7_circles(const FreeRegion& r, double spacing) {
  Eq7Circles c;
  if (r.shape == FreeRegion::Shape::Circle) {
    c.first = r.centre;
    c.radius = r.radius;
    return c;
  }
  const Vec2 size(r.xmax - r.xmin, r.ymax - r.ymin);
  auto cells = [&](double side) {
    return std::clamp(static_cast<int>(std::ceil(side / spacing - 1e-9)), 1, kMaxEq7Cells);
  };
  c.along = cells(size.x());
  c.across = cells(size.y());
  c.cell = Vec2(size.x() / c.along, size.y() / c.across);
  c.first = Vec2(r.xmin, r.ymin) + 0.5 * c.cell;
  c.radius = 0.5 * c.cell.norm();
  return c;
}

namespace {
// The lattice centre nearest a point given in the leader's frame: the
// nearest in each coordinate.
Vec2 nearest_centre(const Eq7Circles& c, const Vec2& local) {
  auto index = [](double at, double first, double size, int n) {
    return std::clamp(std::floor((at - first) / size + 0.5), 0.0, static_cast<double>(n - 1));
  };
  return c.first + Vec2(index(local.x(), c.first.x(), c.cell.x(), c.along) * c.cell.x(),
                        index(local.y(), c.first.y(), c.cell.y(), c.across) * c.cell.y());
}

// The most placements a move is tested at between its ends.
constexpr int kMaxBetween = 128;

Vec2 to_local(const Placement& at, const Vec2& pt) {
  const Vec2 d = pt - at.p;
  return Vec2(at.c * d.x() + at.s * d.y(), -at.s * d.x() + at.c * d.y());
}
}  // namespace

bool points_clear(const FreeRegion& region, const Pose& a, const Pose& b,
                  const ObstacleMemory& memory, const Eq7Test& t) {
  const Placement pa = cached_placement(a), pb = cached_placement(b), pn = cached_placement(t.here);
  const Vec2 ma = pa.to_world(region.middle()), mb = pb.to_world(region.middle());
  const double threshold = t.threshold;
  // Eq. (7) to the nearest centre at a placement is eq. (7) to all of them.
  auto eq7 = [&](const Vec2& leader, const Placement& at, const Vec2& pt) {
    const Vec2 centre = at.to_world(nearest_centre(t.circles, to_local(at, pt)));
    return eq7_clear(leader, centre, pt, threshold);
  };
  // A turn swings the region's far end: the placements between a move's ends
  // are tested too, each swung at most kEq7Swing from the last (coarser past
  // kMaxBetween of them).
  const double turn = wrap_angle(b.theta - a.theta);
  const double shift = (b.p - a.p).norm();
  const int between =
      std::min(static_cast<int>(std::ceil(std::abs(turn) * t.reach / kEq7Swing)) - 1, kMaxBetween);
  // Only a point within the region's reach of the leader's way can be swept.
  const double pivot_reach = t.reach + threshold + shift;
  // From one placement to the next such a point moves at most this far in
  // the leader's frame, and so does its distance to the nearest centre.
  const double move = (pivot_reach * std::abs(turn) + shift) / (between + 1);
  // The placements between, made on first need (left uninitialised until
  // then: most calls never need them).
  std::array<Vec2, kMaxBetween> mid_p;
  std::array<double, kMaxBetween> mid_c, mid_s;
  bool made = false;
  auto distance = [&](const Placement& at, const Vec2& pt) {
    const Vec2 local = to_local(at, pt);
    return (local - nearest_centre(t.circles, local)).norm();
  };
  auto eq7_sweep = [&](const Vec2& pt) {
    if (!eq7(a.p, pa, pt) || !eq7(b.p, pb, pt)) return false;
    if (between <= 0 || (pt - a.p).norm() > pivot_reach) return true;
    // The distance eq. (7) computes, measured directly; the placements that
    // the margin over the threshold cannot close are stepped over.
    auto skip = [&](double d) {
      return std::max(1, static_cast<int>(std::min((d - threshold) / move, between + 1.0)));
    };
    for (int i = skip(distance(pa, pt)); i <= between;) {
      if (!made) {
        for (std::size_t k = 0; k < static_cast<std::size_t>(between); ++k) {
          const double f = static_cast<double>(k + 1) / (between + 1);
          const Placement m = placement({a.p + f * (b.p - a.p), a.theta + f * turn});
          mid_p[k] = m.p;
          mid_c[k] = m.c;
          mid_s[k] = m.s;
        }
        made = true;
      }
      const auto k = static_cast<std::size_t>(i - 1);
      const double d = distance({mid_p[k], mid_c[k], mid_s[k]}, pt);
      if (d < threshold) return false;
      i += skip(d);
    }
    return true;
  };
  auto from_now = [&](const Vec2& pt) { return distance(pn, pt); };
  bool clear = true;
  double hold = std::max(threshold, t.hold);
  auto test = [&](const Vec2& pt) {
    if (!clear) return;
    if (from_now(pt) >= hold) {
      clear = eq7_sweep(pt);
    } else if (!inside(*t.hard, t.here, pt)) {
      clear = !in_sweep(*t.hard, a, b, pt);
    } else if (!inside(*t.body, t.here, pt)) {
      clear = !in_sweep(*t.body, a, b, pt);
    } else if (t.disks) {
      bool between = true;  // in the body region's box, but not in any agent's disk
      for (const FreeRegion& d : *t.disks) between = between && !inside(d, t.here, pt);
      if (between)
        for (const FreeRegion& d : *t.disks) clear = clear && !in_sweep(d, a, b, pt);
    }
  };
  // The remembered points near either placement, and points along the moving
  // things' predicted sweeps.
  // (A turn's middles bow off the line between its ends by at most the
  // middle's distance from the leader times the turn.)
  const Vec2 corner = t.circles.first - region.middle();
  const double reach =
      threshold + corner.norm() + 0.5 * (mb - ma).norm() + region.middle().norm() * std::abs(turn);
  memory.grid().for_each_near(0.5 * (ma + mb), reach, test);
  // What moves is never held beyond the threshold.
  hold = threshold;
  for (const Vec2& pt : memory.moving_points()) test(pt);
  return clear;
}

bool sweep_clear(const FreeRegion& region, const Pose& a, const Pose& b,
                 const ObstacleMemory& memory, ShapeFilter filter, int* witness) {
  const Placement pa = cached_placement(a), pb = cached_placement(b);
  bool clear = true;
  auto blocked = [&](const b2Fixture*) { return clear = false; };
  if (region.shape == FreeRegion::Shape::Rectangle) {
    // The convex hull of the two placements covers the sweep of a short move.
    b2Vec2 pts[8];
    rect_corners(region, pa, pts);
    rect_corners(region, pb, pts + 4);
    const bool fast = region.xmax - region.xmin > kThin && region.ymax - region.ymin > kThin;
    RectSweep sweep(region, pa, pb, pts);
    polygon_overlaps(pts, 8, fast, &sweep, memory, filter, blocked, witness);
    return clear;
  }
  // Circle: a capsule, as two disks and the box between them.
  const Vec2 ca = pa.to_world(region.centre), cb = pb.to_world(region.centre);
  const float r = static_cast<float>(region.radius);
  for (const Vec2& c : {ca, cb}) {
    disk_overlaps(c, r, memory, filter, blocked);
    if (!clear) return false;
  }
  const Vec2 along = cb - ca;
  if (along.norm() < 0.05) return true;  // the two disks cover it; the box would be degenerate
  const Vec2 n = Vec2(-along.y(), along.x()).normalized() * region.radius;
  b2Vec2 pts[4] = {to_b2(ca + n), to_b2(cb + n), to_b2(cb - n), to_b2(ca - n)};
  const bool fast = along.norm() > kThin && region.radius > kThin;
  polygon_overlaps(pts, 4, fast, nullptr, memory, filter, blocked);
  return clear;
}

void overlapping_shapes(const FreeRegion& region, const Pose& pose, const ObstacleMemory& memory,
                        std::vector<const b2Fixture*>& out) {
  out.clear();
  const Placement at = cached_placement(pose);
  auto add = [&](const b2Fixture* f) {
    out.push_back(f);
    return true;
  };
  if (region.shape == FreeRegion::Shape::Rectangle) {
    b2Vec2 pts[4];
    rect_corners(region, at, pts);
    const bool fast = region.xmax - region.xmin > kThin && region.ymax - region.ymin > kThin;
    polygon_overlaps(pts, 4, fast, nullptr, memory, {}, add);
    return;
  }
  disk_overlaps(at.to_world(region.centre), static_cast<float>(region.radius), memory, {}, add);
}

double region_distance(const FreeRegion& region, const Pose& pose, const ObstacleMemory& memory,
                       double upto, Vec2& away) {
  away = Vec2(0, 0);
  const Placement at = cached_placement(pose);
  b2PolygonShape poly;
  b2CircleShape disk;
  const b2Shape* shape = &poly;
  b2AABB box;
  b2AABB core;  // box of the region's core, for the bound below
  if (region.shape == FreeRegion::Shape::Rectangle) {
    b2Vec2 pts[4];
    rect_corners(region, at, pts);
    set_hull(poly, pts, 4);
    box = aabb_of(pts, 4, static_cast<float>(upto));
    core = aabb_of(pts, 4, 0.0f);
  } else {
    disk.m_p = to_b2(at.to_world(region.centre));
    disk.m_radius = static_cast<float>(region.radius);
    shape = &disk;
    const float reach = static_cast<float>(region.radius + upto);
    box.lowerBound = disk.m_p - b2Vec2(reach, reach);
    box.upperBound = disk.m_p + b2Vec2(reach, reach);
    core.lowerBound = core.upperBound = disk.m_p;
  }
  const double skin = shape->m_radius;
  double best = upto;
  const b2Transform id = b2Transform(b2Vec2(0, 0), b2Rot(0));
  for (const int index : memory.shapes_near(box, kQuerySlack)) {
    const KnownShape& k = memory.shape(index);
    // A shape whose box is further than the nearest so far cannot be nearer.
    if (boxes_apart(to_vec(core.lowerBound), to_vec(core.upperBound), skin + best, k.exact))
      continue;
    b2DistanceInput in;
    in.proxyA.Set(shape, 0);
    in.proxyB.Set(k.fixture->GetShape(), 0);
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
  }
  return best;
}

}  // namespace formsim
