#include "formsim/sensing/obstacle_memory.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

namespace formsim {

ObstacleMemory::ObstacleMemory(int obstacles, int walls, double point_cell)
    : world_(std::make_unique<b2World>(b2Vec2(0, 0))),
      seen_obstacle_(static_cast<std::size_t>(obstacles), 0),
      seen_wall_(static_cast<std::size_t>(walls), 0),
      cell_(point_cell) {
  b2BodyDef def;
  def.type = b2_staticBody;
  body_ = world_->CreateBody(&def);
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
    body_->CreateFixture(&def);
    ++known_;
  }
  const long long kx = static_cast<long long>(std::floor(point.x() / cell_));
  const long long ky = static_cast<long long>(std::floor(point.y() / cell_));
  const long long key = (kx << 32) ^ (ky & 0xffffffffLL);
  const auto it = std::lower_bound(point_keys_.begin(), point_keys_.end(), key);
  if (it != point_keys_.end() && *it == key) return;
  point_keys_.insert(it, key);
  points_.push_back(point);
}

void ObstacleMemory::record_moving_hit(int key, const b2Shape& shape, const b2Transform& xf,
                                       const Vec2& point) {
  tracker_.observe(key, shape, xf, point);
}

void ObstacleMemory::update_motion(double time, const Vec2& leader, double leader_speed) {
  if (tracker_.tracks().empty()) return;
  tracker_.update(time, leader, leader_speed, *body_, moving_points_);
  // The world never steps, but fixtures made and destroyed every scan leave
  // their proxies in the broadphase's move buffer until it does: a zero step
  // empties it (and solves nothing).
  world_->Step(0.0f, 0, 0);
}

void ObstacleMemory::query(const b2AABB& box, std::vector<const b2Fixture*>& out) const {
  struct Cb : b2QueryCallback {
    std::vector<const b2Fixture*>* out;
    bool ReportFixture(b2Fixture* f) override {
      out->push_back(f);
      return true;
    }
  } cb;
  cb.out = &out;
  world_->QueryAABB(&cb, box);
}

}  // namespace formsim
