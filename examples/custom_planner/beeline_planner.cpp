// A planner of one's own: straight at the goal at a share of leader.speed.
// Registered as `beeline`, scene files choose it as `leader.planner: beeline`.
#include <formsim/planning/planner_registry.hpp>

#include <cmath>
#include <memory>
#include <numbers>

namespace {

class Beeline : public formsim::LeaderPlanner {
 public:
  explicit Beeline(const formsim::PlannerSetup& s)
      : goal_(s.formation.leader.goal),
        speed_(s.option("speed_share") * s.formation.leader.speed),
        gain_(s.option("turn_gain")) {}

  formsim::PlannerCommand plan(const formsim::PlannerTick& t, formsim::PlannerView&) override {
    const formsim::Vec2 to_goal = goal_ - t.position;
    const double error =
        std::remainder(std::atan2(to_goal.y(), to_goal.x()) - t.theta, 2 * std::numbers::pi);
    return {speed_, gain_ * error};
  }

 private:
  formsim::Vec2 goal_;
  double speed_, gain_;
};

const formsim::PlannerRegistrar beeline({
    .name = "beeline",
    .help = "straight at the goal at a share of leader.speed, no avoidance",
    .options = {{"speed_share", 1.0, "the share of leader.speed it drives at", 0.0, 1.0},
                {"turn_gain", 2.0, "turn rate per radian of heading error, 1/s", 0.0}},
    .make = [](const formsim::PlannerSetup& s) { return std::make_unique<Beeline>(s); },
});

}  // namespace
