// The leader's planners, by name. Every planner, shipped or a program's own,
// is one entry here: its name (the scene's leader.planner), a one-line help,
// its options (leader.planner_options) and how to make it. The scene loader,
// --planner, compare, the editor, the Python module and the docs' tests all
// read this list, so a planner is added by registering it, in one file
// (docs/planners.md).
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace formsim {

// One number a planner reads from leader.planner_options.
// Every member has an initialiser, so that designated initialisers may leave
// any out without -Wmissing-field-initializers.
struct PlannerOption {
  std::string name{};
  double default_value = 0;
  std::string help{};  // one line
  // The valid values, inclusive: the loader refuses others.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

// What a planner reads every step.
struct PlannerTick {
  double time = 0;      // s
  double dt = 0;        // s
  Vec2 position{0, 0};  // the leader's
  double theta = 0;     // rad, its heading
  double v = 0, w = 0;  // its last command
  // With PlannerInfo::uses_sensor: the points the leader's range sensor has
  // mapped (world frame), and whether a scan changed them this step; else
  // null and false.
  const std::vector<Vec2>* sensed_points = nullptr;
  bool scanned = false;
};

// The leader's command: forward speed and turn rate (rad/s), saturated
// afterwards by formation.max_speed, max_turn_rate_deg and the accelerations.
struct PlannerCommand {
  double v = 0, w = 0;
};

// A planner: one per formation and run, asked once per step.
class LeaderPlanner {
 public:
  virtual ~LeaderPlanner() = default;
  // `view` is what the overlays draw (its step, regions, headings), empty
  // unless the planner fills it.
  virtual PlannerCommand plan(const PlannerTick& tick, PlannerView& view) = 0;
};

// What a planner is made from.
struct PlannerSetup {
  const Scene& scene;
  const FormationEntry& formation;  // its agents, leader block and parameters
  // Every registered option: the scene's leader.planner_options value, else
  // its default.
  std::map<std::string, double> options;
  // options.at(name), with a message naming the option.
  double option(const std::string& name) const;
};

struct PlannerInfo {
  std::string name{};  // lowercase letters, digits and '_'
  std::string help{};  // one line
  std::vector<PlannerOption> options{};
  bool uses_sensor = false;  // it gets the leader's range sensor (PlannerTick::sensed_points)
  // Null only for the shipped planners, which the engine builds itself.
  std::function<std::unique_ptr<LeaderPlanner>(const PlannerSetup&)> make{};
};

// Adds a planner after those registered before it. Throws
// std::invalid_argument for a bad or taken name, a missing factory, a
// duplicate option or a default outside its range.
void register_planner(PlannerInfo info);

// Registers a planner when the program starts: a namespace-scope
//   const formsim::PlannerRegistrar r({.name = ..., .make = ...});
// in an executable's own source file (a static library's object that nothing
// else references may never be linked). A bad entry ends the program with
// one line on stderr.
struct PlannerRegistrar {
  explicit PlannerRegistrar(PlannerInfo info);
};

// The registered planners' names, in order: the shipped ones (free_region,
// leader_only, straight) first, then in registration order.
std::vector<std::string> planner_names();
// The entry of `name`, or null. It stays valid for the program's life.
const PlannerInfo* find_planner(std::string_view name);
// The names joined: "a, b, c", or "a, b or c" with last_separator " or ".
std::string planner_list(std::string_view separator = ", ", std::string_view last_separator = ", ");
// "unknown planner 'x' (did you mean 'y'?) (registered: a, b, c)": one line
// for every place that checks a planner's name.
std::string unknown_planner_message(const std::string& name);

// "" when `value` is a valid value of option `name` of `info`; else what
// is wrong, one line (with the nearest option's name for a misspelt one).
std::string planner_option_problem(const PlannerInfo& info, const std::string& name, double value);

// Every option of `info` with the value `given` sets, else its default.
// Throws std::invalid_argument with planner_option_problem's line.
std::map<std::string, double> resolve_planner_options(const PlannerInfo& info,
                                                      const std::map<std::string, double>& given);

}  // namespace formsim
