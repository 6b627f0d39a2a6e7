// The strict YAML readers behind the scene loader (yaml_reader.hpp): typed
// scalars with one-line errors, and maps that reject keys never read.
#include "yaml_reader.hpp"

#include "formsim/io/suggest.hpp"
#include "formsim/scene/scene_io.hpp"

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

namespace detail {

int line_of(const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.is_null() || m.line < 0 ? 0 : m.line + 1;
}

namespace {
std::string clip(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (c == '\n' || c == '\r') ? ' ' : c;
  if (s.size() > 40) out += "...";
  return out;
}

}  // namespace

namespace {
// What a missing required key looks like when written, by its key path
// (list indices as []): the message says how to fix it.
std::string example_for(const std::string& path) {
  std::string p;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '[') {
      p += "[]";
      i = path.find(']', i);
      if (i == std::string::npos) break;
    } else {
      p += path[i];
    }
  }
  static const std::map<std::string, std::string> kExamples = {
      {"version", "version: 1"},
      {"name", "name: my-scene"},
      {"time", "time: {duration: 60} (dt defaults to 0.01 s, seed to 1)"},
      {"time.duration", "duration: 60 (s, when the run ends at the latest)"},
      {"formation", "formation: {spacing: 20, epsilon: 3, agent_radius: 1.8}"},
      {"agents", "agents: [{id: A1, role: leader, pose: [x, y, theta_deg]}, ...]"},
      {"leader", "leader: {goal: [x, y], speed: 5}"},
      {"leader.goal", "goal: [x, y]"},
      {"agents[].pose", "pose: [x, y, theta_deg]"},
      {"agents[].leader", "leader: ID (the agent this sbc follower keeps bearing to)"},
      {"agents[].leaders",
       "leaders: [ID1, ID2] (the two agents this ssc follower keeps "
       "distance to)"},
  };
  const std::string key = p.rfind("formations[].", 0) == 0 ? p.substr(13) : p;
  const auto it = kExamples.find(key);
  return it == kExamples.end() ? "" : ": write " + it->second;
}
}  // namespace

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return "\"" + clip(node.Scalar()) + "\"";
}

void YamlReader::fail(const std::string& path, int line, const std::string& message) const {
  if (overridden_.count(path)) throw SceneError("--set", 0, path, message + " (set by --set)");
  throw SceneError(file_, line, path, message);
}

void YamlReader::scalar_or_fail(const Val& v, const std::string& wanted) const {
  if (!v.node.IsScalar()) fail(v, "must be " + wanted + ", got " + describe(v.node));
}

double YamlReader::number(const Val& v) {
  record(v);
  scalar_or_fail(v, "a number");
  const std::string& s = v.node.Scalar();
  if (v.node.Tag() == "!") fail(v, "must be a number, got the quoted string \"" + clip(s) + "\"");
  std::string t = s;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  std::string lower = t;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == ".inf" || lower == "-.inf" || lower == "nan" || lower == "inf" ||
      lower == "-inf" || lower == "infinity" || lower == "-infinity")
    fail(v, "must be a finite number, got " + clip(s));
  double d = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), d);
  if (ec == std::errc::result_out_of_range)
    fail(v, "number " + clip(s) + " is out of range for a double");
  if (ec != std::errc() || ptr != t.data() + t.size() || t.empty())
    fail(v, "must be a number, got \"" + clip(s) + "\"");
  if (!std::isfinite(d)) fail(v, "must be a finite number, got " + clip(s));
  return d;
}

long long YamlReader::integer(const Val& v) {
  record(v);
  scalar_or_fail(v, "an integer");
  const std::string& s = v.node.Scalar();
  if (v.node.Tag() == "!") fail(v, "must be an integer, got the quoted string \"" + clip(s) + "\"");
  std::string t = s;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  long long out = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (ec == std::errc::result_out_of_range) fail(v, "integer " + clip(s) + " is out of range");
  if (ec != std::errc() || ptr != t.data() + t.size() || t.empty())
    fail(v, "must be an integer, got \"" + clip(s) + "\"");
  return out;
}

std::uint64_t YamlReader::unsigned_integer(const Val& v) {
  record(v);
  scalar_or_fail(v, "a non-negative integer");
  const std::string& s = v.node.Scalar();
  std::string t = s;
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (!t.empty() && t[0] == '-') {
    (void)integer(v);  // "abc"-style errors first
    fail(v, "must be a non-negative integer, got " + clip(s));
  }
  if (v.node.Tag() == "!")
    fail(v, "must be a non-negative integer, got the quoted string \"" + clip(s) + "\"");
  std::uint64_t out = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (ec == std::errc::result_out_of_range) fail(v, "integer " + clip(s) + " is out of range");
  if (ec != std::errc() || ptr != t.data() + t.size() || t.empty())
    fail(v, "must be a non-negative integer, got \"" + clip(s) + "\"");
  return out;
}

int YamlReader::int32(const Val& v) {
  const long long x = integer(v);
  if (x < -2147483647LL || x > 2147483647LL)
    fail(v, "integer " + std::to_string(x) + " is out of range");
  return static_cast<int>(x);
}

bool YamlReader::boolean(const Val& v) {
  record(v);
  scalar_or_fail(v, "true or false");
  const std::string& s = v.node.Scalar();
  if (v.node.Tag() != "!") {
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(v, "must be true or false, got \"" + clip(s) + "\"");
}

std::string YamlReader::string(const Val& v) {
  record(v);
  scalar_or_fail(v, "a string");
  return v.node.Scalar();
}

std::vector<Val> YamlReader::list(const Val& v, const std::string& what) {
  record(v);
  if (!v.node.IsSequence()) fail(v, "must be " + what + ", got " + describe(v.node));
  std::vector<Val> out;
  out.reserve(v.node.size());
  std::size_t i = 0;
  for (const YAML::Node& item : v.node) {
    Val e{item, v.path + "[" + std::to_string(i++) + "]", line_of(item)};
    if (e.line == 0) e.line = v.line;
    record(e);
    out.push_back(e);
  }
  return out;
}

std::vector<double> YamlReader::numbers(const Val& v, std::size_t n, const std::string& shape) {
  record(v);
  if (!v.node.IsSequence()) fail(v, "must be a list " + shape + ", got " + describe(v.node));
  if (v.node.size() != n)
    fail(v, "must be a list of " + std::to_string(n) + " numbers " + shape + ", got " +
                std::to_string(v.node.size()));
  std::vector<double> out;
  for (const Val& e : list(v, "a list " + shape)) out.push_back(number(e));
  return out;
}

Vec2 YamlReader::vec2(const Val& v, const std::string& shape) {
  const auto xs = numbers(v, 2, shape);
  return {xs[0], xs[1]};
}

MapReader::MapReader(YamlReader& reader, const Val& v) : reader_(reader), self_(v) {
  reader_.record(v);
  if (!v.node.IsMap()) reader_.fail(v, "must be a mapping of keys, got " + describe(v.node));
  for (auto it = v.node.begin(); it != v.node.end(); ++it) {
    const YAML::Node key = it->first;
    int line = line_of(key);
    if (line == 0) line = v.line;
    if (!key.IsScalar())
      reader_.fail(v.path, line, "keys must be plain words, got " + describe(key));
    const std::string k = key.Scalar();
    for (const Entry& e : entries_)
      if (e.key == k)
        reader_.fail(child(k), line,
                     "duplicate key (first on line " + std::to_string(e.line) + ")");
    entries_.push_back({k, it->second, line});
  }
}

bool MapReader::has(const std::string& key) const {
  asked_.push_back(key);
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.key == key; });
}

std::vector<std::string> MapReader::keys() const {
  std::vector<std::string> out;
  for (const Entry& e : entries_) out.push_back(e.key);
  return out;
}

std::optional<Val> MapReader::optional(const std::string& key) {
  asked_.push_back(key);
  for (Entry& e : entries_) {
    if (e.key != key) continue;
    e.used = true;
    Val v{e.value, child(key), e.line};
    reader_.record(v);
    return v;
  }
  return std::nullopt;
}

Val MapReader::required(const std::string& key) {
  if (auto v = optional(key)) return *v;
  std::string hint;
  for (const Entry& e : entries_)
    if (!e.used && edit_distance(e.key, key) <= (key.size() > 5 ? 2u : 1u)) {
      hint = " (is '" + e.key + "' on line " + std::to_string(e.line) + " a misspelling?)";
      break;
    }
  if (hint.empty()) hint = example_for(child(key));
  reader_.fail(child(key), self_.line, "missing required key" + hint);
}

void MapReader::finish() const {
  for (const Entry& e : entries_)
    if (!e.used) reader_.fail(child(e.key), e.line, "unknown key" + did_you_mean(e.key, asked_));
}

}  // namespace detail

}  // namespace formsim
