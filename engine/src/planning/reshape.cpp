// FreeRegionPlanner's regions about its slots, whole or reshaped
// (formation.reshape, docs/design.md §4.6): the reshaped slots, how far to
// blend toward them, and the blend's ramp.
#include "formsim/planning/free_region_planner.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include "free_region_margins.hpp"

#include <algorithm>
#include <cmath>

namespace formsim {

namespace {
using namespace margins;
// formation.reshape: the blend toward the reshaped formation changes by at
// most this a second, and leaves this much room in a passage.
constexpr double kReshapeRate = 0.15;
constexpr double kReshapeMargin = 0.5;
}  // namespace

void FreeRegionPlanner::build_regions(double beta) {
  regions_beta_ = beta;
  const std::vector<Vec2> pts = slots_at(beta);
  auto grown = [&](double grow) { return make_free_region(pts, grow, shape_); };
  region_ = grown(grow_);
  hard_region_ = grown(hard_grow_);
  body_region_ = grown(body_grow_);
  touch_region_ = grown(grow_ + kTouch);
  switch_region_ = grown(grow_ + kSwitchMargin);
  recover_region_ = grown(grow_ + kRecoverReach);
  slot_disks_.clear();
  for (const Vec2& s : pts)
    slot_disks_.push_back(make_free_region({s}, body_grow_, FreeRegion::Shape::Circle));
  // The farthest any tested region reaches from the leader (the switch region
  // is the largest), plus the margin Box2D's fat AABBs already give.
  std::vector<Vec2> corners;
  switch_region_.outline({Vec2(0, 0), 0}, corners);
  reach_ = 0;
  for (const Vec2& q : corners) reach_ = std::max(reach_, q.norm());
  reach_ += 0.5;
  // A turn in place swings the region's far corners round the leader, past
  // the recovery's reach beyond the region's near edges: a deep recovery
  // reaches as far as the region's farthest corner from the leader (the
  // region so grown holds the disk the turn sweeps).
  corners.clear();
  region_.outline({Vec2(0, 0), 0}, corners);
  deep_reach_ = kRecoverReach;
  for (const Vec2& q : corners) deep_reach_ = std::max(deep_reach_, q.norm());
  deep_region_ = grown(grow_ + deep_reach_);
  region_length_ =
      region_.shape == FreeRegion::Shape::Circle ? 2 * region_.radius : region_.xmax - region_.xmin;
  paper_threshold_ = eq7_threshold(region_);
  paper_switch_threshold_ = paper_threshold_ + kSwitchMargin;
  eq7_.threshold = paper_threshold_;
  eq7_.circles = eq7_circles(region_, params_.segment);
  region_.outline({Vec2(0, 0), 0}, corners);
  eq7_.reach = 0;
  for (const Vec2& q : corners) eq7_.reach = std::max(eq7_.reach, q.norm());
}

double FreeRegionPlanner::eq7_threshold(const FreeRegion& r) const {
  // The paper's d + 2 eps about the region's one centre is half again as wide
  // as the region needs, and shuts goals and gaps the formation fits through.
  // Eq. (7) is measured instead to the centres of a lattice of cells over the
  // region, each circle the least that holds its cell (docs/design.md §4).
  // A disk's straight sweep is a capsule, held by the two ends' disks grown
  // to its corners.
  const Eq7Circles c = eq7_circles(r, params_.segment);
  return r.shape == FreeRegion::Shape::Circle ? std::hypot(c.radius, 0.5 * params_.segment)
                                              : c.radius;
}

std::vector<Vec2> FreeRegionPlanner::reshaped_slots(const FormationSpec& f,
                                                    const std::vector<Vec2>& slots) {
  const double d = f.min_spacing_or_default();
  if (f.reshape == ReshapeKind::Scale) {
    std::vector<Vec2> out = slots;
    for (Vec2& q : out) q *= std::min(1.0, d / f.spacing);
    return out;
  }
  // column: each follower d behind the one ahead, in the order they stand
  // from front to back (left before right when abreast), so that none
  // crosses another's way to its place.
  std::vector<std::size_t> order;
  for (std::size_t i = 1; i < slots.size(); ++i) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return slots[a].x() != slots[b].x() ? slots[a].x() > slots[b].x() : slots[a].y() > slots[b].y();
  });
  std::vector<Vec2> out(slots.size(), Vec2(0, 0));
  for (std::size_t k = 0; k < order.size(); ++k)
    out[order[k]] = Vec2(-d * static_cast<double>(k + 1), 0);
  return out;
}

std::vector<Vec2> FreeRegionPlanner::slots_at(double beta) const {
  std::vector<Vec2> pts = slots_;
  if (beta > 0)
    for (std::size_t i = 0; i < pts.size(); ++i)
      pts[i] = (1 - beta) * slots_[i] + beta * reshaped_[i];
  return pts;
}

void FreeRegionPlanner::choose_reshape(const Situation& at) {
  // formation.reshape. Reshape as far as the narrowest stretch of a route the
  // formation passes only reshaped needs; return toward the whole shape once
  // the route ahead is wide again, and only as far as the region for it
  // meets nothing here (the followers may still be in the passage behind).
  double want = 0.0;
  if (route_->reshaping() && lateral_whole_ > lateral_reshaped_) {
    const double room = route_->clearance_ahead(2 * at.look) - grow_ - kReshapeMargin;
    want = std::clamp((lateral_whole_ - room) / (lateral_whole_ - lateral_reshaped_), 0.0, 1.0);
  }
  target_beta_ = want;
  restore_allowed_ = false;
  if (want < beta_) {
    const double next = std::max(want, beta_ - kReshapeRate * 1.0);
    std::vector<const b2Fixture*> met;
    overlapping_shapes(make_free_region(slots_at(next), grow_, shape_), at.here, at.memory, met);
    restore_allowed_ = met.empty();
  }
}

void FreeRegionPlanner::ramp_reshape(double dt) {
  // The commanded shape moves toward the chosen blend at kReshapeRate.
  const double before = beta_;
  if (target_beta_ > beta_)
    beta_ = std::min(target_beta_, beta_ + kReshapeRate * dt);
  else if (target_beta_ < beta_ && restore_allowed_)
    beta_ = std::max(target_beta_, beta_ - kReshapeRate * dt);
  beta_rate_ = dt > 0 ? (beta_ - before) / dt : 0.0;
  // While the formation narrows, Table 1 already tests the shape it is
  // narrowing to: the followers fall in on the way to the passage, and a
  // region of the shape they leave would turn the leader away from it.
  const double regions = std::max(beta_, target_beta_);
  if (std::abs(regions - regions_beta_) >= 0.02 ||
      ((regions == 0 || regions == 1) && regions_beta_ != regions))
    build_regions(regions);
}

}  // namespace formsim
