// Overrides (--set key.path=value) applied to the YAML tree before it is
// read, and the keys they may set. Errors in an override itself are
// reported with the file name "--set" and line 0.
#include "scene_overrides.hpp"
#include "formsim/scene/scene_io.hpp"
#include "scene_keys.hpp"
#include "yaml_reader.hpp"

#include "formsim/io/suggest.hpp"
#include "formsim/planning/planner_registry.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace formsim {

namespace {

using detail::line_of;

// Scalar keys that may be set even when absent from the file, by the path of
// their map (list indices written as []), and the optional maps that may be
// created on the way: the key tables' (scene_keys.hpp), and those of the
// blocks read by hand.
struct KnownKeys {
  std::map<std::string, std::set<std::string>> scalars;
  std::set<std::string> maps;
};
const KnownKeys& known_keys() {
  static const KnownKeys k = [] {
    KnownKeys k;
    // The keys read by hand (scene_keys.hpp says which and why).
    k.scalars = {
        {"", {"version", "name"}},
        {"agents[]", {"role", "leader"}},
    };
    // A formations entry must have its agents and leader, and may have a formation.
    k.maps = {"time", "formation", "leader", "expect", "formations[].formation"};
    using detail::Block;
    detail::add_scalar_keys(Block::Time, "time", k.scalars, k.maps);
    for (const Block part : {Block::AgentHead, Block::AgentTail})
      detail::add_scalar_keys(part, "agents[]", k.scalars, k.maps);
    detail::add_scalar_keys(Block::Circle, "obstacles[].circle", k.scalars, k.maps);
    detail::add_scalar_keys(Block::Box, "obstacles[].box", k.scalars, k.maps);
    detail::add_scalar_keys(Block::Polygon, "obstacles[].polygon", k.scalars, k.maps);
    for (const Block part : {Block::Velocity, Block::Waypoints})
      detail::add_scalar_keys(part, "obstacles[].motion", k.scalars, k.maps);
    // Each entry of `formations` has the same blocks as a single-formation scene.
    for (const std::string prefix : {"", "formations[]."}) {
      detail::add_scalar_keys(Block::Formation, prefix + "formation", k.scalars, k.maps);
      detail::add_scalar_keys(Block::Leader, prefix + "leader", k.scalars, k.maps);
    }
    k.scalars["formations[].agents[]"] = k.scalars.at("agents[]");
    detail::add_scalar_keys(Block::Expect, "expect", k.scalars, k.maps);
    for (const ExpectVariant& variant : kExpectVariants) {
      const std::string path = "expect." + std::string(variant.key);
      detail::add_scalar_keys(Block::ExpectUnder, path, k.scalars, k.maps);
      k.maps.insert(path);
    }
    return k;
  }();
  return k;
}
const std::map<std::string, std::set<std::string>>& known_scalars() { return known_keys().scalars; }
const std::set<std::string>& known_maps() { return known_keys().maps; }

struct Segment {
  std::string key;
  std::optional<std::size_t> index;
};

[[noreturn]] void set_fail(const std::string& path, const std::string& msg) {
  throw SceneError("--set", 0, path, msg);
}

// Applies one "a.b[2].c=value"; returns the normalised key path it set.
std::string apply_override(YAML::Node root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    set_fail(text, "expected key.path=value (e.g. formation.epsilon=5)");
  const std::string path = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  std::vector<Segment> segs;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    Segment seg;
    const auto br = part.find('[');
    if (br != std::string::npos) {
      if (part.back() != ']') set_fail(path, "bad list index in '" + part + "'");
      const std::string idx = part.substr(br + 1, part.size() - br - 2);
      std::size_t n = 0;
      const auto [p, ec] = std::from_chars(idx.data(), idx.data() + idx.size(), n);
      if (ec != std::errc() || p != idx.data() + idx.size() || idx.empty())
        set_fail(path, "bad list index in '" + part + "'");
      seg.index = n;
      part = part.substr(0, br);
    }
    if (part.empty()) set_fail(path, "empty key in the key path");
    seg.key = part;
    segs.push_back(seg);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    set_fail(path, "cannot parse value '" + value + "': " + e.msg);
  }
  if (parsed.IsMap() || parsed.IsSequence())
    set_fail(path, "--set takes a scalar value, got " + detail::describe(parsed));
  if (!parsed.IsDefined() || parsed.IsNull()) parsed = YAML::Node(value);  // "key=" sets ""

  YAML::Node node = root;
  std::string walked, schema;  // schema: path with [] for indices
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& seg = segs[i];
    const bool last = i + 1 == segs.size() && !seg.index;
    const std::string here = walked.empty() ? seg.key : walked + "." + seg.key;
    const std::string here_schema = schema.empty() ? seg.key : schema + "." + seg.key;
    if (!node.IsMap())
      set_fail(path, "'" + walked + "' is " + detail::describe(node) + ", not a mapping");
    YAML::Node child = node[seg.key];  // node is a map: non-const [] on a map is safe
    if (!child.IsDefined()) {
      node.remove(seg.key);  // undo any zombie
      const auto ks = known_scalars().find(schema);
      if (last && ks != known_scalars().end() &&
          (ks->second.count(seg.key) || ks->second.count(detail::kAnyKey))) {
        node[seg.key] = parsed;
        return here;
      }
      if (!seg.index && known_maps().count(here_schema)) {
        node[seg.key] = YAML::Node(YAML::NodeType::Map);
        node.reset(node[seg.key]);  // reset, not =: Node::operator= writes through
        walked = here;
        schema = here_schema;
        continue;
      }
      // The keys it could have meant: those here, and the settable ones.
      std::vector<std::string> near;
      for (auto it = node.begin(); it != node.end(); ++it)
        if (it->first.IsScalar()) near.push_back(it->first.Scalar());
      if (ks != known_scalars().end())
        for (const std::string& k : ks->second)
          if (k != detail::kAnyKey) near.push_back(k);
      set_fail(path, "no key '" + seg.key + "' " +
                         (walked.empty() ? "at the top level" : "in '" + walked + "'") +
                         " of this scene, and it is not a settable optional key" +
                         did_you_mean(seg.key, near));
    }
    walked = here;
    schema = here_schema;
    if (seg.index) {
      if (!child.IsSequence())
        set_fail(path, "'" + walked + "' is " + detail::describe(child) + ", not a list");
      if (*seg.index >= child.size())
        set_fail(path, "index " + std::to_string(*seg.index) + " is past the end of '" + walked +
                           "' (" + std::to_string(child.size()) + " entries)");
      // Appended, not "[" + ...: GCC 12 warns falsely (-Wstringop-overflow) on "literal" +
      // std::string.
      walked.append("[").append(std::to_string(*seg.index)).append("]");
      schema += "[]";
      if (i + 1 == segs.size()) {
        YAML::Node elem = child[*seg.index];
        if (elem.IsMap() || elem.IsSequence())
          set_fail(path, "'" + walked + "' is " + detail::describe(elem) +
                             "; --set changes scalars only");
        child[*seg.index] = parsed;
        return walked;
      }
      node.reset(child[*seg.index]);
      continue;
    }
    if (last) {
      if (child.IsMap() || child.IsSequence())
        set_fail(path, "'" + walked + "' is " + detail::describe(child) +
                           "; --set changes scalars only (set its keys one by one)");
      node[seg.key] = parsed;
      return walked;
    }
    node.reset(child);
  }
  set_fail(path, "bad key path");
}

}  // namespace

namespace detail {
std::string apply_scene_override(YAML::Node root, const std::string& text) {
  return apply_override(std::move(root), text);
}
}  // namespace detail

std::vector<std::string> scene_scalar_keys() {
  std::vector<std::string> out;
  for (const auto& [section, keys] : known_scalars())
    for (const std::string& k : keys) {
      if (k != detail::kAnyKey) {
        out.push_back(section.empty() ? k : section + "." + k);
        continue;
      }
      // A map of any names: those the registered planners' options have.
      std::set<std::string> named;
      for (const std::string& planner : planner_names())
        for (const PlannerOption& o : find_planner(planner)->options)
          if (named.insert(o.name).second) out.push_back(section + "." + o.name);
    }
  return out;
}

}  // namespace formsim
