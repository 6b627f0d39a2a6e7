// The fixed-step simulation loop: sense, plan, control, physics, metrics.
// Observers are called before and after every step and on every contact, in
// the manner of Flatland's model plugins.
#pragma once

#include "formsim/sim/frame.hpp"
#include "formsim/sim/metrics.hpp"

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace formsim {

class Simulation;

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void before_step(const Simulation&) {}
  virtual void after_step(const Simulation&, const Frame&) {}
  virtual void on_contact(const Simulation&, const ContactEvent&) {}
};

struct SimOptions {
  // A registered planner (planning/planner_registry.hpp) for every leader;
  // none: each scene's leader.planner. The scene's leader.planner_options
  // apply to its own planner only: another runs with its defaults. The
  // constructor throws std::invalid_argument for a name not registered.
  std::optional<std::string> planner;
  // Fill the frame's drawing aids: the planners' free and swept regions, the
  // sensed points and the predicted sweeps of what moves. A run that draws
  // nothing (metrics, trace, sweeps) turns them off and skips their cost.
  bool overlays = true;
  // Every leader takes its commands from command() instead of a planner (a
  // planner outside the engine, such as one written in Python); the
  // followers still drive by their own laws. planner_name() is "external".
  bool external = false;
};

class Simulation {
 public:
  // The scene must be valid (validate_scene).
  explicit Simulation(Scene scene, SimOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // One fixed step of scene.time.dt. Throws NumericalError on NaN/inf state.
  void step();
  // Steps until finished().
  void run();
  // The goal is reached or the time limit is over.
  bool finished() const;

  const Scene& scene() const;
  const std::string& planner_name() const;
  const Frame& frame() const;  // state after the last step (or the start)
  Metrics metrics() const;     // wall_time_s is the caller's to fill
  // Smallest agent-surface to obstacle-surface distance right now (a
  // broadphase query per agent: for observers that sample it, not per step).
  double clearance_now() const;

  void add_observer(StepObserver* observer);  // not owned

  // With SimOptions::external: the command of the leader `leader_id`, held
  // until the next call, saturated as a planner's (max_speed,
  // max_turn_rate_deg, the accelerations). Throws std::invalid_argument for
  // an id that is no leader, std::logic_error without external.
  void command(const std::string& leader_id, double v, double w);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace formsim
