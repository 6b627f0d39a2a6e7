#include "formsim/planning/free_region_planner.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/planning/straight_planner.hpp"
#include "formsim/sim/simulation.hpp"

namespace formsim {

std::unique_ptr<Planner> make_planner(PlannerKind kind, const Scene& scene, const FormationEntry& f,
                                      const Formation& formation) {
  switch (kind) {
    case PlannerKind::FreeRegion:
      return std::make_unique<FreeRegionPlanner>(scene, f, formation, false);
    case PlannerKind::LeaderOnly:
      return std::make_unique<FreeRegionPlanner>(scene, f, formation, true);
    case PlannerKind::Straight:
      return std::make_unique<StraightPlanner>(f, formation);
  }
  return std::make_unique<FreeRegionPlanner>(scene, f, formation, false);
}

}  // namespace formsim
