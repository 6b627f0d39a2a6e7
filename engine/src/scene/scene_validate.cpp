// Semantic checks on a scene model (loaded or built in code). The first
// problem found throws SceneError naming the key path and, via SourceLines,
// its line (walking up to the nearest recorded parent path when the exact
// path was not in the file, e.g. a default value).
#include "scene_validate_detail.hpp"

#include "formsim/io/number_text.hpp"
#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/geometry.hpp"
#include "formsim/scene/obstacle_motion.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/scene/slots.hpp"

#include <box2d/b2_common.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace formsim {

namespace {

using detail::line_for;

class Checker {
 public:
  Checker(const std::string& file, const SourceLines& lines) : file_(file), lines_(lines) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw SceneError(file_, line_for(lines_, path), path, message);
  }
  void finite(const std::string& path, double v) const {
    if (!std::isfinite(v)) fail(path, "must be a finite number, got " + number_text(v));
  }
  void positive(const std::string& path, double v) const {
    finite(path, v);
    if (!(v > 0)) fail(path, "must be > 0, got " + number_text(v));
  }
  void non_negative(const std::string& path, double v) const {
    finite(path, v);
    if (!(v >= 0)) fail(path, "must be >= 0, got " + number_text(v));
  }
  // Names and ids are written back by the saver and printed in traces, tables
  // and messages: a control character in one (a stray carriage return) would
  // not survive a save and load (found by fuzz/scene_fuzz.cpp).
  void printable(const std::string& path, const std::string& v) const {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto u = static_cast<unsigned char>(v[i]);
      if (u < 0x20 || u == 0x7f) {
        static const char* hex = "0123456789abcdef";
        fail(path, std::string("must be printable text; it holds the control character 0x") +
                       hex[u >> 4] + hex[u & 15] + " at position " + std::to_string(i));
      }
    }
  }
  // A value of vocabulary E, named in a key the reader keeps as text.
  template <Vocabulary E>
  void one_of(const std::string& path, const std::string& v) const {
    if (!from_string<E>(v))
      fail(path, "unknown value '" + v + "' (expected one of: " + vocabulary_names<E>() + ")");
  }

 private:
  const std::string& file_;
  const SourceLines& lines_;
};

// Appended, not "(" + ...: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
std::string pt(double x, double y) {
  std::string out = "(";
  return out.append(number_text(x)).append(", ").append(number_text(y)).append(")");
}

// The desired shape must leave every follower law well defined: no two
// agents' slots closer than their disks allow, and every SSC follower's two
// leaders not collinear with it (eq. 3 is singular there; SSC would only ever
// run its SBC fallback). `agents` passed the graph checks already.
void check_desired_shape(const Checker& c, const std::vector<AgentSpec>& agents,
                         const FormationSpec& f, const std::string& prefix) {
  const std::vector<Vec2> slots = formation_slots(agents);
  auto index_of = [&](const std::string& id) {
    for (std::size_t k = 0; k < agents.size(); ++k)
      if (agents[k].id == id) return k;
    return agents.size();
  };
  for (std::size_t i = 1; i < agents.size(); ++i) {
    const AgentSpec& a = agents[i];
    const std::string p = prefix + "agents[" + std::to_string(i) + "]";
    for (std::size_t j = 0; j < i; ++j)
      if ((slots[i] - slots[j]).norm() <= 2 * f.agent_radius)
        c.fail(a.slot ? p + ".slot" : p + ".pose",
               "the desired positions of '" + a.id + "' and '" + agents[j].id + "' are " +
                   number_text((slots[i] - slots[j]).norm()) +
                   " apart, closer than two agent radii (" + number_text(2 * f.agent_radius) + ")");
    if (a.role != Role::Ssc) continue;
    const std::size_t li = index_of(a.leaders[0]), lj = index_of(a.leaders[1]);
    const double sin_g = ssc_conditioning(slots[li], slots[lj], slots[i], f.offset);
    if (std::abs(sin_g) < kSscGuard) {
      std::string msg = "ssc is singular at the desired shape: '";
      msg.append(a.leaders[0]).append("', '").append(a.leaders[1]).append("' and '").append(a.id);
      char sin_text[32];
      std::snprintf(sin_text, sizeof sin_text, "%.3f", std::abs(sin_g));
      msg.append("' are (nearly) collinear, |sin(g_jk - g_ik)| = ").append(sin_text);
      msg.append(" < ").append(number_text(kSscGuard)).append("; make '").append(a.id);
      msg.append("' an sbc follower of one of them (role: sbc, leader: ")
          .append(a.leaders[0])
          .append(")");
      c.fail(p + ".leaders", msg);
    }
  }
}

// A moving obstacle's motion. Box2D clamps a body's move per step
// at b2_maxTranslation, so faster obstacles would silently lag their path.
void check_motion(const Checker& c, const Obstacle& o, const std::string& p, double dt) {
  const ObstacleMotion& m = *o.motion;
  const double max_translation = static_cast<double>(b2_maxTranslation);
  auto not_too_fast = [&](const std::string& path, double speed) {
    if (speed * dt > max_translation)
      c.fail(path, "is too fast for the step: " + number_text(speed) +
                       " * dt = " + number_text(speed * dt) +
                       " units per step exceeds Box2D's b2_maxTranslation (" +
                       number_text(max_translation) + ")");
  };
  if (m.kind == ObstacleMotion::Kind::Velocity) {
    if (!m.velocity.allFinite()) c.fail(p + ".velocity", "must be finite");
    not_too_fast(p + ".velocity", m.velocity.norm());
    return;
  }
  if (m.waypoints.empty()) c.fail(p + ".waypoints", "must list at least one waypoint [x, y]");
  // Box2D positions are floats: a path far out would lose all precision.
  constexpr double kFar = 1e6;
  for (std::size_t k = 0; k < m.waypoints.size(); ++k)
    if (!(m.waypoints[k].cwiseAbs().maxCoeff() <= kFar))
      c.fail(p + ".waypoints[" + std::to_string(k) + "]",
             "must be finite and within " + number_text(kFar) + " of the origin");
  c.positive(p + ".speed", m.speed);
  not_too_fast(p + ".speed", m.speed);
  if (!(motion_path_length(o) > 1e-9))
    c.fail(p + ".waypoints", "the path from the obstacle's position " +
                                 pt(obstacle_reference(o).x(), obstacle_reference(o).y()) +
                                 " through its waypoints has zero length");
}

}  // namespace

namespace detail {

int line_for(const SourceLines& lines, std::string path) {
  while (!path.empty()) {
    if (auto it = lines.find(path); it != lines.end()) return it->second;
    const auto cut = path.find_last_of(".[");
    if (cut == std::string::npos) break;
    path.erase(cut);
  }
  return 0;
}

void validate_one_formation(const Scene& s, const FormationEntry& fe, const std::string& file,
                            const SourceLines& lines) {
  const Checker c(file, lines);

  if (s.version != 1)
    c.fail("version",
           "unsupported version " + std::to_string(s.version) + "; this formsim reads version 1");
  if (s.name.empty()) c.fail("name", "must not be empty");
  c.printable("name", s.name);

  // time
  c.positive("time.dt", s.time.dt);
  c.positive("time.duration", s.time.duration);
  if (s.time.duration < s.time.dt)
    c.fail("time.duration", "is shorter than one step (dt = " + number_text(s.time.dt) + ")");

  // bounds
  if (s.bounds) {
    const Bounds& b = *s.bounds;
    c.finite("bounds", b.xmin);
    c.finite("bounds", b.ymin);
    c.finite("bounds", b.xmax);
    c.finite("bounds", b.ymax);
    if (!(b.xmax > b.xmin))
      c.fail("bounds", "xmax (" + number_text(b.xmax) + ") must be greater than xmin (" +
                           number_text(b.xmin) + ")");
    if (!(b.ymax > b.ymin))
      c.fail("bounds", "ymax (" + number_text(b.ymax) + ") must be greater than ymin (" +
                           number_text(b.ymin) + ")");
  }

  // formation
  const FormationSpec& f = fe.formation;
  c.positive("formation.spacing", f.spacing);
  c.non_negative("formation.epsilon", f.epsilon);
  c.positive("formation.offset", f.offset);
  c.positive("formation.agent_radius", f.agent_radius);
  c.positive("formation.max_speed", f.max_speed);
  c.positive("formation.max_turn_rate_deg", f.max_turn_rate_deg);
  if (f.max_turn_accel_deg) c.non_negative("formation.max_turn_accel_deg", *f.max_turn_accel_deg);
  if (f.max_accel) c.non_negative("formation.max_accel", *f.max_accel);
  c.positive("formation.gains.k1", f.gains.k1);
  c.positive("formation.gains.k2", f.gains.k2);
  c.non_negative("formation.settle_time", f.settle_time);
  c.non_negative("formation.start_jitter", f.start_jitter);
  // Jitter is noise on the start, not a different formation.
  if (f.start_jitter > 0.25 * f.spacing)
    c.fail("formation.start_jitter", "must be at most a quarter of formation.spacing (" +
                                         number_text(0.25 * f.spacing) + ")");

  if (f.min_spacing) {
    // Shrunk that far, two neighbours' disks still keep epsilon between them.
    if (*f.min_spacing < 2 * f.agent_radius + f.epsilon)
      c.fail("formation.min_spacing", "must be at least 2 agent_radius + epsilon (" +
                                          number_text(2 * f.agent_radius + f.epsilon) + "), got " +
                                          number_text(*f.min_spacing));
    else if (*f.min_spacing > f.spacing)
      c.fail("formation.min_spacing", "must be at most formation.spacing (" +
                                          number_text(f.spacing) + "), got " +
                                          number_text(*f.min_spacing));
  }
  c.non_negative("formation.reshape_gain", f.reshape_gain);
  if (f.reshape != ReshapeKind::None && fe.leader.route != RouteKind::Grid)
    c.fail("formation.reshape",
           "needs leader.route: grid (the route finds the passages to reshape for)");

  // Box2D moves a body at most b2_maxTranslation per step and turns it at most
  // b2_maxRotation; faster bodies are silently clamped.
  const double max_translation = static_cast<double>(b2_maxTranslation);
  if (f.max_speed * s.time.dt > max_translation)
    c.fail("time.dt", "is too large: max_speed * dt = " + number_text(f.max_speed) + " * " +
                          number_text(s.time.dt) + " = " + number_text(f.max_speed * s.time.dt) +
                          " units per step exceeds Box2D's b2_maxTranslation (" +
                          number_text(max_translation) +
                          "); use dt <= " + number_text(max_translation / f.max_speed));
  const double max_rotation_deg =
      static_cast<double>(b2_maxRotation) * 180.0 / 3.14159265358979323846;
  if (f.max_turn_rate_deg * s.time.dt > max_rotation_deg)
    c.fail("time.dt", "is too large: max_turn_rate_deg * dt = " +
                          number_text(f.max_turn_rate_deg * s.time.dt) +
                          " degrees per step exceeds Box2D's b2_maxRotation (90 degrees)");

  // agents
  if (fe.agents.empty()) c.fail("agents", "must list at least the leader");
  std::set<std::string> ids;
  int leaders = 0;
  for (std::size_t i = 0; i < fe.agents.size(); ++i) {
    const AgentSpec& a = fe.agents[i];
    const std::string p = "agents[" + std::to_string(i) + "]";
    if (a.id.empty()) c.fail(p + ".id", "must not be empty");
    c.printable(p + ".id", a.id);
    if (ids.count(a.id)) c.fail(p + ".id", "duplicate agent id '" + a.id + "'");
    c.finite(p + ".pose", a.x);
    c.finite(p + ".pose", a.y);
    c.finite(p + ".pose", a.theta_deg);
    if (a.slot && !a.slot->allFinite()) c.fail(p + ".slot", "must be finite");
    switch (a.role) {
      case Role::Leader:
        ++leaders;
        if (leaders > 1)
          c.fail(p + ".role",
                 "a second leader; a formation has exactly one agent with role leader");
        if (i != 0) c.fail(p + ".role", "the leader must be listed first in agents");
        if (!a.leaders.empty()) c.fail(p + ".leader", "the leader follows no one");
        if (a.slot) c.fail(p + ".slot", "the leader has no slot (slots are in the leader's frame)");
        break;
      case Role::Sbc:
        if (a.leaders.size() != 1)
          c.fail(p + ".leader",
                 "an sbc follower has exactly one leader, got " + std::to_string(a.leaders.size()));
        break;
      case Role::Ssc:
        if (a.leaders.size() != 2)
          c.fail(p + ".leaders", "an ssc follower has exactly two leaders, got " +
                                     std::to_string(a.leaders.size()));
        if (a.leaders[0] == a.leaders[1])
          c.fail(p + ".leaders", "the two leaders must differ, got '" + a.leaders[0] + "' twice");
        break;
    }
    if (i == 0 && a.role != Role::Leader)
      c.fail(p + ".role", "the first agent must be the leader (role leader), got " +
                              std::string(to_string(a.role)));
    for (std::size_t k = 0; k < a.leaders.size(); ++k) {
      const std::string& l = a.leaders[k];
      const std::string lp =
          a.role == Role::Sbc ? p + ".leader" : p + ".leaders[" + std::to_string(k) + "]";
      if (l == a.id) c.fail(lp, "agent '" + a.id + "' cannot follow itself");
      if (!ids.count(l)) {
        const bool later =
            std::any_of(fe.agents.begin() + static_cast<long>(i) + 1, fe.agents.end(),
                        [&](const AgentSpec& b) { return b.id == l; });
        if (later)
          c.fail(lp, "'" + a.id + "' follows '" + l +
                         "', which is listed later; list leaders before their followers");
        std::string known;
        for (const auto& id : ids) known += (known.empty() ? "" : ", ") + id;
        c.fail(lp, "unknown agent id '" + l + "' (earlier agents: " + known + ")");
      }
    }
    ids.insert(a.id);
  }
  if (leaders == 0) c.fail("agents", "no agent has role leader; a formation has exactly one");

  // leader
  const LeaderSpec& L = fe.leader;
  c.positive("leader.speed", L.speed);
  if (L.speed > f.max_speed)
    c.fail("leader.speed", number_text(L.speed) + " exceeds formation.max_speed (" +
                               number_text(f.max_speed) + ")");
  c.finite("leader.goal", L.goal.x());
  c.finite("leader.goal", L.goal.y());
  c.positive("leader.goal_tolerance", L.goal_tolerance);
  c.positive("leader.sensor.range", L.sensor.range);
  if (L.sensor.rays <= 0)
    c.fail("leader.sensor.rays", "must be > 0, got " + std::to_string(L.sensor.rays));
  if (L.sensor.rays > 100000)
    c.fail("leader.sensor.rays", "at most 100000, got " + std::to_string(L.sensor.rays));
  c.positive("leader.sensor.rate_hz", L.sensor.rate_hz);
  c.non_negative("leader.sensor.noise", L.sensor.noise);
  c.non_negative("leader.sensor.bearing_noise_deg", L.sensor.bearing_noise_deg);
  if (L.sensor.bearing_noise_deg > 30)
    c.fail("leader.sensor.bearing_noise_deg",
           "at most 30, got " + number_text(L.sensor.bearing_noise_deg));
  c.non_negative("leader.sensor.dropout", L.sensor.dropout);
  if (L.sensor.dropout >= 1)
    c.fail("leader.sensor.dropout", "a probability below 1, got " + number_text(L.sensor.dropout));
  c.positive("leader.stall_time", L.stall_time);
  c.non_negative("leader.nearer_heading_deg", L.nearer_heading_deg);
  if (L.nearer_heading_deg > 180)
    c.fail("leader.nearer_heading_deg",
           "at most 180 (degrees), got " + number_text(L.nearer_heading_deg));
  const PlannerInfo* planner = find_planner(L.planner);
  if (!planner) c.fail("leader.planner", unknown_planner_message(L.planner));
  for (const auto& [name, value] : L.planner_options)
    if (const std::string why = planner_option_problem(*planner, name, value); !why.empty())
      c.fail("leader.planner_options." + name, why);

  // obstacles
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string p = "obstacles[" + std::to_string(i) + "]." + geom::to_string(o.kind);
    switch (o.kind) {
      case Obstacle::Kind::Circle:
        if (!o.center.allFinite()) c.fail(p + ".center", "must be finite");
        c.positive(p + ".radius", o.radius);
        break;
      case Obstacle::Kind::Box:
        if (!o.center.allFinite()) c.fail(p + ".center", "must be finite");
        c.positive(p + ".size", o.size.x());
        c.positive(p + ".size", o.size.y());
        c.finite(p + ".angle_deg", o.angle_deg);
        break;
      case Obstacle::Kind::Polygon:
        if (const std::string why = geom::polygon_defect(o.points); !why.empty())
          c.fail(p + ".points", "polygon " + why);
        break;
    }
    if (o.motion) check_motion(c, o, "obstacles[" + std::to_string(i) + "].motion", s.time.dt);
  }

  // agents' start disks vs walls, obstacles and each other
  const double r = f.agent_radius;
  for (std::size_t i = 0; i < fe.agents.size(); ++i) {
    const AgentSpec& a = fe.agents[i];
    const std::string p = "agents[" + std::to_string(i) + "].pose";
    const Vec2 pos(a.x, a.y);
    if (s.bounds) {
      const Bounds& b = *s.bounds;
      if (a.x - r <= b.xmin || a.x + r >= b.xmax || a.y - r <= b.ymin || a.y + r >= b.ymax)
        c.fail(p, "agent '" + a.id + "' at " + pt(a.x, a.y) + " with radius " + number_text(r) +
                      " is outside or touching the bounds walls [" + number_text(b.xmin) + ", " +
                      number_text(b.ymin) + ", " + number_text(b.xmax) + ", " +
                      number_text(b.ymax) + "]");
    }
    for (std::size_t j = 0; j < s.obstacles.size(); ++j) {
      const Obstacle& o = s.obstacles[j];
      if (geom::disk_overlaps_obstacle(pos, r, o))
        c.fail(p, "agent '" + a.id + "' at " + pt(a.x, a.y) + " (disk radius " + number_text(r) +
                      ") starts overlapping obstacles[" + std::to_string(j) + "] (" +
                      geom::to_string(o.kind) + ")");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const AgentSpec& b = fe.agents[j];
      if ((Vec2(b.x, b.y) - pos).norm() <= 2 * r)
        c.fail(p, "agent '" + a.id + "' at " + pt(a.x, a.y) + " starts overlapping agent '" + b.id +
                      "' (radius " + number_text(r) + ")");
    }
  }
  check_desired_shape(c, fe.agents, f, "");
  if (s.bounds) {
    const Bounds& b = *s.bounds;
    const Vec2 g = L.goal;
    if (g.x() < b.xmin + r || g.x() > b.xmax - r || g.y() < b.ymin + r || g.y() > b.ymax - r)
      c.fail("leader.goal", "goal " + pt(g.x(), g.y()) + " is outside the bounds [" +
                                number_text(b.xmin) + ", " + number_text(b.ymin) + ", " +
                                number_text(b.xmax) + ", " + number_text(b.ymax) +
                                "] (or closer than agent_radius to a wall)");
  }

  // expect
  if (s.expect) {
    const Expect& e = *s.expect;
    if (e.contacts && *e.contacts < 0)
      c.fail("expect.contacts", "must be >= 0, got " + std::to_string(*e.contacts));
    if (e.max_formation_error_rms)
      c.non_negative("expect.max_formation_error_rms", *e.max_formation_error_rms);
    if (e.max_time_to_goal) c.positive("expect.max_time_to_goal", *e.max_time_to_goal);
    if (e.outcome) c.one_of<Outcome>("expect.outcome", *e.outcome);
    if (e.min_clearance) c.non_negative("expect.min_clearance", *e.min_clearance);
    for (const ExpectVariant& variant : kExpectVariants)
      if ((e.*variant.under).reached_goal == false && (e.*variant.under).reason.empty())
        c.fail("expect." + std::string(variant.key) + ".reason",
               "a scene that does not reach its goal under this variant says why (reason: ...)");
  }
}

}  // namespace detail

}  // namespace formsim
