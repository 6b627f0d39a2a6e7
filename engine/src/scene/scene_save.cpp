// Scene saving: version-1 YAML through YAML::Emitter, every key in a fixed
// order (defaults included), flow style for the small maps and lists, doubles
// in shortest round-trip form (std::to_chars), so save(load(save(s))) ==
// save(s) byte for byte.
#include "formsim/io/atomic_file.hpp"
#include "formsim/scene/scene_io.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>

namespace formsim {

const char* to_string(Role role) {
  switch (role) {
    case Role::Leader: return "leader";
    case Role::Sbc: return "sbc";
    case Role::Ssc: return "ssc";
  }
  return "?";
}

namespace {

// Shortest text that parses back to exactly `v`; emitted as a plain scalar.
std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void key_num(YAML::Emitter& out, const char* key, double v) {
  out << YAML::Key << key << YAML::Value << num(v);
}

void flow_nums(YAML::Emitter& out, std::initializer_list<double> xs) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : xs) out << num(x);
  out << YAML::EndSeq;
}

void key_vec2(YAML::Emitter& out, const char* key, const Vec2& v) {
  out << YAML::Key << key << YAML::Value;
  flow_nums(out, {v.x(), v.y()});
}

void emit_obstacle(YAML::Emitter& out, const Obstacle& o) {
  out << YAML::BeginMap;
  switch (o.kind) {
    case Obstacle::Kind::Circle:
      out << YAML::Key << "circle" << YAML::Value << YAML::Flow << YAML::BeginMap;
      key_vec2(out, "center", o.center);
      key_num(out, "radius", o.radius);
      out << YAML::EndMap;
      break;
    case Obstacle::Kind::Box:
      out << YAML::Key << "box" << YAML::Value << YAML::Flow << YAML::BeginMap;
      key_vec2(out, "center", o.center);
      key_vec2(out, "size", o.size);
      key_num(out, "angle_deg", o.angle_deg);
      out << YAML::EndMap;
      break;
    case Obstacle::Kind::Polygon:
      out << YAML::Key << "polygon" << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "points" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const Vec2& p : o.points) flow_nums(out, {p.x(), p.y()});
      out << YAML::EndSeq;
      out << YAML::EndMap;
      break;
  }
  if (o.motion) {
    const ObstacleMotion& m = *o.motion;
    out << YAML::Key << "motion" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (m.kind == ObstacleMotion::Kind::Velocity) {
      key_vec2(out, "velocity", m.velocity);
    } else {
      out << YAML::Key << "waypoints" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const Vec2& p : m.waypoints) flow_nums(out, {p.x(), p.y()});
      out << YAML::EndSeq;
      key_num(out, "speed", m.speed);
      out << YAML::Key << "loop" << YAML::Value << m.loop;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emit_formation(YAML::Emitter& out, const FormationSpec& f) {
  out << YAML::Key << "formation" << YAML::Value << YAML::BeginMap;
  key_num(out, "spacing", f.spacing);
  key_num(out, "epsilon", f.epsilon);
  key_num(out, "offset", f.offset);
  key_num(out, "agent_radius", f.agent_radius);
  key_num(out, "max_speed", f.max_speed);
  key_num(out, "max_turn_rate_deg", f.max_turn_rate_deg);
  if (f.max_turn_accel_deg) key_num(out, "max_turn_accel_deg", *f.max_turn_accel_deg);
  if (f.max_accel) key_num(out, "max_accel", *f.max_accel);
  out << YAML::Key << "gains" << YAML::Value << YAML::Flow << YAML::BeginMap;
  key_num(out, "k1", f.gains.k1);
  key_num(out, "k2", f.gains.k2);
  out << YAML::EndMap;
  key_num(out, "settle_time", f.settle_time);
  // Randomness keys are written only when used, so plain scenes keep the
  // docs/design.md layout.
  if (f.start_jitter != 0) key_num(out, "start_jitter", f.start_jitter);
  if (f.reshape != FormationSpec{}.reshape) out << YAML::Key << "reshape" << YAML::Value << to_string(f.reshape);
  if (f.min_spacing) key_num(out, "min_spacing", *f.min_spacing);
  if (f.reshape_gain != FormationSpec{}.reshape_gain) key_num(out, "reshape_gain", f.reshape_gain);
  out << YAML::EndMap;
}

void emit_agents(YAML::Emitter& out, const std::vector<AgentSpec>& agents) {
  out << YAML::Key << "agents" << YAML::Value << YAML::BeginSeq;
  for (const AgentSpec& a : agents) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << a.id;
    out << YAML::Key << "role" << YAML::Value << to_string(a.role);
    if (a.role == Role::Sbc && a.leaders.size() == 1) {
      out << YAML::Key << "leader" << YAML::Value << a.leaders[0];
    } else if (a.role != Role::Leader || !a.leaders.empty()) {
      out << YAML::Key << "leaders" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const std::string& l : a.leaders) out << l;
      out << YAML::EndSeq;
    }
    out << YAML::Key << "pose" << YAML::Value;
    flow_nums(out, {a.x, a.y, a.theta_deg});
    if (a.slot) key_vec2(out, "slot", *a.slot);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void emit_leader(YAML::Emitter& out, const LeaderSpec& L) {
  out << YAML::Key << "leader" << YAML::Value << YAML::BeginMap;
  key_num(out, "speed", L.speed);
  key_vec2(out, "goal", L.goal);
  key_num(out, "goal_tolerance", L.goal_tolerance);
  out << YAML::Key << "planner" << YAML::Value << to_string(L.planner);
  out << YAML::Key << "sensor" << YAML::Value << YAML::Flow << YAML::BeginMap;
  key_num(out, "range", L.sensor.range);
  out << YAML::Key << "rays" << YAML::Value << L.sensor.rays;
  key_num(out, "rate_hz", L.sensor.rate_hz);
  if (L.sensor.noise != 0) key_num(out, "noise", L.sensor.noise);
  if (L.sensor.bearing_noise_deg != 0) key_num(out, "bearing_noise_deg", L.sensor.bearing_noise_deg);
  if (L.sensor.dropout != 0) key_num(out, "dropout", L.sensor.dropout);
  if (L.sensor.model != SensorSpec{}.model) out << YAML::Key << "model" << YAML::Value << to_string(L.sensor.model);
  out << YAML::EndMap;
  out << YAML::Key << "free_region_test" << YAML::Value << to_string(L.free_region_test);
  out << YAML::Key << "free_region_shape" << YAML::Value << to_string(L.free_region_shape);
  if (L.route != LeaderSpec{}.route) out << YAML::Key << "route" << YAML::Value << to_string(L.route);
  if (L.stall_time != LeaderSpec{}.stall_time) key_num(out, "stall_time", L.stall_time);
  if (L.predict_followers != LeaderSpec{}.predict_followers)
    out << YAML::Key << "predict_followers" << YAML::Value << L.predict_followers;
  out << YAML::EndMap;
}

}  // namespace

std::string save_scene_string(const Scene& s) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << s.version;
  out << YAML::Key << "name" << YAML::Value << s.name;

  out << YAML::Key << "time" << YAML::Value << YAML::Flow << YAML::BeginMap;
  key_num(out, "dt", s.time.dt);
  key_num(out, "duration", s.time.duration);
  out << YAML::Key << "seed" << YAML::Value << static_cast<unsigned long long>(s.time.seed);
  out << YAML::EndMap;

  if (s.bounds) {
    out << YAML::Key << "bounds" << YAML::Value;
    flow_nums(out, {s.bounds->xmin, s.bounds->ymin, s.bounds->xmax, s.bounds->ymax});
  }

  emit_formation(out, s.formation);
  if (s.formations.empty()) {
    emit_agents(out, s.agents);
    emit_leader(out, s.leader);
  } else {
    out << YAML::Key << "formations" << YAML::Value << YAML::BeginSeq;
    for (const FormationEntry& e : s.formations) {
      out << YAML::BeginMap;
      if (e.formation) emit_formation(out, *e.formation);
      emit_agents(out, e.agents);
      emit_leader(out, e.leader);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }

  out << YAML::Key << "obstacles" << YAML::Value;
  if (s.obstacles.empty()) {
    out << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
  } else {
    out << YAML::BeginSeq;
    for (const Obstacle& o : s.obstacles) emit_obstacle(out, o);
    out << YAML::EndSeq;
  }

  if (s.expect) {
    const Expect& e = *s.expect;
    out << YAML::Key << "expect" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (e.contacts) out << YAML::Key << "contacts" << YAML::Value << *e.contacts;
    if (e.reached_goal) out << YAML::Key << "reached_goal" << YAML::Value << *e.reached_goal;
    if (e.max_formation_error_rms) key_num(out, "max_formation_error_rms", *e.max_formation_error_rms);
    if (e.max_time_to_goal) key_num(out, "max_time_to_goal", *e.max_time_to_goal);
    if (e.outcome) out << YAML::Key << "outcome" << YAML::Value << *e.outcome;
    for (const ExpectVariant& variant : kExpectVariants) {
      const ExpectUnder& under = e.*variant.under;
      if (!under.reached_goal && under.reason.empty()) continue;
      out << YAML::Key << variant.key << YAML::Value << YAML::BeginMap;
      if (under.reached_goal) out << YAML::Key << "reached_goal" << YAML::Value << *under.reached_goal;
      if (!under.reason.empty()) out << YAML::Key << "reason" << YAML::Value << under.reason;
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!out.good()) throw std::runtime_error("cannot emit scene YAML: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

void save_scene_file(const Scene& scene, const std::string& path) {
  write_file_atomic(path, save_scene_string(scene));
}

}  // namespace formsim
