#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace formsim {

namespace {

Vec2 to_vec(const b2Vec2& v) { return Vec2(v.x, v.y); }

convex::Shape exact_shape(const b2Shape& shape) {
  convex::Shape out;
  out.skin = shape.m_radius;
  if (shape.GetType() == b2Shape::e_circle) {
    out.kind = convex::Shape::Kind::Circle;
    out.centre = out.lo = out.hi = to_vec(static_cast<const b2CircleShape&>(shape).m_p);
  } else if (shape.GetType() == b2Shape::e_polygon) {
    const auto& p = static_cast<const b2PolygonShape&>(shape);
    out.kind = convex::Shape::Kind::Polygon;
    out.poly.count = std::min<int>(p.m_count, convex::kMaxVertices);
    for (int i = 0; i < out.poly.count; ++i) out.poly.v[i] = to_vec(p.m_vertices[i]);
    convex::finish(out.poly);
    out.lo = out.poly.lo;
    out.hi = out.poly.hi;
  }
  return out;
}

}  // namespace

ObstacleMemory::ObstacleMemory(int obstacles, int walls, double point_cell)
    : world_(std::make_unique<b2World>(b2Vec2(0, 0))),
      seen_obstacle_(static_cast<std::size_t>(obstacles), 0),
      seen_wall_(static_cast<std::size_t>(walls), 0),
      grid_(point_cell, kTile) {
  b2BodyDef def;
  def.type = b2_staticBody;
  body_ = world_->CreateBody(&def);
  // Room up front, so that recording and querying do not allocate as the
  // memory fills (points beyond kPointReserve only grow the buffers, rarely).
  const std::size_t shapes = static_cast<std::size_t>(obstacles + walls);
  shapes_.reserve(shapes);
  for (NearQuery& q : near_) q.shapes.reserve(shapes);
}

ObstacleMemory::~ObstacleMemory() = default;

void ObstacleMemory::record_hit(bool wall, int index, const b2Shape& shape, const Vec2& point) {
  std::vector<char>& seen = wall ? seen_wall_ : seen_obstacle_;
  if (index >= 0 && index < static_cast<int>(seen.size()) && !seen[index]) {
    // The obstacle is recognised on its first hit: its whole shape is known from now on.
    seen[index] = 1;
    b2FixtureDef def;
    def.shape = &shape;
    def.isSensor = true;
    def.userData.pointer = static_cast<uintptr_t>(known_);
    const b2Fixture* f = body_->CreateFixture(&def);
    shapes_.push_back({f, exact_shape(*f->GetShape())});
    ++known_;
    near_count_ = near_next_ = 0;
    shapes_version_ = new_version();
  }
  grid_.add(point, 1);
}

int ObstacleMemory::put_shape(int slot, const b2Shape& shape) {
  if (slot < 0) {
    if (!free_slots_.empty()) {
      slot = free_slots_.back();
      free_slots_.pop_back();
    } else {
      slot = static_cast<int>(shapes_.size());
      shapes_.emplace_back();
    }
    ++known_;
  } else if (shapes_[static_cast<std::size_t>(slot)].fixture) {
    body_->DestroyFixture(const_cast<b2Fixture*>(shapes_[static_cast<std::size_t>(slot)].fixture));
  }
  b2FixtureDef def;
  def.shape = &shape;
  def.isSensor = true;
  def.userData.pointer = static_cast<uintptr_t>(slot);
  const b2Fixture* f = body_->CreateFixture(&def);
  shapes_[static_cast<std::size_t>(slot)] = {f, exact_shape(*f->GetShape())};
  near_count_ = near_next_ = 0;
  shapes_version_ = new_version();
  return slot;
}

void ObstacleMemory::remove_shape(int slot) {
  KnownShape& k = shapes_[static_cast<std::size_t>(slot)];
  if (!k.fixture) return;
  body_->DestroyFixture(const_cast<b2Fixture*>(k.fixture));
  k = KnownShape{};
  free_slots_.push_back(slot);
  --known_;
  near_count_ = near_next_ = 0;
  shapes_version_ = new_version();
}

void ObstacleMemory::record_moving_hit(int key, const b2Shape& shape, const b2Transform& xf,
                                       const Vec2& point) {
  tracker_.observe(key, shape, xf, point);
}

std::uint64_t ObstacleMemory::new_version() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

void ObstacleMemory::update_motion(double time, const Vec2& leader, double leader_speed) {
  if (tracker_.tracks().empty()) return;
  tracker_.update(time, leader, leader_speed, *body_, moving_points_);
  refresh_sweeps();
}

void ObstacleMemory::publish_motion(double time, const Vec2& leader, double leader_speed) {
  if (tracker_.tracks().empty() && sweep_shapes_.empty()) return;
  tracker_.publish(time, leader, leader_speed, *body_, moving_points_);
  refresh_sweeps();
}

void ObstacleMemory::refresh_sweeps() {
  // The sweeps are shapes like the recognised ones, for the planner's exact
  // tests, but indexed apart (kSweepBase + i): they are rebuilt every scan.
  sweep_shapes_.clear();
  sweep_track_.clear();
  for (std::size_t i = 0; i < tracker_.tracks().size(); ++i)
    for (b2Fixture* f : tracker_.tracks()[i].fixtures) {
      f->GetUserData().pointer = static_cast<uintptr_t>(kSweepBase + sweep_shapes_.size());
      sweep_shapes_.push_back({f, exact_shape(*f->GetShape())});
      sweep_track_.push_back(i);
    }
  near_count_ = near_next_ = 0;
  shapes_version_ = new_version();
  // The world never steps, but fixtures made and destroyed every scan leave
  // their proxies in the broadphase's move buffer until it does: a zero step
  // empties it (and solves nothing).
  world_->Step(0.0f, 0, 0);
}

bool ObstacleMemory::any_shape_within(const Vec2& c, double r) const {
  struct Cb : b2QueryCallback {
    Vec2 c;
    double r2 = 0;
    bool found = false;
    bool ReportFixture(b2Fixture* f) override {
      const b2AABB& a = f->GetAABB(0);
      const double dx = std::max({a.lowerBound.x - c.x(), 0.0, c.x() - a.upperBound.x});
      const double dy = std::max({a.lowerBound.y - c.y(), 0.0, c.y() - a.upperBound.y});
      found = dx * dx + dy * dy <= r2;
      return !found;  // false ends the query
    }
  } cb;
  cb.c = c;
  cb.r2 = r * r;
  b2AABB box;
  box.lowerBound.Set(static_cast<float>(c.x() - r), static_cast<float>(c.y() - r));
  box.upperBound.Set(static_cast<float>(c.x() + r), static_cast<float>(c.y() + r));
  world_->QueryAABB(&cb, box);
  return cb.found;
}

void ObstacleMemory::shapes_in(const b2AABB& box, std::vector<int>& out) const {
  struct Cb : b2QueryCallback {
    std::vector<int>* out;
    bool ReportFixture(b2Fixture* f) override {
      out->push_back(static_cast<int>(f->GetUserData().pointer));
      return true;
    }
  } cb;
  cb.out = &out;
  out.clear();
  world_->QueryAABB(&cb, box);
}

const std::vector<int>& ObstacleMemory::shapes_near(const b2AABB& box, float slack) const {
  for (std::size_t i = 0; i < near_count_; ++i) {
    const float* b = near_[i].box;
    if (box.lowerBound.x >= b[0] && box.lowerBound.y >= b[1] && box.upperBound.x <= b[2] &&
        box.upperBound.y <= b[3])
      return near_[i].shapes;
  }
  NearQuery& q = near_[near_next_];
  near_next_ = (near_next_ + 1) % kNearQueries;
  near_count_ = std::min(near_count_ + 1, kNearQueries);
  b2AABB grown = box;
  grown.lowerBound -= b2Vec2(slack, slack);
  grown.upperBound += b2Vec2(slack, slack);
  shapes_in(grown, q.shapes);
  q.box[0] = grown.lowerBound.x;
  q.box[1] = grown.lowerBound.y;
  q.box[2] = grown.upperBound.x;
  q.box[3] = grown.upperBound.y;
  return q.shapes;
}

}  // namespace formsim
