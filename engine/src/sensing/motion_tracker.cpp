#include "formsim/sensing/motion_tracker.hpp"

#include "formsim/scene/geometry.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

namespace {

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }
Vec2 from_b2(const b2Vec2& v) { return Vec2(v.x, v.y); }

// A sweep shorter than this is just the shape: the pieces between its two
// ends would be degenerate polygons, which Box2D asserts on.
constexpr double kMinSweep = 0.05;

void add_sensor(b2Body& body, const b2Shape& shape, std::vector<b2Fixture*>& out) {
  b2FixtureDef def;
  def.shape = &shape;
  def.isSensor = true;
  out.push_back(body.CreateFixture(&def));
}

// Fills `shape` with a convex polygon given counter-clockwise, without
// b2PolygonShape::Set (whose hull asserts on nearly degenerate input).
void set_convex(b2PolygonShape& shape, const b2Vec2* v, int n) {
  shape.m_count = n;
  b2Vec2 c(0, 0);
  for (int i = 0; i < n; ++i) {
    shape.m_vertices[i] = v[i];
    shape.m_normals[i] = b2Cross(v[(i + 1) % n] - v[i], 1.0f);
    shape.m_normals[i].Normalize();
    c += v[i];
  }
  shape.m_centroid = (1.0f / static_cast<float>(n)) * c;
}

}  // namespace

MotionParams default_motion_params() {
  MotionParams p;
  // About the time the formation's free region needs to pass a body at
  // cruising speed, with a margin for the estimate's error.
  p.window = 3.5;
  p.forget_after = 2.0;
  p.max_growth = 5.0;
  return p;
}

void MotionTracker::observe(int key, const b2Shape& shape, const b2Transform& xf,
                            const Vec2& point) {
  auto it =
      std::find_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.key == key; });
  if (it == tracks_.end()) {
    Track t;
    t.key = key;
    t.circle = shape.GetType() == b2Shape::e_circle;
    if (t.circle)
      t.disk = static_cast<const b2CircleShape&>(shape);
    else
      t.polygon = static_cast<const b2PolygonShape&>(shape);
    t.seen = xf;
    t.seen_time = -1;  // not seen on a finished scan yet
    tracks_.push_back(t);
    it = tracks_.end() - 1;
  }
  if (!it->seen_this_scan) {
    it->seen_this_scan = true;
    it->pending = xf;
    it->hits.clear();
  }
  it->hits.push_back(point);
}

void MotionTracker::estimate(int key, double radius, const Vec2& position, const Vec2& velocity,
                             double sigma_pos, double sigma_vel, double time,
                             const std::vector<Vec2>& hits) {
  auto it =
      std::find_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.key == key; });
  if (it == tracks_.end()) {
    tracks_.emplace_back();
    it = tracks_.end() - 1;
    it->key = key;
  }
  it->circle = true;
  it->estimated = true;
  it->disk.m_p.SetZero();
  it->disk.m_radius = static_cast<float>(radius);
  it->seen = b2Transform(to_b2(position), b2Rot(0));
  it->seen_time = time;
  it->moving_known = true;
  it->velocity = velocity;
  it->sigma_pos = sigma_pos;
  it->sigma_vel = sigma_vel;
  it->hits = hits;
}

void MotionTracker::forget(int key, b2Body& body) {
  auto it =
      std::find_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.key == key; });
  if (it == tracks_.end()) return;
  for (b2Fixture* f : it->fixtures) body.DestroyFixture(f);
  tracks_.erase(it);
}

void MotionTracker::update(double time, const Vec2& leader, double leader_speed, b2Body& body,
                           std::vector<Vec2>& points) {
  for (Track& t : tracks_) {
    if (!t.seen_this_scan) continue;
    t.seen_this_scan = false;
    // The velocity from this sighting and the previous one (the pose is what
    // the leader recognises of the body, as it recognises static shapes).
    if (t.seen_time >= 0 && time > t.seen_time) {
      t.velocity = (from_b2(t.pending.p) - from_b2(t.seen.p)) / (time - t.seen_time);
      t.moving_known = true;
    }
    t.seen = t.pending;
    t.seen_time = time;
  }
  publish(time, leader, leader_speed, body, points);
}

void MotionTracker::publish(double time, const Vec2& leader, double leader_speed, b2Body& body,
                            std::vector<Vec2>& points) {
  points.clear();
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (time - it->seen_time > params_.forget_after) {
      for (b2Fixture* f : it->fixtures) body.DestroyFixture(f);
      it = tracks_.erase(it);
    } else {
      rebuild(*it, time, leader, leader_speed, body, points);
      ++it;
    }
  }
}

void MotionTracker::rebuild(Track& t, double time, const Vec2& leader, double leader_speed,
                            b2Body& body, std::vector<Vec2>& points) {
  for (b2Fixture* f : t.fixtures) body.DestroyFixture(f);
  t.fixtures.clear();
  t.outline.clear();
  // Where it is now (extrapolated while unseen), when the leader could
  // reach it (its distance over the closing speed), and so the stretch of its
  // path the formation could meet: `window` either side of that arrival.
  const Vec2 now_shift = t.moving_known ? Vec2(t.velocity * (time - t.seen_time)) : Vec2(0, 0);
  double from = 0, to = 0;
  if (t.moving_known) {
    const Vec2 gap = from_b2(t.seen.p) + now_shift - leader;
    const double dist = gap.norm();
    const double towards = dist > 0 ? std::max(0.0, -t.velocity.dot(gap) / dist) : 0.0;
    const double closing = std::max(leader_speed, 0.0) + towards;
    const double arrival = closing > 0 ? dist / closing : 0.0;
    from = std::max(0.0, arrival - params_.window);
    to = arrival + params_.window;
  }
  const Vec2 sweep = t.velocity * (to - from);
  b2Transform xf = t.seen;
  xf.p += to_b2(Vec2(now_shift + t.velocity * from));
  const bool swept = sweep.norm() >= kMinSweep;
  const b2Vec2 d = to_b2(sweep);
  std::vector<Vec2> ends;  // outline samples of both ends

  if (t.circle) {
    b2CircleShape a = t.disk;
    a.m_p = b2Mul(xf, t.disk.m_p);
    if (t.estimated) {
      // The estimate's uncertainty at the end of the stretch widens the
      // sweep: two standard deviations of the predicted position, capped so
      // that a track just begun does not wall off the whole view.
      const double sigma =
          std::sqrt(t.sigma_pos * t.sigma_pos + t.sigma_vel * t.sigma_vel * to * to);
      a.m_radius += static_cast<float>(std::min(2 * sigma, params_.max_growth));
    }
    add_sensor(body, a, t.fixtures);
    const float r = a.m_radius;
    for (int k = 0; k < 16; ++k) {
      const double ang = 2 * std::numbers::pi * k / 16;
      const Vec2 rim = from_b2(a.m_p) + r * Vec2(std::cos(ang), std::sin(ang));
      ends.push_back(rim);
      if (swept) ends.push_back(rim + sweep);
    }
    if (swept) {
      b2CircleShape b = a;
      b.m_p += d;
      add_sensor(body, b, t.fixtures);
      // The rectangle between the two disks.
      b2PolygonShape between;
      between.SetAsBox(0.5f * d.Length(), r, a.m_p + 0.5f * d, std::atan2(d.y, d.x));
      add_sensor(body, between, t.fixtures);
    }
  } else {
    const int n = t.polygon.m_count;
    b2PolygonShape a = t.polygon;
    for (int i = 0; i < n; ++i) {
      a.m_vertices[i] = b2Mul(xf, t.polygon.m_vertices[i]);
      a.m_normals[i] = b2Mul(xf.q, t.polygon.m_normals[i]);
    }
    a.m_centroid = b2Mul(xf, t.polygon.m_centroid);
    add_sensor(body, a, t.fixtures);
    for (int i = 0; i < n; ++i) {
      ends.push_back(from_b2(a.m_vertices[i]));
      if (swept) ends.push_back(from_b2(a.m_vertices[i]) + sweep);
    }
    if (swept) {
      b2PolygonShape b = a;
      for (int i = 0; i < n; ++i) b.m_vertices[i] += d;
      b.m_centroid += d;
      add_sensor(body, b, t.fixtures);
      // The band swept by the chord between the vertices furthest to either
      // side of the motion: with both ends it covers the whole sweep.
      const b2Vec2 side(-d.y, d.x);
      int lo = 0, hi = 0;
      for (int i = 1; i < n; ++i) {
        if (b2Dot(a.m_vertices[i], side) < b2Dot(a.m_vertices[lo], side)) lo = i;
        if (b2Dot(a.m_vertices[i], side) > b2Dot(a.m_vertices[hi], side)) hi = i;
      }
      const b2Vec2 p = a.m_vertices[lo], q = a.m_vertices[hi];
      if (std::abs(b2Cross(q - p, d)) > 1e-3f) {
        // p is to the right of the motion and q to its left: p, p + d, q + d, q
        // runs counter-clockwise.
        const b2Vec2 band[4] = {p, p + d, q + d, q};
        b2PolygonShape between;
        set_convex(between, band, 4);
        add_sensor(body, between, t.fixtures);
      }
    }
  }
  t.outline = geom::convex_hull(std::move(ends));

  // Points along the sweep for eq. (7): the last sighting's hits, moved.
  const int steps = swept ? std::min(16, static_cast<int>(std::ceil(sweep.norm() / 2.0))) : 0;
  const Vec2 moved = from_b2(xf.p) - from_b2(t.seen.p);
  for (const Vec2& h : t.hits)
    for (int k = 0; k <= steps; ++k)
      points.push_back(h + moved + (steps ? sweep * (static_cast<double>(k) / steps) : Vec2(0, 0)));
}

}  // namespace formsim
