// The shipped planners' entries in the planner registry: a planner of the
// engine's own is added here, with its name, help, options and factory.
#include "formsim/planning/free_region_planner.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/planning/straight_planner.hpp"

namespace formsim {

std::vector<EnginePlanner> shipped_planners() {
  std::vector<EnginePlanner> out;
  out.push_back({{.name = "free_region",
                  .help = "Table 1: the formation's free region steers the leader",
                  .uses_sensor = true},
                 [](const PlannerSetup& s, const Formation& formation) -> std::unique_ptr<Planner> {
                   return std::make_unique<FreeRegionPlanner>(s.scene, s.formation, formation,
                                                              false);
                 }});
  out.push_back({{.name = "leader_only",
                  .help = "Table 1 with the region shrunk to the leader (Figure 5)",
                  .uses_sensor = true},
                 [](const PlannerSetup& s, const Formation& formation) -> std::unique_ptr<Planner> {
                   return std::make_unique<FreeRegionPlanner>(s.scene, s.formation, formation,
                                                              true);
                 }});
  out.push_back({{.name = "straight", .help = "straight at the goal, no avoidance"},
                 [](const PlannerSetup& s, const Formation& formation) -> std::unique_ptr<Planner> {
                   return std::make_unique<StraightPlanner>(s.formation, formation);
                 }});
  return out;
}

}  // namespace formsim
