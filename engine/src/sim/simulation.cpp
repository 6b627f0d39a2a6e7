// Simulation: the step loop over the physics world and every formation's
// run (formation_run.hpp), the frame it publishes and the run's metrics.
#include "formsim/sim/simulation.hpp"

#include "formation_run.hpp"

#include "formsim/control/formation.hpp"
#include "formsim/physics/world.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/scene/formations.hpp"
#include "formsim/scene/geometry.hpp"
#include "formsim/sensing/obstacle_memory.hpp"
#include "formsim/sensing/point_map.hpp"
#include "formsim/sensing/range_sensor.hpp"
#include "formsim/sim/metrics_accumulator.hpp"
#include "formsim/sim/rng.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace formsim {

namespace {

// Formation k's agents with the followers' start poses moved by up to its
// formation.start_jitter (seeded): the desired shape still comes from the
// scene's own poses. Formation k draws from a stream of its own (k = 0 keeps
// the stream of single-formation scenes).
std::vector<AgentSpec> jittered_start(const Scene& s, std::size_t k) {
  const FormationEntry& e = s.formations[k];
  std::vector<AgentSpec> agents = e.agents;
  const double j = e.formation.start_jitter;
  if (j <= 0) return agents;
  Rng rng(stream_seed(s.time.seed, k == 0 ? 2 : 100 + k));
  const double r = e.formation.agent_radius;
  for (std::size_t i = 1; i < agents.size(); ++i) {
    const Vec2 p(agents[i].x + rng.uniform(-j, j), agents[i].y + rng.uniform(-j, j));
    // A jittered start must stay valid: clear of obstacles, walls and the other agents.
    bool ok = !s.bounds || (p.x() - r > s.bounds->xmin && p.x() + r < s.bounds->xmax &&
                            p.y() - r > s.bounds->ymin && p.y() + r < s.bounds->ymax);
    for (const Obstacle& o : s.obstacles) ok = ok && !geom::disk_overlaps_obstacle(p, r, o);
    for (std::size_t k2 = 0; k2 < agents.size(); ++k2)
      ok = ok && (k2 == i || (p - Vec2(agents[k2].x, agents[k2].y)).norm() > 2 * r);
    if (ok) {
      agents[i].x = p.x();
      agents[i].y = p.y();
    }
  }
  return agents;
}

// The physics world's scene: every formation with its (jittered) agents.
Scene world_scene(const Scene& scene) {
  Scene w = scene;
  for (std::size_t k = 0; k < scene.formations.size(); ++k)
    w.formations[k].agents = jittered_start(scene, k);
  return w;
}

}  // namespace

struct Simulation::Impl {
  Scene scene;
  std::string planner_name;
  bool overlays;
  PhysicsWorld physics;
  std::vector<std::unique_ptr<FormationRun>> runs;
  std::vector<StepObserver*> observers;
  Frame frame;
  bool finished = false;
  int contacts = 0, contacts_agent_agent = 0, contacts_agent_obstacle = 0;
  double saturated_time = 0;

  Impl(const Scene& s, const SimOptions& opt)
      : scene(s),
        planner_name(opt.external ? "external"
                                  : opt.planner.value_or(scene.formations.front().leader.planner)),
        overlays(opt.overlays),
        physics(world_scene(s)) {
    const std::size_t n_formations = scene.formations.size();
    frame.planners.resize(n_formations);
    for (std::size_t k = 0; k < n_formations; ++k) {
      const std::optional<std::string> planner =
          opt.external ? std::nullopt
                       : std::optional(opt.planner.value_or(scene.formations[k].leader.planner));
      runs.push_back(std::make_unique<FormationRun>(
          scene, k, static_cast<int>(first_agent(scene, k)), planner, physics, view_of(k)));
    }
    frame.agents.resize(static_cast<std::size_t>(physics.agent_count()));
    read_poses();
    publish(0, 0.0);
  }

  PlannerView& view_of(std::size_t k) { return frame.planners[k]; }

  void read_poses() {
    for (auto& run : runs)
      for (std::size_t i = 0; i < run->states.size(); ++i) {
        const Pose pose = physics.agent_pose(run->first + static_cast<int>(i));
        run->states[i].p = pose.p;
        run->states[i].theta = pose.theta;
      }
  }

  bool all_arrived() const {
    return std::all_of(runs.begin(), runs.end(),
                       [](const auto& r) { return r->metrics.reached_goal(); });
  }

  void publish(std::uint64_t step, double time) {
    frame.step = step;
    frame.time = time;
    frame.formation_error = 0;
    frame.min_clearance = std::numeric_limits<double>::infinity();
    if (overlays)
      for (std::size_t k = 0; k < runs.size(); ++k) runs[k]->show_commanded_shape(view_of(k));
    for (const auto& run : runs) {
      for (std::size_t i = 0; i < run->states.size(); ++i) {
        AgentFrame& a = frame.agents[static_cast<std::size_t>(run->first) + i];
        const UnicycleState& st = run->states[i];
        a.p = st.p;
        a.theta = st.theta;
        a.v = st.v;
        a.w = st.w;
        a.saturated = run->saturated[i] != 0;
      }
      frame.formation_error =
          std::max(frame.formation_error, run->metrics.current_formation_error());
      frame.min_clearance = std::min(frame.min_clearance, run->metrics.min_clearance());
    }
    frame.new_contacts = physics.new_contacts();
    physics.obstacle_shifts(frame.obstacle_shifts);
    frame.contacts_total = contacts;
    frame.reached_goal = all_arrived();
    frame.finished = finished;
  }

  void check_finite(std::uint64_t step) const {
    for (const auto& run : runs)
      for (std::size_t i = 0; i < run->states.size(); ++i) {
        const UnicycleState& s = run->states[i];
        if (!std::isfinite(s.p.x()) || !std::isfinite(s.p.y()) || !std::isfinite(s.theta) ||
            !std::isfinite(s.v) || !std::isfinite(s.w))
          throw NumericalError("agent " + run->entry.agents[i].id +
                               " has a non-finite state at step " + std::to_string(step));
      }
  }

  // Every contact counts once in the totals, and for each formation whose
  // agent took part (an agent-agent contact between formations, for both).
  void count_contacts() {
    for (const ContactEvent& ev : physics.new_contacts()) {
      ++contacts;
      if (ev.other_kind == ContactEvent::Other::Agent)
        ++contacts_agent_agent;
      else
        ++contacts_agent_obstacle;
    }
    for (auto& run : runs) {
      run->contacts.clear();
      for (const ContactEvent& ev : physics.new_contacts())
        if (run->owns(ev.agent) ||
            (ev.other_kind == ContactEvent::Other::Agent && run->owns(ev.other)))
          run->contacts.push_back(ev);
    }
  }
};

Simulation::Simulation(Scene scene, SimOptions options)
    : impl_(std::make_unique<Impl>(scene, options)) {}

Simulation::~Simulation() = default;

void Simulation::command(const std::string& leader_id, double v, double w) {
  for (auto& run : impl_->runs)
    if (run->entry.agents.front().id == leader_id) {
      if (!run->external)
        throw std::logic_error("command(): this simulation's leaders drive by their planners");
      run->external->set_command({v, w});
      return;
    }
  throw std::invalid_argument("command(): '" + leader_id + "' is no formation's leader");
}

void Simulation::step() {
  Impl& m = *impl_;
  if (m.finished) return;
  for (StepObserver* o : m.observers) o->before_step(*this);

  const double dt = m.scene.time.dt;
  const std::uint64_t step_index = m.frame.step + 1;
  const double time_after = static_cast<double>(step_index) * dt;

  for (std::size_t k = 0; k < m.runs.size(); ++k)
    m.runs[k]->command(m.frame.step, m.frame.time, dt, m.overlays, m.view_of(k));
  m.check_finite(step_index);

  bool any_saturated = false;
  for (const auto& run : m.runs)
    for (std::size_t i = 0; i < run->states.size(); ++i) {
      m.physics.set_command(run->first + static_cast<int>(i), {run->states[i].v, run->states[i].w});
      any_saturated = any_saturated || run->saturated[i] != 0;
    }
  if (any_saturated) m.saturated_time += dt;
  m.physics.step(dt, step_index, time_after);
  m.read_poses();
  m.check_finite(step_index);

  m.count_contacts();
  for (std::size_t k = 0; k < m.runs.size(); ++k) {
    FormationRun& run = *m.runs[k];
    run.metrics.after_step(time_after, run.states, run.saturated, run.contacts);
    if (run.metrics.reached_goal()) m.view_of(k).step = TableStep::Arrived;
  }
  m.finished = std::all_of(m.runs.begin(), m.runs.end(), [](const auto& r) { return r->done(); }) ||
               time_after >= m.scene.time.duration - 1e-9;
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
  const Impl& m = *impl_;
  // Each formation's figures, and the run's over them all: sums of the
  // leaders' paths and reshapes, the worst of the rest, contacts and
  // saturation as the world counted them (once each), and the formation
  // error's rms over every formation's pairs.
  Metrics out;
  out.min_clearance = std::numeric_limits<double>::infinity();
  double sum_sq = 0;
  std::uint64_t samples = 0;
  for (const auto& run_ptr : m.runs) {
    const FormationRun& run = *run_ptr;
    const Metrics r = run.metrics.result();
    FormationMetrics f;
    f.leader = run.entry.agents[0].id;
    f.reached_goal = r.reached_goal;
    f.time_to_goal = r.time_to_goal;
    f.path_length = r.path_length;
    f.formation_error_rms = r.formation_error_rms;
    f.formation_error_max = r.formation_error_max;
    f.contacts = r.contacts;
    f.omega_tv_per_s = r.omega_tv_per_s;
    f.omega_sign_changes_per_s = r.omega_sign_changes_per_s;
    f.longest_stall = r.longest_stall;
    out.formations.push_back(f);
    sum_sq += run.metrics.error_sum_sq();
    samples += run.metrics.error_samples();
    out.path_length += r.path_length;
    out.reshaped_time = std::max(out.reshaped_time, r.reshaped_time);
    out.reshapes += r.reshapes;
    out.omega_tv_per_s = std::max(out.omega_tv_per_s, r.omega_tv_per_s);
    out.omega_sign_changes_per_s =
        std::max(out.omega_sign_changes_per_s, r.omega_sign_changes_per_s);
    out.longest_stall = std::max(out.longest_stall, r.longest_stall);
    out.min_clearance = std::min(out.min_clearance, r.min_clearance);
    if (r.min_clearance_after_settle)
      out.min_clearance_after_settle =
          std::min(out.min_clearance_after_settle.value_or(*r.min_clearance_after_settle),
                   *r.min_clearance_after_settle);
    out.formation_error_max = std::max(out.formation_error_max, r.formation_error_max);
    if (r.time_to_goal)
      out.time_to_goal = std::max(out.time_to_goal.value_or(*r.time_to_goal), *r.time_to_goal);
  }
  out.reached_goal = m.all_arrived();
  if (!out.reached_goal) out.time_to_goal.reset();
  out.formation_error_rms = samples ? std::sqrt(sum_sq / static_cast<double>(samples)) : 0.0;
  out.contacts = m.contacts;
  out.contacts_agent_agent = m.contacts_agent_agent;
  out.contacts_agent_obstacle = m.contacts_agent_obstacle;
  out.saturated_time = m.saturated_time;
  out.scene = m.scene.name;
  out.planner = m.planner_name;
  // One formation that cannot reach its goal makes the run's outcome so.
  const bool unreachable = std::any_of(m.runs.begin(), m.runs.end(), [](const auto& r) {
    return r->unreachable && !r->metrics.reached_goal();
  });
  out.outcome = to_string(out.reached_goal ? Outcome::Reached
                          : unreachable    ? Outcome::Unreachable
                                           : Outcome::TimedOut);
  for (std::size_t k = 0; k < m.runs.size(); ++k) {
    const FormationRun& run = *m.runs[k];
    out.formations[k].outcome = to_string(run.metrics.reached_goal() ? Outcome::Reached
                                          : run.unreachable          ? Outcome::Unreachable
                                                                     : Outcome::TimedOut);
  }
  out.seed = m.scene.time.seed;
  out.steps = m.frame.step;
  out.sim_time = m.frame.time;
  return out;
}

}  // namespace formsim
