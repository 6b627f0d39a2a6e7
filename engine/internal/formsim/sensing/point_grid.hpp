// The leader's sensed points, de-duplicated on a grid of `cell` and kept in
// square tiles of `tile`: each point carries an evidence count (hits in its
// cell, capped) that rays seeing through it lower, and a point whose
// evidence runs out is forgotten. A tile is the unit the points sensor model
// turns into a shape (point_map.cpp), and the unit of spatial queries.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace formsim {

class PointGrid {
 public:
  struct Tile {
    std::int64_t key = 0;
    std::vector<Vec2> pts;
    std::vector<std::int64_t> cells;     // pts[i]'s cell
    std::vector<std::uint8_t> evidence;  // pts[i]'s
    std::vector<std::int16_t> slot;      // per cell of the tile: its point's index, or -1
    Vec2 lo{0, 0}, hi{0, 0};             // bounds of pts (when not empty)
    int shape = -1;                      // the memory's shape slot for it (points model)
    bool dirty = false;                  // its shape must be made again (point_map.cpp)
  };

  PointGrid(double cell, double tile);

  // Adds p; when its cell holds a point already, that point's evidence grows
  // (up to `cap`) instead. Returns the index of p's tile when p was new, else -1.
  int add(const Vec2& p, std::uint8_t cap = 3);
  // Lowers the evidence of point i of `tile`; forgets it at zero.
  void weaken(Tile& tile, std::size_t i);
  // Forgets every point within r of c.
  void forget_within(const Vec2& c, double r);

  // Calls f(const Vec2&) for every point of the tiles within r of c (and
  // maybe a few further).
  template <class F>
  void for_each_near(const Vec2& c, double r, F&& f) const {
    for (const Tile& t : tiles_) {
      if (t.pts.empty() || c.x() + r < t.lo.x() || c.x() - r > t.hi.x() || c.y() + r < t.lo.y() ||
          c.y() - r > t.hi.y())
        continue;
      for (const Vec2& p : t.pts) f(p);
    }
  }

  std::vector<Tile>& tiles() { return tiles_; }
  const std::vector<Tile>& tiles() const { return tiles_; }
  double tile_size() const { return tile_; }
  std::size_t size() const { return count_; }
  // Every point, for drawing; rebuilt after a change.
  const std::vector<Vec2>& all() const;
  // Changes with every point added or forgotten.
  std::uint64_t version() const { return version_; }

 private:
  static std::int64_t pack(std::int64_t x, std::int64_t y) {
    return (x << 32) ^ (y & 0xffffffffLL);
  }
  void bound(Tile& t);
  // The index of `cell` within its tile's `slot`, or -1 when the tile is not
  // a whole number of cells (then the cells are searched).
  int slot_of(const Tile& t, std::int64_t cx, std::int64_t cy) const;
  void reslot(Tile& t) const;
  double cell_, tile_;
  int side_ = 0;         // cells along a tile's side, 0 when not whole
  bool exact_ = false;   // cell and tile are powers of two: a tile index from the cell's
  double inv_cell_ = 0;  // 1 / cell, when exact_
  int side_shift_ = 0;   // log2(side_), when exact_
  std::vector<Tile> tiles_;
  std::unordered_map<std::int64_t, int> index_;  // tile key -> tiles_ index
  std::int64_t last_key_ = 0;                    // add()'s last tile, and its index
  int last_index_ = -1;
  std::size_t count_ = 0;
  std::uint64_t version_ = 0;
  mutable std::vector<Vec2> all_;
  mutable std::uint64_t all_version_ = ~0ull;
};

}  // namespace formsim
