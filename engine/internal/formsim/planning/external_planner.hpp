// The leader's commands from outside the engine (SimOptions::external: the
// Python module's planners). The command holds until the next one; the
// formation run saturates it like any planner's, and the leader's sensor
// still scans, so its memory and the frame's sensed points are there to
// plan with.
#pragma once

#include "formsim/planning/planner.hpp"

namespace formsim {

class ExternalPlanner : public Planner {
 public:
  bool uses_sensor() const override { return true; }
  Command plan(const PlannerInput&, PlannerView& view) override {
    view.step = TableStep::GoToDestination;
    return command_;
  }
  void set_command(Command u) { command_ = u; }

 private:
  Command command_{0, 0};
};

}  // namespace formsim
