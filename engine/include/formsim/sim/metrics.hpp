// Run metrics (docs/design.md §5), accumulated step by step.
#pragma once

#include "formsim/scene/vocabulary.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace formsim {

// One formation's share of a run: the figures of Metrics that
// belong to a formation, its contacts being those its agents took part in.
struct FormationMetrics {
  std::string leader;  // the leader's id, naming the formation
  bool reached_goal = false;
  std::string outcome = to_string(Outcome::TimedOut);  // as Metrics::outcome
  std::optional<double> time_to_goal;
  double path_length = 0;
  double formation_error_rms = 0;
  double formation_error_max = 0;
  int contacts = 0;
  double omega_tv_per_s = 0;            // as Metrics'
  double omega_sign_changes_per_s = 0;  // as Metrics'
  double longest_stall = 0;             // as Metrics'
};

struct Metrics {
  std::string scene;
  std::string planner;
  std::uint64_t seed = 0;
  std::uint64_t steps = 0;
  double sim_time = 0;
  int contacts = 0;  // agent-obstacle plus agent-agent, begun
  int contacts_agent_obstacle = 0;
  int contacts_agent_agent = 0;
  bool reached_goal = false;
  // reached; unreachable (the leader's map admits no route for the
  // formation, and the run ended early); or timed_out (duration ran out).
  std::string outcome = to_string(Outcome::TimedOut);
  std::optional<double> time_to_goal;
  double path_length = 0;    // leader
  double min_clearance = 0;  // agent surface to obstacle surface
  // The same after formation.settle_time, so that start poses near a wall do
  // not set it; none when the run ends before then or nothing is in reach.
  std::optional<double> min_clearance_after_settle;
  double formation_error_rms = 0;  // over pairs, / d, after settle_time
  double formation_error_max = 0;
  double saturated_time = 0;  // s during which any agent's command was clipped
  double reshaped_time = 0;   // s the commanded shape was shrunk (formation.reshape)
  int reshapes = 0;           // times it began to shrink
  // How smooth the leader's commanded turn rate is: its total variation
  // (sum of |w_k - w_k-1|, rad/s) per simulated second, and how often per
  // second it turns the other way (beyond +-0.5 deg/s either side). With
  // several formations, the most of any leader.
  double omega_tv_per_s = 0;
  double omega_sign_changes_per_s = 0;
  // The longest time (s) the leader stayed within a quarter spacing of where
  // it last made progress, before it reached its goal: the longest stall.
  // With several formations, the longest of any leader.
  double longest_stall = 0;
  double wall_time_s = 0;
  // Per formation, in scene order; one entry for a single-formation scene.
  // The figures above cover them all: reached_goal when every leader
  // reached its goal, time_to_goal the last arrival, path_length the sum of
  // the leaders' paths, formation errors over every formation's pairs.
  std::vector<FormationMetrics> formations;
};

// JSON text with the keys of docs/design.md §5 (and a few more).
std::string to_json(const Metrics& m);

}  // namespace formsim
