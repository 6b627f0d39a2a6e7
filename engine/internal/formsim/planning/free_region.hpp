// The free region (the paper's Figure 2, eqs. 5-6): the space the whole
// formation needs, in the leader's frame (x forward). It is the bounding box
// (or bounding circle) of the formation's slots grown by r + epsilon, so that
// every agent keeps epsilon from its surface to any obstacle while the
// formation stays inside. With the paper's triangle and r = 0 the rectangle is
// x = sqrt(3)/2 d + 2 eps by y = d + 2 eps, the leader at the front centre.
#pragma once

#include "formsim/control/unicycle.hpp"
#include "formsim/scene/scene.hpp"

#include <vector>

class b2Shape;
class b2Fixture;

namespace formsim {

class ObstacleMemory;

struct FreeRegion {
  using Shape = RegionShape;  // leader.free_region_shape
  Shape shape = Shape::Rectangle;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;  // rectangle, leader frame
  Vec2 centre{0, 0};                              // circle centre, leader frame
  double radius = 0;                              // circle

  // The centre of the region in the leader's frame (both shapes).
  Vec2 middle() const;
  // Outline in world coordinates at a leader pose (4 corners, or 24 samples).
  void outline(const Pose& leader, std::vector<Vec2>& out) const;
  // The region's left and right flanks at a pose, rear to front, for drawing
  // the outline of a sweep (left flanks forward, then right flanks backward).
  void append_flanks(const Pose& leader, std::vector<Vec2>& left, std::vector<Vec2>& right) const;
};

FreeRegion make_free_region(const std::vector<Vec2>& slots, double grow, FreeRegion::Shape shape);

// Which known shapes a sweep is tested against: all but `list`, or only `list`.
struct ShapeFilter {
  const std::vector<const b2Fixture*>* list = nullptr;
  bool only = false;
  // Per track (ObstacleMemory::sweep_track): its sweep is left out.
  const std::vector<char>* skip_tracks = nullptr;
  bool admits(const ObstacleMemory& memory, int index, const b2Fixture* f) const {
    return (!list && !skip_tracks) || admits_filtered(memory, index, f);  // mostly no filter
  }
  bool admits_filtered(const ObstacleMemory& memory, int index, const b2Fixture* f) const;
};

// Does the region, swept from leader pose a to leader pose b (a short move),
// stay clear of the (filtered) shapes in `memory`? A rectangle's sweep
// tests the shape a witness names first, and names in it a shape that
// blocks (polygon_overlaps in region_overlap.hpp).
bool sweep_clear(const FreeRegion& region, const Pose& a, const Pose& b,
                 const ObstacleMemory& memory, ShapeFilter filter = {}, int* witness = nullptr);

// Eq. (7)'s circles for a region: a rectangle cut into a lattice of cells at
// most `spacing` on a side, each held by the least circle about its centre;
// a circular region is its own circle.
struct Eq7Circles {
  int along = 1, across = 1;  // cells along the leader's x and y
  Vec2 first{0, 0};           // the rear right cell's centre, leader frame
  Vec2 cell{1, 1};            // a cell's size
  double radius = 0;          // each circle's
};
constexpr int kMaxEq7Cells = 64;  // along either side
// How far a turn may swing the region's farthest point between two eq. (7)
// tests of a move.
constexpr double kEq7Swing = 0.25;
Eq7Circles eq7_circles(const FreeRegion& region, double spacing);

// Eq. (7) on the sensed points alone. A point must stay `threshold` from every
// centre of the region's circles, unless it is already nearer than that at the
// decision's pose `here`: then it is held to staying out of the `hard` region,
// or of the `body` region when it is inside `hard` already, and one inside
// `body` is not held, so the formation can always move away from what it grazes.
struct Eq7Test {
  double threshold = 0;
  Eq7Circles circles;
  // The region's farthest point from the leader: how far a turn swings it.
  double reach = 0;
  Pose here;
  const FreeRegion* hard = nullptr;
  const FreeRegion* body = nullptr;
  // Remembered points nearer than this (when above the threshold) to the
  // centres at `here` are held as well: the planner's recovery.
  double hold = 0;
  // The agents' own disks (leader frame): a point inside the body region but
  // outside every disk is held to them.
  const std::vector<FreeRegion>* disks = nullptr;
};

// Eq. (7) for the region moving from its placement at leader pose a to the one
// at b (a short move): the threshold checked at both ends, the held points
// against the hull of the inner region's two placements. Straight on, the
// rectangles at the two ends hold every placement between them (a disk's
// capsule needs the threshold grown to its corners); where a turn could swing
// the region over a point, the placements between are tested too.
bool points_clear(const FreeRegion& region, const Pose& a, const Pose& b,
                  const ObstacleMemory& memory, const Eq7Test& test);

// The known shapes the region already meets at `pose`.
void overlapping_shapes(const FreeRegion& region, const Pose& pose, const ObstacleMemory& memory,
                        std::vector<const b2Fixture*>& out);

// Eq. (7): the distance from an obstacle point to the free region's centre by
// the law of cosines, from l_o (leader to obstacle), l_s (leader to the
// region's centre) and the angle theta_l2 between them.
double eq7_distance(double l_o, double l_s, double theta_l2);

// Smallest distance between the region at `pose` and any known shape within
// `upto` (returns `upto` when none), with the direction pushing the region away.
double region_distance(const FreeRegion& region, const Pose& pose, const ObstacleMemory& memory,
                       double upto, Vec2& away);

}  // namespace formsim
