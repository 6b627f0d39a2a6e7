#include "formsim/sim/simulation.hpp"

#include "formsim/control/formation.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/range_sensor.hpp"
#include "formsim/scene/geometry.hpp"
#include "formsim/sim/rng.hpp"
#include "formsim/sim/metrics_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace formsim {

namespace {

// The followers' start poses moved by up to formation.start_jitter (seeded):
// the desired shape still comes from the scene's own poses.
Scene jittered_start(const Scene& scene) {
  const double j = scene.formation.start_jitter;
  if (j <= 0) return scene;
  Scene s = scene;
  Rng rng(stream_seed(scene.time.seed, 2));
  const double r = s.formation.agent_radius;
  for (std::size_t i = 1; i < s.agents.size(); ++i) {
    const Vec2 p(s.agents[i].x + rng.uniform(-j, j), s.agents[i].y + rng.uniform(-j, j));
    // A jittered start must stay valid: clear of obstacles, walls and the other agents.
    bool ok = !s.bounds || (p.x() - r > s.bounds->xmin && p.x() + r < s.bounds->xmax &&
                            p.y() - r > s.bounds->ymin && p.y() + r < s.bounds->ymax);
    for (const Obstacle& o : s.obstacles) ok = ok && !geom::disk_overlaps_obstacle(p, r, o);
    for (std::size_t k = 0; k < s.agents.size(); ++k)
      ok = ok && (k == i || (p - Vec2(s.agents[k].x, s.agents[k].y)).norm() > 2 * r);
    if (ok) {
      s.agents[i].x = p.x();
      s.agents[i].y = p.y();
    }
  }
  return s;
}

// The predicted sweeps of what moves (issue 8), for the overlays.
void copy_sweeps(const ObstacleMemory& memory, std::vector<std::vector<Vec2>>& out) {
  const auto& tracks = memory.motion().tracks();
  out.resize(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) out[i] = tracks[i].outline;
}

}  // namespace

struct Simulation::Impl {
  Scene scene;
  std::string planner_name;
  Formation formation;
  PhysicsWorld physics;
  std::unique_ptr<Planner> planner;
  std::unique_ptr<RangeSensor> sensor;   // the leader's, for sensing planners only
  std::unique_ptr<ObstacleMemory> memory;
  MetricsAccumulator metrics;
  std::vector<UnicycleState> states;
  std::vector<char> saturated;
  std::vector<StepObserver*> observers;
  Frame frame;
  bool finished = false;

  Impl(Scene s, const SimOptions& opt)
      : scene(std::move(s)),
        planner_name(opt.planner.empty() ? scene.leader.planner : opt.planner),
        formation(scene),
        physics(jittered_start(scene)),
        planner(make_planner(planner_name, scene, formation)),
        metrics(scene, formation, physics) {
    if (planner->uses_sensor()) {
      sensor = std::make_unique<RangeSensor>(scene.leader.sensor, scene.time.dt,
                                             stream_seed(scene.time.seed, 1));
      memory = std::make_unique<ObstacleMemory>(static_cast<int>(scene.obstacles.size()),
                                                scene.bounds ? 4 : 0);
      // The frame's copies of the scan and of the memory, sized once.
      frame.planner.last_scan.reserve(static_cast<std::size_t>(scene.leader.sensor.rays));
      frame.planner.sensed_points.reserve(ObstacleMemory::kPointReserve);
    }
    const int n = physics.agent_count();
    states.resize(n);
    saturated.assign(n, 0);
    frame.agents.resize(n);
    read_poses();
    publish(0, 0.0);
  }

  void read_poses() {
    for (int i = 0; i < physics.agent_count(); ++i) {
      const Pose pose = physics.agent_pose(i);
      states[i].p = pose.p;
      states[i].theta = pose.theta;
    }
  }

  void publish(std::uint64_t step, double time) {
    frame.step = step;
    frame.time = time;
    for (std::size_t i = 0; i < states.size(); ++i) {
      AgentFrame& a = frame.agents[i];
      a.p = states[i].p;
      a.theta = states[i].theta;
      a.v = states[i].v;
      a.w = states[i].w;
      a.saturated = saturated[i] != 0;
    }
    frame.new_contacts = physics.new_contacts();
    physics.obstacle_shifts(frame.obstacle_shifts);
    frame.contacts_total = metrics.contacts();
    frame.formation_error = metrics.current_formation_error();
    frame.min_clearance = metrics.min_clearance();
    frame.reached_goal = metrics.reached_goal();
    frame.finished = finished;
  }

  void check_finite(std::uint64_t step) const {
    for (std::size_t i = 0; i < states.size(); ++i) {
      const UnicycleState& s = states[i];
      if (!std::isfinite(s.p.x()) || !std::isfinite(s.p.y()) || !std::isfinite(s.theta) ||
          !std::isfinite(s.v) || !std::isfinite(s.w))
        throw NumericalError("agent " + scene.agents[i].id + " has a non-finite state at step " +
                             std::to_string(step));
    }
  }
};

Simulation::Simulation(Scene scene, SimOptions options)
    : impl_(std::make_unique<Impl>(std::move(scene), options)) {}

Simulation::~Simulation() = default;

void Simulation::step() {
  Impl& m = *impl_;
  if (m.finished) return;
  for (StepObserver* o : m.observers) o->before_step(*this);

  const double dt = m.scene.time.dt;
  const std::uint64_t step_index = m.frame.step + 1;
  const double time_after = static_cast<double>(step_index) * dt;

  // Sense and plan (leader), then the followers in graph order (DESIGN.md §3).
  PlannerInput in;
  in.time = m.frame.time;
  in.dt = dt;
  in.leader = m.states[0];
  if (m.sensor && m.sensor->due(m.frame.step)) {
    m.sensor->scan(m.physics, {m.states[0].p, m.states[0].theta}, *m.memory,
                   m.frame.planner.last_scan);
    m.memory->update_motion(m.frame.time, m.states[0].p, m.scene.leader.speed);
    copy_sweeps(*m.memory, m.frame.planner.moving_sweeps);
    // The memory's points only ever grow (ObstacleMemory appends): copy the
    // new ones instead of the whole list at every scan.
    const std::vector<Vec2>& known = m.memory->points();
    std::vector<Vec2>& shown = m.frame.planner.sensed_points;
    if (shown.size() <= known.size())
      shown.insert(shown.end(), known.begin() + static_cast<std::ptrdiff_t>(shown.size()), known.end());
    else
      shown = known;
    in.scanned = true;
  }
  in.memory = m.memory.get();
  Command lead = m.planner->plan(in, m.frame.planner);
  m.saturated[0] = saturate(lead, m.scene.formation.max_speed,
                            m.scene.formation.max_turn_rate_deg * std::numbers::pi / 180.0)
                       ? 1
                       : 0;
  m.states[0].v = lead.v;
  m.states[0].w = lead.w;
  m.formation.command_followers(m.states, m.saturated);
  m.check_finite(step_index);

  for (int i = 0; i < m.physics.agent_count(); ++i)
    m.physics.set_command(i, {m.states[i].v, m.states[i].w});
  m.physics.step(dt, step_index, time_after);
  m.read_poses();
  m.check_finite(step_index);

  m.metrics.after_step(time_after, m.states, m.saturated, m.physics.new_contacts());
  if (m.metrics.reached_goal()) m.frame.planner.step = TableStep::Arrived;
  m.finished = m.metrics.reached_goal() || time_after >= m.scene.time.duration - 1e-9;
  m.publish(step_index, time_after);

  for (StepObserver* o : m.observers) {
    for (const ContactEvent& ev : m.frame.new_contacts) o->on_contact(*this, ev);
    o->after_step(*this, m.frame);
  }
}

void Simulation::run() {
  while (!finished()) step();
}

bool Simulation::finished() const { return impl_->finished; }
const Scene& Simulation::scene() const { return impl_->scene; }
const std::string& Simulation::planner_name() const { return impl_->planner_name; }
const Frame& Simulation::frame() const { return impl_->frame; }
void Simulation::add_observer(StepObserver* observer) { impl_->observers.push_back(observer); }

double Simulation::clearance_now() const {
  constexpr double kFar = 1e6;
  double best = kFar;
  for (int i = 0; i < impl_->physics.agent_count(); ++i)
    best = std::min(best, impl_->physics.clearance(i, best));
  return best;
}

Metrics Simulation::metrics() const {
  Metrics out = impl_->metrics.result();
  out.scene = impl_->scene.name;
  out.planner = impl_->planner_name;
  out.seed = impl_->scene.time.seed;
  out.steps = impl_->frame.step;
  out.sim_time = impl_->frame.time;
  return out;
}

}  // namespace formsim
