#include "formsim/sim/metrics.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace formsim {

std::string to_json(const Metrics& m) {
  nlohmann::ordered_json j;
  j["scene"] = m.scene;
  j["planner"] = m.planner;
  j["seed"] = m.seed;
  j["steps"] = m.steps;
  j["sim_time"] = m.sim_time;
  j["contacts"] = m.contacts;
  j["contacts_agent_obstacle"] = m.contacts_agent_obstacle;
  j["contacts_agent_agent"] = m.contacts_agent_agent;
  j["reached_goal"] = m.reached_goal;
  j["outcome"] = m.outcome;
  j["time_to_goal"] = m.time_to_goal ? nlohmann::ordered_json(*m.time_to_goal) : nullptr;
  j["path_length"] = m.path_length;
  // No obstacle or wall at all: there is no clearance to report.
  j["min_clearance"] =
      std::isfinite(m.min_clearance) ? nlohmann::ordered_json(m.min_clearance) : nullptr;
  j["min_clearance_after_settle"] = m.min_clearance_after_settle
                                        ? nlohmann::ordered_json(*m.min_clearance_after_settle)
                                        : nullptr;
  j["formation_error_rms"] = m.formation_error_rms;
  j["formation_error_max"] = m.formation_error_max;
  j["saturated_time"] = m.saturated_time;
  j["reshaped_time"] = m.reshaped_time;
  j["reshapes"] = m.reshapes;
  j["omega_tv_per_s"] = m.omega_tv_per_s;
  j["omega_sign_changes_per_s"] = m.omega_sign_changes_per_s;
  j["longest_stall"] = m.longest_stall;
  j["wall_time_s"] = m.wall_time_s;
  j["formations"] = nlohmann::ordered_json::array();
  for (const FormationMetrics& f : m.formations) {
    nlohmann::ordered_json e;
    e["leader"] = f.leader;
    e["reached_goal"] = f.reached_goal;
    e["outcome"] = f.outcome;
    e["time_to_goal"] = f.time_to_goal ? nlohmann::ordered_json(*f.time_to_goal) : nullptr;
    e["path_length"] = f.path_length;
    e["formation_error_rms"] = f.formation_error_rms;
    e["formation_error_max"] = f.formation_error_max;
    e["contacts"] = f.contacts;
    e["omega_tv_per_s"] = f.omega_tv_per_s;
    e["omega_sign_changes_per_s"] = f.omega_sign_changes_per_s;
    e["longest_stall"] = f.longest_stall;
    j["formations"].push_back(e);
  }
  return j.dump(2) + "\n";
}

}  // namespace formsim
