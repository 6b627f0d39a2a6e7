// One formation of a run (simulation.cpp): its controllers, planner,
// sensor, memory and metrics, and its share of each step's commands.
#pragma once

#include "formsim/control/formation.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/planning/external_planner.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/point_map.hpp"
#include "formsim/sensing/range_sensor.hpp"
#include "formsim/sim/metrics_accumulator.hpp"
#include "formsim/sim/rng.hpp"

#include <algorithm>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace formsim {

// The predicted sweeps of what moves, for the overlays.
inline void copy_sweeps(const ObstacleMemory& memory, std::vector<std::vector<Vec2>>& out) {
  const auto& tracks = memory.motion().tracks();
  out.resize(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) out[i] = tracks[i].outline;
}

// One formation: its own controllers, planner, sensor, memory and metrics,
// built from its entry and the scene's shared parts, driving the physics
// world's agents [first, first + size). The scene outlives the run.
struct FormationRun {
  const Scene& scene;
  const FormationEntry& entry;
  int first;
  Formation formation;
  std::unique_ptr<Planner> planner;
  std::unique_ptr<RangeSensor> sensor;  // the leader's, for sensing planners only
  std::unique_ptr<ObstacleMemory> memory;
  std::unique_ptr<PointMap> point_map;  // the points sensor model's mapping
  Scan scan;
  std::uint64_t shown_points = ~0ull;  // the memory's point version the view holds
  MetricsAccumulator metrics;
  std::vector<UnicycleState> states;
  std::vector<char> saturated;
  std::vector<ContactEvent> contacts;  // of the last step, those of its agents
  bool unreachable = false;            // the planner found no route to the goal
  const PhysicsWorld* physics_;
  ExternalPlanner* external = nullptr;  // the planner, when it is the caller's commands

  // `planner_name` none: the caller's commands (ExternalPlanner).
  FormationRun(const Scene& s, std::size_t k, int first_agent,
               const std::optional<std::string>& planner_name, const PhysicsWorld& physics,
               PlannerView& view_out)
      : scene(s),
        entry(s.formations[k]),
        first(first_agent),
        formation(entry),
        planner(planner_name ? make_planner(*planner_name, scene, entry, formation)
                             : std::make_unique<ExternalPlanner>()),
        metrics(scene, entry, formation, physics, first_agent),
        physics_(&physics) {
    if (planner->uses_sensor()) {
      sensor = std::make_unique<RangeSensor>(entry.leader.sensor, scene.time.dt,
                                             stream_seed(scene.time.seed, k == 0 ? 1 : 200 + k));
      sensor->set_own_agents(first, static_cast<int>(entry.agents.size()));
      memory = std::make_unique<ObstacleMemory>(static_cast<int>(scene.obstacles.size()),
                                                scene.bounds ? 4 : 0);
      if (entry.leader.sensor.model == SensorModel::Points)
        point_map = std::make_unique<PointMap>(*memory, entry.leader.sensor.noise);
      // The frame's copies of the scan and of the memory, sized once.
      view_out.last_scan.reserve(static_cast<std::size_t>(entry.leader.sensor.rays));
      view_out.sensed_points.reserve(ObstacleMemory::kPointReserve);
    }
    if (!planner_name) external = static_cast<ExternalPlanner*>(planner.get());
    states.resize(entry.agents.size());
    saturated.assign(entry.agents.size(), 0);
  }

  // The leader's command moves from the last one by at most the scene's
  // accelerations allow (formation.max_accel, max_turn_accel_deg).
  Command last_lead{0, 0};
  void limit_change(Command& u, double dt) {
    const FormationSpec& f = entry.formation;
    const double accel = leader_accel(f, external != nullptr);
    const double turn_accel = leader_turn_accel_deg(f, external != nullptr);
    if (accel > 0) {
      const double dv = accel * dt;
      u.v = std::clamp(u.v, last_lead.v - dv, last_lead.v + dv);
    }
    if (turn_accel > 0) {
      const double dw = turn_accel * std::numbers::pi / 180.0 * dt;
      u.w = std::clamp(u.w, last_lead.w - dw, last_lead.w + dw);
    }
    last_lead = u;
  }

  // The commanded shape at the leader's pose, while it is reshaped.
  void show_commanded_shape(PlannerView& view) const {
    view.commanded_slots.clear();
    if (formation.reshape() <= 0) return;
    const Vec2 u = heading(states[0].theta);
    for (const Vec2& q : formation.slots())
      view.commanded_slots.push_back(states[0].p + q.x() * u + q.y() * Vec2(-u.y(), u.x()));
  }

  bool owns(int agent) const {
    return agent >= first && agent < first + static_cast<int>(entry.agents.size());
  }

  // Sense and plan (leader), then the followers in graph order (docs/design.md §3).
  // An arrived formation stops where it is and waits for the others.
  bool done() const { return unreachable || metrics.reached_goal(); }

  void command(std::uint64_t step, double time, double dt, bool overlays, PlannerView& view) {
    if (done()) {
      for (UnicycleState& s : states) s.v = s.w = 0;
      std::fill(saturated.begin(), saturated.end(), 0);
      return;
    }
    PlannerInput in;
    in.time = time;
    in.dt = dt;
    in.leader = states[0];
    in.agents = &states;
    if (sensor && sensor->due(step)) {
      sensor->cast(*physics_, {states[0].p, states[0].theta}, time, scan);
      if (point_map) {
        point_map->integrate(scan, entry.leader.speed);
        point_map->last_returns(view.last_scan);
      } else {
        sensor->reveal(*memory, view.last_scan);
        memory->update_motion(time, states[0].p, entry.leader.speed);
      }
      if (overlays) {
        copy_sweeps(*memory, view.moving_sweeps);
        if (memory->grid().version() != shown_points) {
          view.sensed_points = memory->points();
          shown_points = memory->grid().version();
        }
      }
      in.scanned = true;
    }
    in.memory = memory.get();
    in.overlays = overlays;
    Command lead = planner->plan(in, view);
    if (view.unreachable) {
      // No route: the formation stops where it is and the run ends early.
      unreachable = true;
      lead = {0, 0};
    }
    saturated[0] = saturate(lead, entry.formation.max_speed,
                            entry.formation.max_turn_rate_deg * std::numbers::pi / 180.0)
                       ? 1
                       : 0;
    limit_change(lead, dt);
    states[0].v = lead.v;
    states[0].w = lead.w;
    if (const std::vector<Vec2>* target = planner->reshape_target())
      formation.set_reshape(*target, planner->reshape(), planner->reshape_rate());
    formation.command_followers(states, saturated);
  }
};

}  // namespace formsim
