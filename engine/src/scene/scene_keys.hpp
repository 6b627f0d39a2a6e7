// Internal: the scene format's keys that map one to one onto a struct member
// (time, formation, leader, expect), each block a table of {key, member, how
// it is read and saved}. The reader, the writer and --set's known keys all
// walk these tables, so such a key is added in one row. The keys with
// structure of their own (agents, obstacles) are read and written by hand.
#pragma once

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

// The tables' scalar keys by the path of their map (`prefix` + block, nested
// blocks below it), and their nested maps, which --set may create.
enum class Block { Time, Formation, Leader, Expect, ExpectUnder };
void add_scalar_keys(Block block, const std::string& path,
                     std::map<std::string, std::set<std::string>>& keys,
                     std::set<std::string>& maps);

// Shortest text that parses back to exactly `v`; emitted as a plain scalar.
std::string number_text(double v);

}  // namespace formsim::detail
