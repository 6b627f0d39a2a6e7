// Scene saving: version-1 YAML through YAML::Emitter, every key in a fixed
// order (defaults included), flow style for the small maps and lists, doubles
// in shortest round-trip form (std::to_chars), so save(load(save(s))) ==
// save(s) byte for byte.
#include "formsim/io/atomic_file.hpp"
#include "formsim/scene/scene_io.hpp"
#include "scene_keys.hpp"

#include <yaml-cpp/yaml.h>

namespace formsim {

namespace {

using detail::Block;
using detail::emit_keys;
std::string num(double v) { return detail::number_text(v); }

void flow_nums(YAML::Emitter& out, std::initializer_list<double> xs) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double x : xs) out << num(x);
  out << YAML::EndSeq;
}

void emit_obstacle(YAML::Emitter& out, const Obstacle& o) {
  out << YAML::BeginMap;
  switch (o.kind) {
    case Obstacle::Kind::Circle:
      out << YAML::Key << "circle" << YAML::Value << YAML::Flow << YAML::BeginMap;
      emit_keys(out, Block::Circle, o);
      out << YAML::EndMap;
      break;
    case Obstacle::Kind::Box:
      out << YAML::Key << "box" << YAML::Value << YAML::Flow << YAML::BeginMap;
      emit_keys(out, Block::Box, o);
      out << YAML::EndMap;
      break;
    case Obstacle::Kind::Polygon:
      out << YAML::Key << "polygon" << YAML::Value << YAML::Flow << YAML::BeginMap;
      emit_keys(out, Block::Polygon, o);
      out << YAML::EndMap;
      break;
  }
  if (o.motion) {
    const ObstacleMotion& m = *o.motion;
    out << YAML::Key << "motion" << YAML::Value << YAML::Flow << YAML::BeginMap;
    emit_keys(out, m.kind == ObstacleMotion::Kind::Velocity ? Block::Velocity : Block::Waypoints,
              m);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void emit_formation(YAML::Emitter& out, const FormationSpec& f) {
  out << YAML::Key << "formation" << YAML::Value << YAML::BeginMap;
  emit_keys(out, f);
  out << YAML::EndMap;
}

void emit_agents(YAML::Emitter& out, const std::vector<AgentSpec>& agents) {
  out << YAML::Key << "agents" << YAML::Value << YAML::BeginSeq;
  for (const AgentSpec& a : agents) {
    out << YAML::Flow << YAML::BeginMap;
    emit_keys(out, Block::AgentHead, a);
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
    emit_keys(out, Block::AgentTail, a);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void emit_leader(YAML::Emitter& out, const LeaderSpec& L) {
  out << YAML::Key << "leader" << YAML::Value << YAML::BeginMap;
  emit_keys(out, L);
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
  emit_keys(out, s.time);
  out << YAML::EndMap;

  if (s.bounds) {
    out << YAML::Key << "bounds" << YAML::Value;
    flow_nums(out, {s.bounds->xmin, s.bounds->ymin, s.bounds->xmax, s.bounds->ymax});
  }

  if (s.spelt_single()) {
    // The one entry's parameters are the top-level block: they are what runs.
    const FormationEntry& e = s.formations.front();
    emit_formation(out, e.formation);
    emit_agents(out, e.agents);
    emit_leader(out, e.leader);
  } else {
    emit_formation(out, s.formation);
    out << YAML::Key << "formations" << YAML::Value << YAML::BeginSeq;
    for (const FormationEntry& e : s.formations) {
      out << YAML::BeginMap;
      if (e.own_formation) emit_formation(out, e.formation);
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
    emit_keys(out, e);
    for (const ExpectVariant& variant : kExpectVariants) {
      const ExpectUnder& under = e.*variant.under;
      if (!under.reached_goal && under.reason.empty()) continue;
      out << YAML::Key << variant.key << YAML::Value << YAML::BeginMap;
      emit_keys(out, under);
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
