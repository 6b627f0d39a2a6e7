#include "formsim/sensing/point_grid.hpp"

#include <algorithm>

namespace formsim {

PointGrid::PointGrid(double cell, double tile) : cell_(cell), tile_(tile) {}

int PointGrid::add(const Vec2& p, std::uint8_t cap) {
  const std::int64_t cx = static_cast<std::int64_t>(std::floor(p.x() / cell_));
  const std::int64_t cy = static_cast<std::int64_t>(std::floor(p.y() / cell_));
  const std::int64_t cell = pack(cx, cy);
  const std::int64_t key = pack(static_cast<std::int64_t>(std::floor(p.x() / tile_)),
                                static_cast<std::int64_t>(std::floor(p.y() / tile_)));
  auto [it, fresh] = index_.try_emplace(key, static_cast<int>(tiles_.size()));
  if (fresh) {
    tiles_.emplace_back();
    tiles_.back().key = key;
  }
  Tile& t = tiles_[static_cast<std::size_t>(it->second)];
  for (std::size_t i = 0; i < t.cells.size(); ++i)
    if (t.cells[i] == cell) {
      if (t.evidence[i] < cap) ++t.evidence[i];
      return -1;
    }
  t.pts.push_back(p);
  t.cells.push_back(cell);
  t.evidence.push_back(1);
  if (t.pts.size() == 1) t.lo = t.hi = p;
  t.lo = t.lo.cwiseMin(p);
  t.hi = t.hi.cwiseMax(p);
  ++count_;
  ++version_;
  return it->second;
}

void PointGrid::weaken(Tile& t, std::size_t i) {
  if (--t.evidence[i] > 0) return;
  t.pts.erase(t.pts.begin() + static_cast<std::ptrdiff_t>(i));
  t.cells.erase(t.cells.begin() + static_cast<std::ptrdiff_t>(i));
  t.evidence.erase(t.evidence.begin() + static_cast<std::ptrdiff_t>(i));
  bound(t);
  t.dirty = true;
  --count_;
  ++version_;
}

void PointGrid::forget_within(const Vec2& c, double r) {
  for (Tile& t : tiles_) {
    if (t.pts.empty() || c.x() + r < t.lo.x() || c.x() - r > t.hi.x() || c.y() + r < t.lo.y() ||
        c.y() - r > t.hi.y())
      continue;
    for (std::size_t i = t.pts.size(); i-- > 0;)
      if ((t.pts[i] - c).norm() <= r) {
        t.evidence[i] = 1;
        weaken(t, i);
      }
  }
}

void PointGrid::bound(Tile& t) {
  if (t.pts.empty()) return;
  t.lo = t.hi = t.pts.front();
  for (const Vec2& p : t.pts) {
    t.lo = t.lo.cwiseMin(p);
    t.hi = t.hi.cwiseMax(p);
  }
}

const std::vector<Vec2>& PointGrid::all() const {
  if (all_version_ != version_) {
    all_.clear();
    all_.reserve(count_);
    for (const Tile& t : tiles_) all_.insert(all_.end(), t.pts.begin(), t.pts.end());
    all_version_ = version_;
  }
  return all_;
}

}  // namespace formsim
