#include "formsim/sensing/point_grid.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

namespace {
// floor() as an integer without the libm call (x86-64's baseline has no
// rounding instruction): exact wherever the cell index fits 32 bits.
std::int64_t floor_index(double x) {
  const auto i = static_cast<std::int64_t>(x);
  return static_cast<double>(i) > x ? i - 1 : i;
}
}  // namespace

PointGrid::PointGrid(double cell, double tile) : cell_(cell), tile_(tile) {
  const double ratio = tile / cell;
  if (ratio == std::floor(ratio) && ratio >= 1 && ratio * ratio <= 4096)
    side_ = static_cast<int>(ratio);
  auto power_of_two = [](double v) {
    int e = 0;
    return v > 0 && std::frexp(v, &e) == 0.5;
  };
  exact_ = side_ > 0 && power_of_two(cell) && power_of_two(tile);
  if (exact_) {
    // Multiplying by a power of two's reciprocal is exact, and flooring by a
    // power of two is an arithmetic shift: add() needs no division.
    inv_cell_ = 1.0 / cell;
    while ((1 << side_shift_) < side_) ++side_shift_;
  }
}

int PointGrid::slot_of(const Tile& t, std::int64_t cx, std::int64_t cy) const {
  if (side_ == 0) return -1;
  const std::int64_t tx = t.key >> 32;
  const std::int64_t ty = static_cast<std::int32_t>(t.key & 0xffffffffLL);
  const std::int64_t lx = cx - tx * side_, ly = cy - ty * side_;
  if (lx < 0 || ly < 0 || lx >= side_ || ly >= side_) return -1;
  return static_cast<int>(ly * side_ + lx);
}

void PointGrid::reslot(Tile& t) const {
  if (side_ == 0) return;
  t.slot.assign(static_cast<std::size_t>(side_ * side_), -1);
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    const std::int64_t cx = t.cells[i] >> 32;
    const std::int64_t cy = static_cast<std::int32_t>(t.cells[i] & 0xffffffffLL);
    const int k = slot_of(t, cx, cy);
    if (k >= 0) t.slot[static_cast<std::size_t>(k)] = static_cast<std::int16_t>(i);
  }
}

int PointGrid::add(const Vec2& p, std::uint8_t cap) {
  const std::int64_t cx = floor_index(exact_ ? p.x() * inv_cell_ : p.x() / cell_);
  const std::int64_t cy = floor_index(exact_ ? p.y() * inv_cell_ : p.y() / cell_);
  const std::int64_t cell = pack(cx, cy);
  // With power-of-two sizes both divisions are exact, and the tile's index
  // is the cell's floored by the cells a side.
  const std::int64_t key = exact_ ? pack(cx >> side_shift_, cy >> side_shift_)
                                  : pack(floor_index(p.x() / tile_), floor_index(p.y() / tile_));
  // Consecutive points mostly fall in the same tile: spare the hash lookup.
  bool fresh = false;
  if (key != last_key_ || last_index_ < 0) {
    auto [it, added] = index_.try_emplace(key, static_cast<int>(tiles_.size()));
    fresh = added;
    last_key_ = key;
    last_index_ = it->second;
  }
  const int index = last_index_;
  if (fresh) {
    tiles_.emplace_back();
    tiles_.back().key = key;
    // A tile holds at most one point a cell: room for them all at once.
    if (side_ > 0) {
      const auto cells = static_cast<std::size_t>(side_ * side_);
      tiles_.back().pts.reserve(cells);
      tiles_.back().cells.reserve(cells);
      tiles_.back().evidence.reserve(cells);
    }
  }
  Tile& t = tiles_[static_cast<std::size_t>(index)];
  if (fresh) reslot(t);
  const int k = slot_of(t, cx, cy);
  if (k >= 0) {
    // A cell's slot says at once whether it holds a point.
    const int i = t.slot[static_cast<std::size_t>(k)];
    if (i >= 0) {
      if (t.evidence[static_cast<std::size_t>(i)] < cap) ++t.evidence[static_cast<std::size_t>(i)];
      return -1;
    }
    t.slot[static_cast<std::size_t>(k)] = static_cast<std::int16_t>(t.pts.size());
  } else {
    for (std::size_t i = 0; i < t.cells.size(); ++i)
      if (t.cells[i] == cell) {
        if (t.evidence[i] < cap) ++t.evidence[i];
        return -1;
      }
  }
  t.pts.push_back(p);
  t.cells.push_back(cell);
  t.evidence.push_back(1);
  if (t.pts.size() == 1) t.lo = t.hi = p;
  t.lo = t.lo.cwiseMin(p);
  t.hi = t.hi.cwiseMax(p);
  ++count_;
  ++version_;
  return index;
}

void PointGrid::weaken(Tile& t, std::size_t i) {
  if (--t.evidence[i] > 0) return;
  t.pts.erase(t.pts.begin() + static_cast<std::ptrdiff_t>(i));
  t.cells.erase(t.cells.begin() + static_cast<std::ptrdiff_t>(i));
  t.evidence.erase(t.evidence.begin() + static_cast<std::ptrdiff_t>(i));
  reslot(t);  // the later points moved down one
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
