#include "formsim/planning/planner.hpp"
#include "formsim/planning/straight_planner.hpp"

#include <stdexcept>

namespace formsim {

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"free_region", "leader_only", "straight"};
  return names;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const Scene& scene,
                                      const Formation& /*formation*/) {
  if (name == "straight") return std::make_unique<StraightPlanner>(scene);
  // free_region and leader_only arrive with the sensing leader (issue 3);
  // until then they drive straight.
  if (name == "free_region" || name == "leader_only") return std::make_unique<StraightPlanner>(scene);
  throw std::invalid_argument("unknown planner '" + name +
                              "' (expected free_region, leader_only or straight)");
}

}  // namespace formsim
