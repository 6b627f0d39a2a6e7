#include "formsim/sensing/point_map.hpp"

#include "formsim/scene/geometry.hpp"
#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace formsim {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
// rough_atan2 is within 2e-6 rad of atan2 (measured over the circle); the
// bound it is trusted to is 500 times wider.
constexpr double kRough = 1e-3;
// A cluster with at least kFreshFew returns where the lagged scan saw free
// space, and 1 / kFreshShare of all, is something that came there.
constexpr int kFreshFew = 2;
constexpr int kFreshShare = 5;

// atan2 by a minimax polynomial of atan on [0, 1] (max error under 2e-6 rad).
[[gnu::always_inline]] inline double rough_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0) return 0;
  const double t = std::min(ax, ay) / mx, t2 = t * t;
  double a =
      t * (0.99997726 +
           t2 * (-0.33262347 +
                 t2 * (0.19354346 + t2 * (-0.11643287 + t2 * (0.05265332 - 0.01172120 * t2)))));
  if (ay > ax) a = 0.5 * std::numbers::pi - a;
  if (x < 0) a = std::numbers::pi - a;
  return y < 0 ? -a : a;
}

// The smallest rectangle around `pts` over the directions of their hull's
// edges (which holds the smallest of all): centre, axis, half extents.
void enclosing_box(const std::vector<Vec2>& pts, std::vector<Vec2>& scratch,
                   std::vector<Vec2>& hull, Vec2& c, Vec2& u, double& hx, double& hy) {
  geom::convex_hull(pts, scratch, hull);
  u = Vec2(1, 0);
  if (hull.size() == 1) {
    c = hull[0];
    hx = hy = 0;
    return;
  }
  double best = -1;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-9) continue;
    const Vec2 a = e.normalized(), b(-a.y(), a.x());
    double lo_a = 1e300, hi_a = -1e300, lo_b = 1e300, hi_b = -1e300;
    for (const Vec2& q : hull) {
      lo_a = std::min(lo_a, q.dot(a));
      hi_a = std::max(hi_a, q.dot(a));
      lo_b = std::min(lo_b, q.dot(b));
      hi_b = std::max(hi_b, q.dot(b));
    }
    const double area = (hi_a - lo_a) * (hi_b - lo_b);
    if (best < 0 || area < best - 1e-12) {
      best = area;
      u = a;
      hx = 0.5 * (hi_a - lo_a);
      hy = 0.5 * (hi_b - lo_b);
      c = 0.5 * (lo_a + hi_a) * a + 0.5 * (lo_b + hi_b) * b;
    }
  }
}

double sectors_per_radian(const Scan& s) { return static_cast<double>(s.size()) / kTwoPi; }

// Where a bearing in [-pi, pi] falls among the sectors between the rays (ray
// k points at heading + k 2 pi / n), in sectors, shifted by whole turns to be
// positive: the sector is its floor, mod n.
double sector_position(const Scan& s, double bearing) {
  const double heading = std::abs(s.heading) < kTwoPi ? s.heading : std::fmod(s.heading, kTwoPi);
  return (bearing - heading) * sectors_per_radian(s) + 4.0 * static_cast<double>(s.size());
}

// The farthest that both rays either side of a sector reach, over the
// sectors lo..hi (positions, taken mod n).
double pairs_reach(const Scan& s, int lo, int hi) {
  const int n = static_cast<int>(s.size());
  double reach = 0;
  for (int j = lo; j <= hi; ++j) {
    int a = j;
    while (a >= n) a -= n;
    const int b = a + 1 == n ? 0 : a + 1;
    reach = std::max(reach, std::min(s.ranges[static_cast<std::size_t>(a)],
                                     s.ranges[static_cast<std::size_t>(b)]));
  }
  return reach;
}

// The radius R of a disk whose returns, seen from `range` before its nearest
// point, span `width` either side of the line of sight: the tangents from
// the sensor touch it R sqrt(1 - (R / D)^2) from that line, D = range + R,
// which grows with R. Squared and multiplied out, that span equals `width`
// where f(R) = 2 range R^3 + (range^2 - width^2) R^2 - 2 width^2 range R
// - width^2 range^2 = 0 (f < 0 below the root, > 0 above it), which Newton's
// method solves, kept inside a bracket [width, hi] by halving. The returns
// nearest the tangents fall short of them, so a disk seen close still looks
// a little small. Capped at hi: seen from a hair away, a disk shows little.
double disk_seen_from(double width, double range) {
  const double rho = range, w2 = width * width;
  const double c2 = rho * rho - w2, c1 = -2 * w2 * rho, c0 = -w2 * rho * rho;
  auto f = [&](double r) { return ((2 * rho * r + c2) * r + c1) * r + c0; };
  auto df = [&](double r) { return (6 * rho * r + 2 * c2) * r + c1; };
  double lo = width, hi = std::max(4 * width, width + 1.0);
  if (f(hi) < 0) return hi;
  double r = lo;
  for (int i = 0; i < 60; ++i) {
    const double fr = f(r);
    (fr < 0 ? lo : hi) = r;
    const double d = df(r);
    const double next = d > 0 ? r - fr / d : 0.5 * (lo + hi);
    if (std::abs(next - r) <= 1e-12 * r) return next;
    r = next > lo && next < hi ? next : 0.5 * (lo + hi);
  }
  return r;
}
}  // namespace

PointMap::PointMap(ObstacleMemory& memory, double range_sigma, PointMapParams params)
    : memory_(memory),
      params_(params),
      margin_(1.0 + 3 * range_sigma),
      exact_(range_sigma <= 0),
      // With exact ranges, one scan's returns where a ray had just passed
      // tell motion; under noise a return lands there now and then.
      tracker_(exact_
                   ? TrackerParams{}
                   : TrackerParams{
                         .confirm_scans = 3, .confirm_share = 0.25, .range_sigma = range_sigma}) {}

bool PointMap::passed(const Scan& s, const Vec2& p, double over) const {
  const std::size_t n = s.size();
  const Vec2 d = p - s.origin;
  const double rho = d.norm();
  const double step = kTwoPi / static_cast<double>(n);
  if (rho < 1.0 || rho + margin_ >= s.max_range || rho * step > params_.max_hidden) return false;
  const double beyond = rho + margin_;
  if (beyond >= over) return false;
  // Most remembered points are not seen through: rule that out first, cheaply.
  if (!maybe_passed(s, d, beyond)) return false;
  // fmod(x, 2 pi), which is exact: x itself whenever |x| < 2 pi.
  const double x = std::atan2(d.y(), d.x()) - s.heading;
  double rel = std::abs(x) < kTwoPi ? x : std::fmod(x, kTwoPi);
  if (rel < 0) rel += kTwoPi;
  std::size_t k0 = static_cast<std::size_t>(rel / step);
  if (k0 >= n) k0 %= n;
  const std::size_t k1 = k0 + 1 == n ? 0 : k0 + 1;
  // Both rays either side of p went on past it. (One alone may graze the
  // edge of what is there.)
  return s.ranges[k0] > beyond && s.ranges[k1] > beyond;
}

bool PointMap::maybe_passed(const Scan& s, const Vec2& d, double beyond) const {
  const double f = sector_position(s, rough_atan2(d.y(), d.x()));
  const double slack = kRough * sectors_per_radian(s);
  return pairs_reach(s, static_cast<int>(f - slack), static_cast<int>(f + slack)) > beyond;
}

double PointMap::reach_over(const Scan& s, const Vec2& lo, const Vec2& hi) const {
  constexpr double kAll = std::numeric_limits<double>::infinity();
  const Vec2 c = 0.5 * (lo + hi) - s.origin;
  // From inside (or nearly) the box its bearings span everything.
  if (c.norm() <= 0.5 * (hi - lo).norm() + 1.0) return kAll;
  // The bearings of its corners about that of its centre, bounded by their
  // tangents (tan a >= a for a below a right angle; a 4-unit tile seen
  // from a unit beyond its half-diagonal is within 50 degrees).
  double a0 = 0, a1 = 0;
  for (const Vec2& q :
       {Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y()), Vec2(lo.x(), hi.y()), Vec2(hi.x(), hi.y())}) {
    const Vec2 r = q - s.origin;
    const double along = c.dot(r);
    if (along <= 0) return kAll;
    const double a = (c.x() * r.y() - c.y() * r.x()) / along;
    a0 = std::min(a0, a);
    a1 = std::max(a1, a);
  }
  const double f = sector_position(s, rough_atan2(c.y(), c.x()));
  const double per_radian = sectors_per_radian(s);
  const int lo_k = static_cast<int>(f + (a0 - 2 * kRough) * per_radian);
  const int hi_k = static_cast<int>(f + (a1 + 2 * kRough) * per_radian);
  if (hi_k - lo_k >= static_cast<int>(s.size())) return kAll;
  return pairs_reach(s, lo_k, hi_k);
}

bool PointMap::was_free(const Vec2& p) const { return !past_.empty() && passed(past_.front(), p); }

void PointMap::add_static(const Vec2& p) {
  PointGrid& grid = memory_.grid();
  const int t = grid.add(p, 3);
  if (t < 0) return;
  if (boxes_.size() < grid.tiles().size()) boxes_.resize(grid.tiles().size());
  const Box& b = boxes_[static_cast<std::size_t>(t)];
  const Vec2 r = p - b.c;
  const bool inside = b.valid && std::abs(r.dot(b.u)) <= b.hx + params_.skin &&
                      std::abs(r.x() * -b.u.y() + r.y() * b.u.x()) <= b.hy + params_.skin;
  if (!inside) grid.tiles()[static_cast<std::size_t>(t)].dirty = true;
}

void PointMap::see_through(const Scan& scan) {
  const double reach = scan.max_range - margin_;
  for (PointGrid::Tile& tile : memory_.grid().tiles()) {
    if (tile.pts.empty()) continue;
    const Vec2 nearest = scan.origin.cwiseMax(tile.lo).cwiseMin(tile.hi);
    const double near = (nearest - scan.origin).norm();
    if (near > reach) continue;
    // No point of the tile is passed by rays returning short of `over`.
    const double over = reach_over(scan, tile.lo, tile.hi);
    if (near + margin_ >= over) continue;
    for (std::size_t i = tile.pts.size(); i-- > 0;)
      if (passed(scan, tile.pts[i], over)) memory_.grid().weaken(tile, i);
  }
}

void PointMap::rebuild_shapes() {
  PointGrid& grid = memory_.grid();
  boxes_.resize(grid.tiles().size());
  for (std::size_t t = 0; t < grid.tiles().size(); ++t) {
    PointGrid::Tile& tile = grid.tiles()[t];
    if (!tile.dirty) continue;
    tile.dirty = false;
    Box& b = boxes_[t];
    if (tile.pts.empty()) {
      if (tile.shape >= 0) memory_.remove_shape(tile.shape);
      tile.shape = -1;
      b.valid = false;
      continue;
    }
    enclosing_box(tile.pts, hull_scratch_, hull_, b.c, b.u, b.hx, b.hy);
    // A sliver still has an inside for Box2D's tests.
    b.hx = std::max(b.hx, 0.05);
    b.hy = std::max(b.hy, 0.05);
    b.valid = true;
    b2PolygonShape poly;
    poly.SetAsBox(static_cast<float>(b.hx), static_cast<float>(b.hy),
                  b2Vec2(static_cast<float>(b.c.x()), static_cast<float>(b.c.y())),
                  static_cast<float>(std::atan2(b.u.y(), b.u.x())));
    poly.m_radius = static_cast<float>(params_.skin);
    tile.shape = memory_.put_shape(tile.shape, poly);
  }
}

void PointMap::last_returns(std::vector<Vec2>& out) const {
  out.clear();
  for (std::size_t k = 0; k < cluster_of_.size(); ++k)
    if (cluster_of_[k] >= 0) out.push_back(returns_[k]);  // every return has a cluster
}

void PointMap::integrate(const Scan& scan, double leader_speed) {
  const std::size_t n = scan.size();
  const double step = kTwoPi / static_cast<double>(n);
  returns_.resize(n);
  dirs_.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    if (scan.hit[k]) {
      // Scan::point, with the ray's direction kept for its shadow.
      dirs_[k] = Vec2(std::cos(scan.bearings[k]), std::sin(scan.bearings[k]));
      returns_[k] = scan.origin + scan.ranges[k] * dirs_[k];
    }

  // 1. Clusters: consecutive returns closer than a little over the rays'
  // spacing there.
  auto linked = [&](std::size_t a, std::size_t b) {
    if (!scan.hit[a] || !scan.hit[b]) return false;
    const double gap = 2.0 + 1.5 * std::min(scan.ranges[a], scan.ranges[b]) * step;
    return (returns_[a] - returns_[b]).norm() < gap;
  };
  std::size_t start = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (!linked((k + n - 1) % n, k)) {
      start = k;
      break;
    }
  // The clusters' storage is kept from scan to scan: only the first
  // `used` of clusters_ are this scan's.
  std::size_t used = 0;
  cluster_of_.assign(n, -1);
  free_count_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (start + i) % n, prev = (k + n - 1) % n;
    if (!scan.hit[k]) continue;
    if (i == 0 || cluster_of_[prev] < 0 || !linked(prev, k)) {
      if (used == clusters_.size()) clusters_.emplace_back();
      clusters_[used++].pts.clear();
      free_count_.push_back(0);
    }
    cluster_of_[k] = static_cast<int>(used) - 1;
    clusters_[used - 1].pts.push_back(returns_[k]);
    if (was_free(returns_[k])) ++free_count_.back();
  }
  tracker_.predict(scan.time);
  moving_.assign(used, 0);
  movers_.clear();
  for (std::size_t c = 0; c < used; ++c) {
    Cluster& cl = clusters_[c];
    Vec2 m(0, 0);
    for (const Vec2& p : cl.pts) m += p;
    m /= static_cast<double>(cl.pts.size());
    const Vec2 u = (m - scan.origin).normalized();
    const Vec2 side(-u.y(), u.x());
    double half = 0;
    for (const Vec2& p : cl.pts) half = std::max(half, std::abs((p - m).dot(side)));
    // Seen from one side, a body's returns lie on its near face. Taken for a
    // disk, its nearest return lies on the line to its centre, and the face
    // it shows narrows as the sensor comes near (disk_seen_from).
    const Vec2* nearest = &cl.pts.front();
    for (const Vec2& p : cl.pts)
      if ((p - scan.origin).squaredNorm() < (*nearest - scan.origin).squaredNorm()) nearest = &p;
    const double range = (*nearest - scan.origin).norm();
    const double width = half + 0.5 * (m - scan.origin).norm() * step;
    cl.radius = std::max(disk_seen_from(width, range), 1.0);
    cl.centre = *nearest + cl.radius * (*nearest - scan.origin) / std::max(range, 1e-9);
    const bool small = 2 * cl.radius <= params_.max_mover;
    cl.fresh = free_count_[c];
    // Most of its returns, or (a large body moving slowly, whose leading
    // edge alone comes where space was free) a few and a fifth of them.
    const int fresh = free_count_[c], seen = static_cast<int>(cl.pts.size());
    const bool appeared = 2 * fresh > seen || (fresh >= kFreshFew && kFreshShare * fresh >= seen);
    // The track it matches matters only for a cluster that did not appear.
    const int track = small && !appeared ? tracker_.match(cl) : -1;
    if (small && (appeared || track >= 0)) {
      moving_[c] = 1;
      movers_.push_back(cl);
      // What stood where a moving thing is now was that thing, seen before
      // it was known to move. Under noise, not on the word of a track
      // whose motion is not yet confirmed: noise alone may have begun it.
      if (exact_ || appeared || tracker_.tracks()[static_cast<std::size_t>(track)].confirmed)
        memory_.grid().forget_within(cl.centre, cl.radius);
    }
  }

  // 3. The static returns, their shadows and the surfaces between them.
  for (std::size_t k = 0; k < n; ++k) {
    if (cluster_of_[k] < 0 || moving_[static_cast<std::size_t>(cluster_of_[k])]) continue;
    const Vec2& p = returns_[k];
    add_static(p);
    add_static(p + params_.shadow * dirs_[k]);
    const std::size_t next = (k + 1) % n;
    if (cluster_of_[next] < 0 || moving_[static_cast<std::size_t>(cluster_of_[next])]) continue;
    const Vec2 gap = returns_[next] - p;
    const double len = gap.norm();
    if (len <= 1.0 || len >= params_.link) continue;
    const int pieces = static_cast<int>(std::ceil(len));
    for (int j = 1; j < pieces; ++j) add_static(p + gap * (static_cast<double>(j) / pieces));
  }
  settled_.clear();
  tracker_.update(scan.time, movers_, settled_);
  for (const Vec2& p : settled_) add_static(p);

  // 4. What the rays saw through.
  if (scan.time - last_erase_ >= params_.erase_period) {
    see_through(scan);
    last_erase_ = scan.time;
  }
  // 5. Shapes, then the movers' sweeps.
  rebuild_shapes();
  tracker_.publish(memory_, scan.time, scan.origin, leader_speed);

  // Scans leaving the lag window lend their storage to the next ones.
  if (spare_.empty()) {
    past_.push_back(scan);
  } else {
    past_.push_back(std::move(spare_.back()));
    spare_.pop_back();
    past_.back() = scan;
  }
  while (past_.size() > 1 && past_[1].time <= scan.time - params_.lag) {
    spare_.push_back(std::move(past_.front()));
    past_.pop_front();
  }
}

}  // namespace formsim
