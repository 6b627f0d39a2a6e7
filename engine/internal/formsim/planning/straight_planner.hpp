#pragma once

#include "formsim/planning/planner.hpp"

namespace formsim {

class StraightPlanner : public Planner {
 public:
  StraightPlanner(const FormationEntry& f, const Formation& formation);
  Command plan(const PlannerInput& in, PlannerView& view) override;

 private:
  Vec2 goal_;
  double speed_;
  SteeringLimits limits_;
};

}  // namespace formsim
