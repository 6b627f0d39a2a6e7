#include "formsim/sensing/range_sensor.hpp"

#include "formsim/physics/world.hpp"
#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formsim {

int moving_key(const FixtureTag& tag) { return tag.index * 4 + static_cast<int>(tag.kind); }

RangeSensor::RangeSensor(const SensorSpec& spec, double dt, std::uint64_t seed)
    : spec_(spec), rng_(seed) {
  const double steps = std::round(1.0 / (spec.rate_hz * dt));
  period_steps_ = static_cast<std::uint64_t>(std::max(1.0, steps));
  best_.resize(static_cast<std::size_t>(spec.rays));
  best_fixture_.resize(static_cast<std::size_t>(spec.rays));
  best_point_.resize(static_cast<std::size_t>(spec.rays));
  // Ray k's direction relative to the heading; a scan only rotates these.
  const double step = 2 * std::numbers::pi / spec.rays;
  for (int k = 0; k < spec.rays; ++k) ray_dirs_.push_back(heading(k * step));
}

void RangeSensor::cast(const PhysicsWorld& world, const Pose& pose, double time, Scan& scan) {
  const int n = spec_.rays;
  const double step = 2 * std::numbers::pi / n;
  scan.clear();
  scan.time = time;
  scan.origin = pose.p;
  scan.max_range = spec_.range;
  scan.heading = pose.theta;
  scan.bearings.resize(static_cast<std::size_t>(n));
  scan.ranges.assign(static_cast<std::size_t>(n), spec_.range);
  scan.hit.assign(static_cast<std::size_t>(n), 0);
  for (int ray = 0; ray < n; ++ray) scan.bearings[ray] = pose.theta + ray * step;
  rays_cast_ = 0;
  std::fill(best_fixture_.begin(), best_fixture_.end(), -1);
  const float range = static_cast<float>(spec_.range);
  const b2Vec2 origin(static_cast<float>(pose.p.x()), static_cast<float>(pose.p.y()));

  // One broadphase query for everything the sensor's disk can reach.
  struct Query : b2QueryCallback {
    std::vector<const b2Fixture*>* out;
    int own_first, own_end;
    bool ReportFixture(b2Fixture* f) override {
      const FixtureTag t = fixture_tag(f);
      if (t.kind != FixtureTag::Kind::Agent || t.index < own_first || t.index >= own_end)
        out->push_back(f);
      return true;
    }
  } q;
  candidates_.clear();
  q.out = &candidates_;
  q.own_first = own_first_;
  q.own_end = own_end_;
  b2AABB box;
  box.lowerBound = origin - b2Vec2(range, range);
  box.upperBound = origin + b2Vec2(range, range);
  world.world().QueryAABB(&q, box);
  if (candidates_.empty()) return;

  std::fill(best_.begin(), best_.end(), 2.0);
  const double c_th = std::cos(pose.theta), s_th = std::sin(pose.theta);
  for (int c = 0; c < static_cast<int>(candidates_.size()); ++c) {
    const b2Fixture* f = candidates_[c];
    const b2AABB& fb = f->GetAABB(0);
    // The rays that can meet this fixture: the angular span of its AABB seen from the
    // origin (all rays when the origin is inside it).
    int first = 0, last = n - 1;
    const b2Vec2 lo = fb.lowerBound - origin, hi = fb.upperBound - origin;
    if (!(lo.x <= 0 && lo.y <= 0 && hi.x >= 0 && hi.y >= 0)) {
      const double base = std::atan2(0.5 * (lo.y + hi.y), 0.5 * (lo.x + hi.x));
      double dmin = 0, dmax = 0;
      const b2Vec2 corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
      for (const b2Vec2& k : corners) {
        const double d = wrap_angle(std::atan2(k.y, k.x) - base);
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
      }
      // Ray k points at theta + k * step.
      first = static_cast<int>(std::floor((base + dmin - pose.theta) / step));
      last = static_cast<int>(std::ceil((base + dmax - pose.theta) / step));
    }
    const b2Shape* shape = f->GetShape();
    const b2Transform& xf = f->GetBody()->GetTransform();
    for (int k = first; k <= last; ++k) {
      const int ray = ((k % n) + n) % n;
      const Vec2& u = ray_dirs_[static_cast<std::size_t>(ray)];  // at theta + ray * step
      b2RayCastInput in;
      in.p1 = origin;
      in.p2 = origin + b2Vec2(range * static_cast<float>(c_th * u.x() - s_th * u.y()),
                              range * static_cast<float>(s_th * u.x() + c_th * u.y()));
      in.maxFraction = 1.0f;
      b2RayCastOutput out;
      ++rays_cast_;
      if (shape->RayCast(&out, in, xf, 0) && out.fraction < best_[ray]) {
        best_[ray] = out.fraction;
        best_fixture_[ray] = c;
        best_point_[ray] = Vec2(in.p1.x + out.fraction * (in.p2.x - in.p1.x),
                                in.p1.y + out.fraction * (in.p2.y - in.p1.y));
      }
    }
  }
  // The returns as the sensor reports them. The draws come in a fixed order
  // per returned ray (dropout, range, bearing), each only when its key is set.
  for (int ray = 0; ray < n; ++ray) {
    if (best_fixture_[ray] < 0) continue;
    if (spec_.dropout > 0 && rng_.uniform() < spec_.dropout) {
      best_fixture_[ray] = -1;  // no return: the ray says nothing at all
      continue;
    }
    Vec2 dir = best_point_[ray] - pose.p;
    double d = dir.norm();
    if (spec_.noise > 0 && d > 0) {
      // Range noise moves the point along its ray; it never invents a hit.
      const double noisy = std::max(0.0, d + spec_.noise * rng_.normal());
      best_point_[ray] = pose.p + dir * (noisy / d);
      d = noisy;
    }
    if (spec_.bearing_noise_deg > 0) {
      // The ray is reported at a bearing a little off the one it was cast at.
      scan.bearings[ray] += spec_.bearing_noise_deg * (std::numbers::pi / 180) * rng_.normal();
      best_point_[ray] = pose.p + d * heading(scan.bearings[ray]);
    }
    scan.ranges[ray] = d;
    scan.hit[ray] = 1;
  }
}

void RangeSensor::reveal(ObstacleMemory& memory, std::vector<Vec2>& points) const {
  points.clear();
  for (int ray = 0; ray < spec_.rays; ++ray) {
    if (best_fixture_[ray] < 0) continue;
    const b2Fixture* f = candidates_[best_fixture_[ray]];
    const FixtureTag tag = fixture_tag(f);
    if (f->GetBody()->GetType() != b2_staticBody)
      memory.record_moving_hit(moving_key(tag), *f->GetShape(), f->GetBody()->GetTransform(),
                               best_point_[ray]);
    else
      memory.record_hit(tag.kind == FixtureTag::Kind::Wall, tag.index, *f->GetShape(),
                        best_point_[ray]);
    points.push_back(best_point_[ray]);
  }
}

void RangeSensor::scan(const PhysicsWorld& world, const Pose& pose, ObstacleMemory& memory,
                       std::vector<Vec2>& points) {
  cast(world, pose, 0, scan_);
  reveal(memory, points);
}

}  // namespace formsim
