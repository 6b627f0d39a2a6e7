// The points sensor model's mapping: scans in, the leader's obstacle map out.
// Nothing about an obstacle reaches it but the rays' returns (scan.hpp).
//
// Each scan:
//  1. Its returns are grouped into clusters of consecutive close returns.
//  2. A cluster is a moving thing when it matches a track's prediction, or
//     when most of its returns lie where an earlier scan's rays passed
//     freely (something came there); such clusters go to the tracker
//     (point_tracker.hpp). Every other return is static.
//  3. Static returns go to the memory's point grid, each with a point
//     `shadow` behind it (an obstacle is assumed at least that deep, since
//     its back side is unseen), and the gap between two consecutive static
//     returns closer than `link` is filled (a surface, not two posts).
//  4. When the two rays either side of a remembered point both return
//     beyond it, they saw through it: its evidence drops, and a point with
//     none left is forgotten.
//  5. Each grid tile whose points changed becomes one shape for the planner:
//     the smallest rectangle around its points (over the hull's edge
//     directions), with a skin of `skin`.
#pragma once

#include "formsim/sensing/point_tracker.hpp"
#include "formsim/sensing/scan.hpp"

#include <deque>
#include <limits>
#include <vector>

namespace formsim {

class ObstacleMemory;

struct PointMapParams {
  double link = 3.0;          // consecutive static returns closer than this are one surface
  double shadow = 0.5;        // assumed depth behind every return
  double skin = 0.25;         // around each tile's rectangle
  double lag = 0.5;           // s: how old the scan is that free space is read from
  double erase_period = 0.0;  // s between see-through passes
  double max_hidden = 5.0;  // two rays farther apart than this at a point may hide something there
  double max_mover = 20.0;  // a cluster wider than this is never a moving thing
};

class PointMap {
 public:
  // `range_sigma` is the sensor's range noise (margins grow with it).
  PointMap(ObstacleMemory& memory, double range_sigma, PointMapParams params = {});

  // Maps `scan`; the leader cruises at `leader_speed` (for the movers' sweeps).
  void integrate(const Scan& scan, double leader_speed);

  const PointTracker& tracker() const { return tracker_; }
  // The last scan's returns, world frame, in ray order: Scan::point of each
  // ray that returned, as integrate() has already computed them.
  void last_returns(std::vector<Vec2>& out) const;

 private:
  // Did the rays of `s` either side of p both go on past it? Not when they
  // return short of `over` (reach_over's bound for where p lies).
  bool passed(const Scan& s, const Vec2& p,
              double over = std::numeric_limits<double>::infinity()) const;
  // False only when passed() is: no ray pair of the sectors within a small
  // bound of a cheap bearing of p (offset d from the origin) both reach
  // `beyond`. The exact bearing's sector is among them.
  bool maybe_passed(const Scan& s, const Vec2& d, double beyond) const;
  // The farthest that both rays of any pair around the box [lo, hi] reach:
  // no point in it is passed by rays returning shorter (infinite when the
  // box is about the origin).
  double reach_over(const Scan& s, const Vec2& lo, const Vec2& hi) const;
  bool was_free(const Vec2& p) const;  // passed() by the lagged scan
  void add_static(const Vec2& p);
  void see_through(const Scan& scan);
  void rebuild_shapes();

  ObstacleMemory& memory_;
  PointMapParams params_;
  double margin_;  // range margin: a return this much beyond a point passed it
  bool exact_;     // no range noise
  PointTracker tracker_;
  std::deque<Scan> past_;  // recent scans, oldest first
  double last_erase_ = -1e9;
  // Per grid tile (by index): the rectangle its shape is, to tell whether a
  // new point lies inside it already.
  struct Box {
    Vec2 c{0, 0}, u{1, 0};
    double hx = 0, hy = 0;
    bool valid = false;
  };
  std::vector<Box> boxes_;
  std::vector<Cluster> clusters_;
  std::vector<int> cluster_of_;  // per ray: its cluster, or -1
  std::vector<Vec2> returns_;
  std::vector<Vec2> dirs_;  // per returning ray: its unit direction
  std::vector<Vec2> settled_;
  // Per-scan working storage, kept to spare the allocations.
  std::vector<int> free_count_;  // per cluster: returns where the lagged scan saw free space
  std::vector<char> moving_;     // per cluster
  std::vector<Cluster> movers_;
  std::vector<Scan> spare_;
  std::vector<Vec2> hull_, hull_scratch_;  // a tile's hull, and its sorted points
};

}  // namespace formsim
