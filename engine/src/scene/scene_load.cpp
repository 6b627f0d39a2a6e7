// Scene loading: YAML text -> yaml-cpp tree -> (overrides) -> strict read into
// the plain structs -> validate_scene. Every failure is a one-line SceneError;
// no yaml-cpp exception escapes.
//
// Overrides (--set key.path=value): errors in an override itself, and errors
// about a value that came from an override, are reported with the file name
// "--set" and line 0, e.g. "--set:0: formation.epsilon: must be >= 0 (got -1)".
#include "formsim/scene/scene_io.hpp"
#include "yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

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

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cur = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return row[b.size()];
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
  if (lower == ".nan" || lower == ".inf" || lower == "-.inf" || lower == "nan" ||
      lower == "inf" || lower == "-inf" || lower == "infinity" || lower == "-infinity")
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
  if (x < -2147483647LL || x > 2147483647LL) fail(v, "integer " + std::to_string(x) + " is out of range");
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
        reader_.fail(child(k), line, "duplicate key (first on line " + std::to_string(e.line) + ")");
    entries_.push_back({k, it->second, line});
  }
}

bool MapReader::has(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; });
}

std::optional<Val> MapReader::optional(const std::string& key) {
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
  reader_.fail(child(key), self_.line, "missing required key" + hint);
}

void MapReader::finish() const {
  for (const Entry& e : entries_)
    if (!e.used) reader_.fail(child(e.key), e.line, "unknown key");
}

}  // namespace detail

namespace {

using detail::line_of;
using detail::MapReader;
using detail::Val;
using detail::YamlReader;

void read_time(YamlReader& r, MapReader& top, Scene& s) {
  MapReader t(r, top.required("time"));
  s.time.dt = r.number(t.required("dt"));
  s.time.duration = r.number(t.required("duration"));
  if (auto v = t.optional("seed")) s.time.seed = r.unsigned_integer(*v);
  t.finish();
}

void read_formation(YamlReader& r, const Val& v, FormationSpec& fs) {
  MapReader f(r, v);
  fs.spacing = r.number(f.required("spacing"));
  if (auto v = f.optional("epsilon")) fs.epsilon = r.number(*v);
  if (auto v = f.optional("offset")) fs.offset = r.number(*v);
  if (auto v = f.optional("agent_radius")) fs.agent_radius = r.number(*v);
  if (auto v = f.optional("max_speed")) fs.max_speed = r.number(*v);
  if (auto v = f.optional("max_turn_rate_deg")) fs.max_turn_rate_deg = r.number(*v);
  if (auto v = f.optional("max_turn_accel_deg")) fs.max_turn_accel_deg = r.number(*v);
  if (auto v = f.optional("max_accel")) fs.max_accel = r.number(*v);
  if (auto g = f.optional("gains")) {
    MapReader gm(r, *g);
    if (auto v = gm.optional("k1")) fs.gains.k1 = r.number(*v);
    if (auto v = gm.optional("k2")) fs.gains.k2 = r.number(*v);
    gm.finish();
  }
  if (auto v = f.optional("settle_time")) fs.settle_time = r.number(*v);
  if (auto v = f.optional("start_jitter")) fs.start_jitter = r.number(*v);
  if (auto v = f.optional("reshape")) fs.reshape = r.string(*v);
  if (auto v = f.optional("min_spacing")) fs.min_spacing = r.number(*v);
  if (auto v = f.optional("reshape_gain")) fs.reshape_gain = r.number(*v);
  f.finish();
}

void read_agents(YamlReader& r, MapReader& top, std::vector<AgentSpec>& agents) {
  const Val av = top.required("agents");
  for (const Val& e : r.list(av, "a list of agents")) {
    MapReader a(r, e);
    AgentSpec ag;
    ag.id = r.string(a.required("id"));
    const Val rv = a.required("role");
    const std::string role = r.string(rv);
    const auto parsed = role_from_string(role);
    if (!parsed) r.fail(rv, "unknown role '" + role + "' (expected leader, sbc or ssc)");
    ag.role = *parsed;
    switch (ag.role) {
      case Role::Leader:
        if (auto v = a.optional("leader")) r.fail(*v, "the leader follows no one; remove this key");
        if (auto v = a.optional("leaders")) r.fail(*v, "the leader follows no one; remove this key");
        break;
      case Role::Sbc: {
        if (auto v = a.optional("leaders"))
          r.fail(*v, "an sbc follower has exactly one leader: write `leader: ID`, not `leaders`");
        ag.leaders.push_back(r.string(a.required("leader")));
        break;
      }
      case Role::Ssc: {
        if (auto v = a.optional("leader"))
          r.fail(*v, "an ssc follower has two leaders: write `leaders: [ID1, ID2]`, not `leader`");
        for (const Val& l : r.list(a.required("leaders"), "a list of two agent ids [ID1, ID2]"))
          ag.leaders.push_back(r.string(l));
        break;
      }
    }
    const auto pose = r.numbers(a.required("pose"), 3, "[x, y, theta_deg]");
    ag.x = pose[0];
    ag.y = pose[1];
    ag.theta_deg = pose[2];
    if (auto v = a.optional("slot")) ag.slot = r.vec2(*v);
    a.finish();
    agents.push_back(std::move(ag));
  }
}

void read_leader(YamlReader& r, MapReader& top, LeaderSpec& ls) {
  MapReader l(r, top.required("leader"));
  if (auto v = l.optional("speed")) ls.speed = r.number(*v);
  ls.goal = r.vec2(l.required("goal"));
  if (auto v = l.optional("goal_tolerance")) ls.goal_tolerance = r.number(*v);
  if (auto v = l.optional("planner")) ls.planner = r.string(*v);
  if (auto sv = l.optional("sensor")) {
    MapReader sm(r, *sv);
    if (auto v = sm.optional("range")) ls.sensor.range = r.number(*v);
    if (auto v = sm.optional("rays")) ls.sensor.rays = r.int32(*v);
    if (auto v = sm.optional("rate_hz")) ls.sensor.rate_hz = r.number(*v);
    if (auto v = sm.optional("noise")) ls.sensor.noise = r.number(*v);
    if (auto v = sm.optional("bearing_noise_deg")) ls.sensor.bearing_noise_deg = r.number(*v);
    if (auto v = sm.optional("dropout")) ls.sensor.dropout = r.number(*v);
    if (auto v = sm.optional("model")) ls.sensor.model = r.string(*v);
    sm.finish();
  }
  if (auto v = l.optional("free_region_test")) ls.free_region_test = r.string(*v);
  if (auto v = l.optional("free_region_shape")) ls.free_region_shape = r.string(*v);
  if (auto v = l.optional("route")) ls.route = r.string(*v);
  if (auto v = l.optional("stall_time")) ls.stall_time = r.number(*v);
  l.finish();
}

// Several formations: each entry has its own agents and leader and
// may have its own formation block; the top level then has neither agents
// nor leader, so that no agent can belong to two formations.
void read_formations(YamlReader& r, MapReader& top, const Val& fv, Scene& s) {
  for (const char* key : {"agents", "leader"})
    if (auto v = top.optional(key)) {
      const std::string set = r.overridden_under(key);
      if (!set.empty())
        throw SceneError("--set", 0, set,
                         "this scene has several formations: set formations[i]." + set +
                             " for each formation i instead");
      r.fail(*v, std::string("a scene with formations lists each formation's ") + key +
                     " inside its entry; remove the top-level " + key);
    }
  const std::vector<Val> entries = r.list(fv, "a list of formations, each {agents: [...], leader: {...}}");
  if (entries.empty()) r.fail(fv, "must list at least one formation");
  for (const Val& e : entries) {
    MapReader m(r, e);
    FormationEntry fe;
    if (auto f = m.optional("formation")) {
      fe.formation = FormationSpec{};
      read_formation(r, *f, *fe.formation);
    }
    read_agents(r, m, fe.agents);
    read_leader(r, m, fe.leader);
    m.finish();
    s.formations.push_back(std::move(fe));
  }
}

// motion: {velocity: [vx, vy]} or {waypoints: [[x, y], ...], speed: s, loop: b}.
ObstacleMotion read_motion(YamlReader& r, const Val& v) {
  MapReader m(r, v);
  ObstacleMotion out;
  const auto velocity = m.optional("velocity");
  const auto waypoints = m.optional("waypoints");
  if (velocity && waypoints)
    r.fail(*waypoints, "a motion has either velocity or waypoints, not both");
  if (velocity) {
    out.kind = ObstacleMotion::Kind::Velocity;
    out.velocity = r.vec2(*velocity, "[vx, vy]");
    for (const char* key : {"speed", "loop"})
      if (auto extra = m.optional(key))
        r.fail(*extra, "belongs to a waypoints motion; a velocity motion is just velocity: [vx, vy]");
  } else if (waypoints) {
    out.kind = ObstacleMotion::Kind::Waypoints;
    for (const Val& p : r.list(*waypoints, "a list of [x, y] waypoints"))
      out.waypoints.push_back(r.vec2(p));
    out.speed = r.number(m.required("speed"));
    if (auto l = m.optional("loop")) out.loop = r.boolean(*l);
  } else {
    m.finish();  // a misspelt key is the likelier mistake: name it
    r.fail(v, "a motion needs velocity: [vx, vy], or waypoints: [[x, y], ...] with speed: s");
  }
  m.finish();
  return out;
}

void read_obstacles(YamlReader& r, MapReader& top, Scene& s) {
  const auto ov = top.optional("obstacles");
  if (!ov) return;
  if (ov->node.IsNull()) return;  // "obstacles:" with nothing: none
  static const char* const kShapes[] = {"circle", "box", "polygon"};
  for (const Val& e : r.list(*ov, "a list of obstacles")) {
    if (!e.node.IsMap())
      r.fail(e, "an obstacle is a mapping with one shape, circle: {...}, box: {...} or polygon: {...}, "
                "and optionally motion: {...}; got " + detail::describe(e.node));
    MapReader one(r, e);
    int shapes = 0;
    for (const char* k : kShapes) shapes += one.has(k) ? 1 : 0;
    if (shapes > 1 || (shapes == 0 && e.node.size() > 1 && !one.has("motion")))
      r.fail(e, "an obstacle has exactly one shape (circle, box or polygon), and optionally motion; got " +
                    std::to_string(e.node.size()) + " keys");
    Obstacle o;
    std::optional<Val> body;
    if ((body = one.optional("circle"))) {
      o.kind = Obstacle::Kind::Circle;
      MapReader b(r, *body);
      o.center = r.vec2(b.required("center"));
      o.radius = r.number(b.required("radius"));
      b.finish();
    } else if ((body = one.optional("box"))) {
      o.kind = Obstacle::Kind::Box;
      MapReader b(r, *body);
      o.center = r.vec2(b.required("center"));
      o.size = r.vec2(b.required("size"), "[width, height]");
      if (auto v = b.optional("angle_deg")) o.angle_deg = r.number(*v);
      b.finish();
    } else if ((body = one.optional("polygon"))) {
      o.kind = Obstacle::Kind::Polygon;
      MapReader b(r, *body);
      for (const Val& p : r.list(b.required("points"), "a list of [x, y] points"))
        o.points.push_back(r.vec2(p));
      b.finish();
    } else {
      std::string k = "?";
      for (auto it = e.node.begin(); it != e.node.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() != "motion") {
          k = it->first.Scalar();
          break;
        }
      if (k == "?")
        r.fail(e, "a moving obstacle needs its shape too: circle: {...}, box: {...} or polygon: {...}");
      r.fail(e.path + "." + k, e.line, "unknown obstacle kind (expected circle, box or polygon)");
    }
    if (auto mv = one.optional("motion")) o.motion = read_motion(r, *mv);
    one.finish();
    s.obstacles.push_back(std::move(o));
  }
}

void read_expect(YamlReader& r, MapReader& top, Scene& s) {
  const auto ev = top.optional("expect");
  if (!ev) return;
  MapReader m(r, *ev);
  Expect ex;
  if (auto v = m.optional("contacts")) ex.contacts = r.int32(*v);
  if (auto v = m.optional("reached_goal")) ex.reached_goal = r.boolean(*v);
  if (auto v = m.optional("max_formation_error_rms")) ex.max_formation_error_rms = r.number(*v);
  if (auto v = m.optional("max_time_to_goal")) ex.max_time_to_goal = r.number(*v);
  if (auto v = m.optional("outcome")) ex.outcome = r.string(*v);
  for (const ExpectVariant& variant : kExpectVariants) {
    const auto uv = m.optional(variant.key);
    if (!uv) continue;
    ExpectUnder& under = ex.*variant.under;
    MapReader u(r, *uv);
    if (auto v = u.optional("reached_goal")) under.reached_goal = r.boolean(*v);
    if (auto v = u.optional("reason")) under.reason = r.string(*v);
    u.finish();
  }
  m.finish();
  s.expect = ex;
}

LoadedScene read_scene(const YAML::Node& root, const std::string& file,
                       const std::set<std::string>& overridden) {
  LoadedScene out;
  YamlReader r(file, out.lines, overridden);
  Val rv{root, "", std::max(1, line_of(root))};
  if (!root.IsMap())
    r.fail(rv, "a scene file is a mapping of keys (version, name, time, formation, agents, "
               "leader, ...); got " + detail::describe(root) + " at the top level");
  MapReader top(r, rv);
  Scene& s = out.scene;
  const Val vv = top.required("version");
  const long long version = r.integer(vv);
  if (version != 1)
    r.fail(vv, "unsupported version " + std::to_string(version) + "; this formsim reads version 1");
  s.version = 1;
  s.name = r.string(top.required("name"));
  read_time(r, top, s);
  if (auto b = top.optional("bounds")) {
    const auto xs = r.numbers(*b, 4, "[xmin, ymin, xmax, ymax]");
    s.bounds = Bounds{xs[0], xs[1], xs[2], xs[3]};
  }
  read_formation(r, top.required("formation"), s.formation);
  if (auto fv = top.optional("formations")) {
    read_formations(r, top, *fv, s);
  } else {
    read_agents(r, top, s.agents);
    read_leader(r, top, s.leader);
  }
  read_obstacles(r, top, s);
  read_expect(r, top, s);
  top.finish();
  return out;
}

// ---- overrides ------------------------------------------------------------

// Scalar keys that may be set even when absent from the file, by the path of
// their map (list indices written as []), and the optional maps that may be
// created on the way.
const std::map<std::string, std::set<std::string>>& known_scalars() {
  static const std::map<std::string, std::set<std::string>> k = [] {
    std::map<std::string, std::set<std::string>> m = {
        {"", {"version", "name"}},
        {"time", {"dt", "duration", "seed"}},
        {"formation",
         {"spacing", "epsilon", "offset", "agent_radius", "max_speed", "max_turn_rate_deg",
          "max_turn_accel_deg", "max_accel", "settle_time", "start_jitter", "reshape", "min_spacing",
          "reshape_gain"}},
        {"formation.gains", {"k1", "k2"}},
        {"agents[]", {"id", "role", "leader"}},
        {"leader",
         {"speed", "goal_tolerance", "planner", "free_region_test", "free_region_shape", "route",
          "stall_time"}},
        {"leader.sensor",
         {"range", "rays", "rate_hz", "noise", "bearing_noise_deg", "dropout", "model"}},
        {"obstacles[].circle", {"radius"}},
        {"obstacles[].box", {"angle_deg"}},
        {"obstacles[].motion", {"speed", "loop"}},
        {"expect",
         {"contacts", "reached_goal", "max_formation_error_rms", "max_time_to_goal", "outcome"}},
    };
    for (const ExpectVariant& variant : kExpectVariants)
      m["expect." + std::string(variant.key)] = {"reached_goal", "reason"};
    // Each entry of `formations` has the same blocks as a single-formation scene.
    for (const char* block : {"formation", "formation.gains", "agents[]", "leader", "leader.sensor"})
      m["formations[]." + std::string(block)] = m.at(block);
    return m;
  }();
  return k;
}
const std::set<std::string>& known_maps() {
  static const std::set<std::string> k = [] {
    std::set<std::string> m = {"time",
                               "formation",
                               "formation.gains",
                               "leader",
                               "leader.sensor",
                               "expect",
                               "formations[].formation",
                               "formations[].formation.gains",
                               "formations[].leader.sensor"};
    for (const ExpectVariant& variant : kExpectVariants) m.insert("expect." + std::string(variant.key));
    return m;
  }();
  return k;
}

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
    std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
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
    if (!node.IsMap()) set_fail(path, "'" + walked + "' is " + detail::describe(node) + ", not a mapping");
    YAML::Node child = node[seg.key];  // node is a map: non-const [] on a map is safe
    if (!child.IsDefined()) {
      node.remove(seg.key);  // undo any zombie
      const auto ks = known_scalars().find(schema);
      if (last && ks != known_scalars().end() && ks->second.count(seg.key)) {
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
      set_fail(path, "no key '" + seg.key + "' " +
                         (walked.empty() ? "at the top level" : "in '" + walked + "'") +
                         " of this scene, and it is not a settable optional key");
    }
    walked = here;
    schema = here_schema;
    if (seg.index) {
      if (!child.IsSequence()) set_fail(path, "'" + walked + "' is " + detail::describe(child) + ", not a list");
      if (*seg.index >= child.size())
        set_fail(path, "index " + std::to_string(*seg.index) + " is past the end of '" + walked +
                           "' (" + std::to_string(child.size()) + " entries)");
      walked += "[" + std::to_string(*seg.index) + "]";
      schema += "[]";
      if (i + 1 == segs.size()) {
        YAML::Node elem = child[*seg.index];
        if (elem.IsMap() || elem.IsSequence())
          set_fail(path, "'" + walked + "' is " + detail::describe(elem) + "; --set changes scalars only");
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

std::size_t count_lines_before(const std::string& text, std::size_t pos) {
  return static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

// Records where each document starts; ignores everything else.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Rejects streams of several documents. Never uses YAML::LoadAll: in
// yaml-cpp 0.7 it loops forever, allocating, on a stray token such as a
// leading ',' (jbeder/yaml-cpp#1040, fixed upstream by PR #1319), because the
// parser reports a new document without consuming anything. Here at most two
// documents are parsed, and a second one starting where the first did is
// that stuck token: reported as a syntax error.
void check_single_document(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts h;
  while (h.starts.size() < 2 && parser.HandleNextDocument(h)) {
  }
  if (h.starts.size() < 2) return;
  const YAML::Mark& a = h.starts[0];
  const YAML::Mark& b = h.starts[1];
  const int line = b.is_null() ? 0 : b.line + 1;
  if (a.pos == b.pos)
    throw SceneError(name, line, "",
                     "YAML syntax error: unexpected token (column " + std::to_string(b.column + 1) + ")");
  throw SceneError(name, line, "", "a second YAML document starts here; a scene file holds one");
}

}  // namespace

std::optional<Role> role_from_string(std::string_view name) {
  if (name == "leader") return Role::Leader;
  if (name == "sbc") return Role::Sbc;
  if (name == "ssc") return Role::Ssc;
  return std::nullopt;
}

namespace {
// Scene files are a few kB (the shipped ones are under 4 kB). yaml-cpp needs
// about 15 s and 1.2 GB to parse a 10 MB scene, so larger files are refused
// before parsing, with a message instead of a stall.
constexpr std::size_t kMaxSceneBytes = std::size_t{4} << 20;

SceneError too_large(const std::string& name, const std::string& size) {
  std::string msg = "the scene file is ";
  msg.append(size).append(" bytes; scene files are limited to 4 MiB (")
      .append(std::to_string(kMaxSceneBytes)).append(" bytes)");
  return SceneError(name, 0, "", msg);
}
}  // namespace

LoadedScene load_scene_string(const std::string& text, const std::string& name,
                              const std::vector<std::string>& overrides) {
  if (text.size() > kMaxSceneBytes) throw too_large(name, std::to_string(text.size()));
  try {
    const auto nul = text.find('\0');
    if (nul != std::string::npos)
      throw SceneError(name, static_cast<int>(count_lines_before(text, nul)) + 1, "",
                       "contains NUL bytes: not a YAML text file");
    check_single_document(text, name);
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull())
      throw SceneError(name, 1, "", "the scene file is empty (expected a mapping with version, name, time, ...)");
    std::set<std::string> overridden;
    if (!overrides.empty() && !root.IsMap())
      throw SceneError(name, std::max(1, line_of(root)), "", "top level is not a mapping; cannot apply --set");
    for (const std::string& o : overrides) overridden.insert(apply_override(root, o));
    LoadedScene out = read_scene(root, name, overridden);
    try {
      validate_scene(out.scene, name, out.lines);
    } catch (const SceneError& e) {
      if (overridden.count(e.key_path()))
        throw SceneError("--set", 0, e.key_path(), e.message() + " (set by --set)");
      throw;
    }
    return out;
  } catch (const SceneError&) {
    throw;
  } catch (const YAML::ParserException& e) {
    throw SceneError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "",
                     "YAML syntax error: " + e.msg +
                         (e.mark.is_null() ? "" : " (column " + std::to_string(e.mark.column + 1) + ")"));
  } catch (const YAML::Exception& e) {
    throw SceneError(name, e.mark.is_null() ? 0 : e.mark.line + 1, "", "YAML error: " + e.msg);
  } catch (const std::exception& e) {
    throw SceneError(name, 0, "", std::string("cannot read scene: ") + e.what());
  }
}

LoadedScene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(path, 0, "", "cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, "", std::string("cannot read: ") + std::strerror(errno));
  if (std::filesystem::is_regular_file(path, ec)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxSceneBytes) throw too_large(path, std::to_string(size));
  }
  // Never more than one byte past the limit, also from pipes or /dev/zero.
  std::string text;
  char chunk[65536];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxSceneBytes) {
      std::string more = "more than ";
      throw too_large(path, more.append(std::to_string(kMaxSceneBytes)));
    }
  }
  if (in.bad()) throw SceneError(path, 0, "", std::string("cannot read: ") + std::strerror(errno));
  return load_scene_string(text, path, overrides);
}

std::vector<std::string> scene_scalar_keys() {
  std::vector<std::string> out;
  for (const auto& [section, keys] : known_scalars())
    for (const std::string& k : keys) out.push_back(section.empty() ? k : section + "." + k);
  return out;
}

}  // namespace formsim
