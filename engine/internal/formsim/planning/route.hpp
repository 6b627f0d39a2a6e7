// The route layer above Table 1 (docs/design.md §4.5): a path to the goal
// on the leader's own map, for the formation's width, whose next waypoint
// Table 1 steers at instead of the goal itself. Table 1 stays the local rule
// (and the only safety test); the route only says which way round.
//
// The map is the leader's static sensed points (unknown space is free). A
// route is planned on a grid over the scene's bounds: the clearance of each
// cell (an exact Euclidean distance transform of the cells holding points),
// then A* in which a cell is passable when the formation's bodies fit
// (`hard` half-width), and dearer the nearer it is to less than the free
// region's half-width (`soft`). The route is kept while the map agrees with
// it, replanned when something new comes close to it, and dropped while the
// straight line to the goal is clear by `soft`: in open space Table 1 heads
// for the goal itself, as without a route.
//
// A formation that may reshape (formation.reshape) is planned for twice,
// whole and reshaped; the reshaped way is taken when there is no whole one
// or it is shorter by more than the gain, and clearance_ahead() tells the
// planner how far to reshape.
//
// Recovery: when the leader has made no progress (stayed within a small
// distance) for `stall_time`, the place gets a penalty and the route is
// planned again; the formation goes round another way. When no route
// exists at all, with the goal's surroundings seen (or for `stall_time`
// together), the goal is unreachable.
#pragma once

#include "formsim/scene/scene.hpp"

#include <cstdint>
#include <vector>

namespace formsim {

class PointGrid;

struct RouteParams {
  double period = 1.0;       // s between checks of the route against the map
  double stall_time = 10.0;  // s without progress before recovery
  double sensor_range = 60;  // the goal's surroundings count as seen from this near
  int max_cells = 40000;     // the grid's cell count at most (its cell grows)
  // A formation that may shrink (formation.reshape: scale): its half-widths
  // at its smallest (0: it does not shrink), and how much longer going
  // round whole may be before the shrunk way is taken.
  double min_soft = 0, min_hard = 0;
  double reshape_gain = 0.2;
};

class Route {
 public:
  // `soft`, `hard`: half-widths of the free region and of the bodies, seen
  // from the leader's path; `look`: the farthest a waypoint is ahead.
  Route(const Scene& scene, const FormationEntry& f, double soft, double hard, double look,
        RouteParams params);

  // At a sensor update: the point Table 1 heads for (the goal itself when the
  // way there is straight and clear).
  Vec2 target(const Vec2& leader, double heading, double time, const PointGrid& map);
  bool unreachable() const { return unreachable_; }
  // The route, leader to goal, in world coordinates (empty when direct).
  const std::vector<Vec2>& path() const { return path_; }
  int plans() const { return plans_; }
  // The route is one the formation passes only shrunk.
  bool reshaping() const { return reshaping_; }
  // The least clearance of the route's cells over `distance` ahead of the
  // leader (each cell's worst case).
  double clearance_ahead(double distance) const;
  int recoveries() const { return recoveries_; }

 private:
  struct Penalty {
    Vec2 c;
    double r;
  };
  bool direct_clear(const Vec2& from, const PointGrid& map) const;
  bool still_valid(const PointGrid& map) const;
  // Plans from `from`; false when no route exists.
  bool plan(const Vec2& from, double heading, const PointGrid& map);
  // A* on the clearance grid for the half-widths hard (passable) and soft
  // (preferred); a cell's clearance counts `slack` cells more (its best case
  // at +0.71, its worst at -0.71).
  bool search(const Vec2& from, double heading, double hard, double soft, double slack);
  double length() const;  // of path_
  void distance_transform(const PointGrid& map);
  bool line_of_sight(const Vec2& a, const Vec2& b) const;
  Vec2 waypoint(const Vec2& leader);
  int cell_of(const Vec2& p) const;
  Vec2 centre(int cell) const;

  RouteParams params_;
  Vec2 goal_;
  double soft_, hard_, min_soft_, min_hard_, look_;
  bool reshaping_ = false;
  Vec2 lo_{0, 0};  // the grid's lower corner
  double cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<float> clearance_;  // per cell, at the last plan
  std::vector<int> cells_;        // the route's cells, leader to goal
  std::vector<Vec2> path_;        // their centres (the goal exactly at the end)
  std::size_t along_ = 0;         // the route's cell nearest the leader
  std::vector<Penalty> penalties_;
  double next_check_ = -1e9;
  Vec2 anchor_{0, 0};  // where the leader was when it last made progress
  double anchor_time_ = 0;
  bool anchored_ = false;
  double failing_since_ = -1;  // no route since then (-1: there is one)
  bool goal_seen_ = false;
  bool unreachable_ = false;
  int plans_ = 0, recoveries_ = 0;
  // A*'s working storage, kept between plans.
  std::vector<float> g_;
  std::vector<int> parent_;
  std::vector<std::uint8_t> closed_;
};

}  // namespace formsim
