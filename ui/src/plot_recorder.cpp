// PlotRecorder: what a figure needs of a run, kept frame by frame.
#include "formsim/ui/plot.hpp"

#include <cmath>

namespace formsim::ui {

PlotRecorder::PlotRecorder(const Simulation& sim, double snapshot_interval)
    : interval_(snapshot_interval > 0 ? snapshot_interval : 1.0) {
  rec_.label = sim.planner_name();
  rec_.paths.assign(sim.frame().agents.size(), {});
  add(sim.frame(), sim.clearance_now());
}

void PlotRecorder::after_step(const Simulation& sim, const Frame& frame) {
  // The clearance query is the costly part: sample it at 20 Hz of sim time.
  if (frame.time - last_clearance_t_ >= 0.05 - 1e-9) {
    last_clearance_ = sim.clearance_now();
    last_clearance_t_ = frame.time;
  }
  add(frame, last_clearance_);
}

void PlotRecorder::add(const Frame& frame, double clearance) {
  PlotSample s;
  s.t = frame.time;
  s.formation_error = frame.formation_error;
  s.min_clearance = clearance;
  if (!frame.agents.empty()) {
    s.leader_speed = frame.agents[0].v;
    s.leader_turn_rate = frame.agents[0].w;
  }
  s.contacts = frame.contacts_total;
  rec_.samples.push_back(s);

  if (rec_.paths.size() < frame.agents.size()) rec_.paths.resize(frame.agents.size());
  for (std::size_t i = 0; i < frame.agents.size(); ++i) {
    auto& path = rec_.paths[i];
    const Vec2& p = frame.agents[i].p;
    // Keep a point every 0.1 scene units: enough for a smooth line.
    if (path.empty() || (p - path.back()).squaredNorm() > 0.01) path.push_back(p);
  }
  for (const auto& c : frame.new_contacts) rec_.contacts.push_back({c.time, c.point});

  // The latest frame, in place: assigning into last_ reuses its buffers, so
  // recording allocates only when a snapshot is kept.
  PlotSnapshot& snap = last_;
  snap.t = frame.time;
  snap.agents = frame.agents;
  snap.free_region = frame.planners.front().free_region;
  snap.other_free_regions.resize(frame.planners.size() - 1);
  for (std::size_t k = 1; k < frame.planners.size(); ++k)
    snap.other_free_regions[k - 1] = frame.planners[k].free_region;
  snap.obstacle_shifts = frame.obstacle_shifts;
  snap.commanded_slots = frame.planners.front().commanded_slots;
  if (frame.time + 1e-9 >= next_snapshot_) {
    rec_.snapshots.push_back(snap);
    next_snapshot_ = (std::floor(frame.time / interval_ + 1e-9) + 1) * interval_;
  }
  rec_.end_time = frame.time;
  rec_.reached_goal = frame.reached_goal;
  if (frame.finished && (rec_.snapshots.empty() || rec_.snapshots.back().t != frame.time))
    rec_.snapshots.push_back(last_);
}

}  // namespace formsim::ui
