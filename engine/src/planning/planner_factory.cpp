#include "formsim/planning/planner.hpp"
#include "formsim/planning/free_region_planner.hpp"
#include "formsim/planning/straight_planner.hpp"
#include "formsim/sim/simulation.hpp"

#include <stdexcept>

namespace formsim {

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"free_region", "leader_only", "straight"};
  return names;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const Scene& scene,
                                      const Formation& formation) {
  if (name == "straight") return std::make_unique<StraightPlanner>(scene, formation);
  if (name == "free_region") return std::make_unique<FreeRegionPlanner>(scene, formation, false);
  if (name == "leader_only") return std::make_unique<FreeRegionPlanner>(scene, formation, true);
  throw std::invalid_argument("unknown planner '" + name +
                              "' (expected free_region, leader_only or straight)");
}

}  // namespace formsim
