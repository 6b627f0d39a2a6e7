// Internal: the scene format's keys that map one to one onto a struct member
// (time, formation, leader, expect, and the plain parts of an agent, an
// obstacle's shape and its motion), each block a table of {key, member, how
// it is read and saved}. The reader, the writer and --set's known keys all
// walk these tables, so such a key is added in one row. What depends on a
// value (an agent's leaders by role, which shape an obstacle has, a
// motion's kind) is read and written by hand around them.
#pragma once

#include "formsim/io/number_text.hpp"

#include "formsim/scene/scene.hpp"
#include "yaml_reader.hpp"

#include <map>
#include <set>
#include <string>

namespace formsim::detail {

// Each block's keys from the map `m`, in table order; then m.finish() is the caller's.
void read_keys(YamlReader& r, MapReader& m, TimeSpec& out);
void read_keys(YamlReader& r, MapReader& m, FormationSpec& out);
void read_keys(YamlReader& r, MapReader& m, LeaderSpec& out);
void read_keys(YamlReader& r, MapReader& m, Expect& out);
void read_keys(YamlReader& r, MapReader& m, ExpectUnder& out);

// Each block's keys into the open map, in table order, as each row says
// (always, when set, or when not the default).
void emit_keys(YAML::Emitter& out, const TimeSpec& v);
void emit_keys(YAML::Emitter& out, const FormationSpec& v);
void emit_keys(YAML::Emitter& out, const LeaderSpec& v);
void emit_keys(YAML::Emitter& out, const Expect& v);
void emit_keys(YAML::Emitter& out, const ExpectUnder& v);

// In add_scalar_keys' sets: the map takes any key (leader.planner_options,
// whose names the chosen planner checks).
inline constexpr const char* kAnyKey = "*";

// The tables' scalar keys by the path of their map (`prefix` + block, nested
// blocks below it), and their nested maps, which --set may create. The
// parts: an agent's keys before its leaders and pose, and after; each
// obstacle shape's; each motion kind's.
enum class Block {
  Time,
  Formation,
  Leader,
  Expect,
  ExpectUnder,
  AgentHead,
  AgentTail,
  Circle,
  Box,
  Polygon,
  Velocity,
  Waypoints
};
void read_keys(YamlReader& r, MapReader& m, Block part, AgentSpec& out);
void read_keys(YamlReader& r, MapReader& m, Block part, Obstacle& out);
void read_keys(YamlReader& r, MapReader& m, Block part, ObstacleMotion& out);
void emit_keys(YAML::Emitter& out, Block part, const AgentSpec& v);
void emit_keys(YAML::Emitter& out, Block part, const Obstacle& v);
void emit_keys(YAML::Emitter& out, Block part, const ObstacleMotion& v);
void add_scalar_keys(Block block, const std::string& path,
                     std::map<std::string, std::set<std::string>>& keys,
                     std::set<std::string>& maps);

// Shortest text that parses back to exactly `v`; emitted as a plain scalar.
using formsim::number_text;

}  // namespace formsim::detail
