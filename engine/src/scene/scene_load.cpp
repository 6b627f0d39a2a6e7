// Scene loading: YAML text -> yaml-cpp tree -> (overrides) -> strict read into
// the plain structs -> validate_scene. Every failure is a one-line SceneError;
// no yaml-cpp exception escapes.
//
// Overrides (--set key.path=value): errors in an override itself, and errors
// about a value that came from an override, are reported with the file name
// "--set" and line 0, e.g. "--set:0: formation.epsilon: must be >= 0 (got -1)".
#include "formsim/scene/scene_io.hpp"
#include "scene_keys.hpp"
#include "scene_overrides.hpp"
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

namespace {

using detail::line_of;
using detail::MapReader;
using detail::Val;
using detail::YamlReader;

void read_time(YamlReader& r, MapReader& top, Scene& s) {
  MapReader t(r, top.required("time"));
  detail::read_keys(r, t, s.time);
  t.finish();
}

void read_formation(YamlReader& r, const Val& v, FormationSpec& fs) {
  MapReader f(r, v);
  detail::read_keys(r, f, fs);
  f.finish();
}

void read_agents(YamlReader& r, MapReader& top, std::vector<AgentSpec>& agents) {
  const Val av = top.required("agents");
  for (const Val& e : r.list(av, "a list of agents")) {
    MapReader a(r, e);
    AgentSpec ag;
    detail::read_keys(r, a, detail::Block::AgentHead, ag);
    const Val rv = a.required("role");
    const std::string role = r.string(rv);
    const auto parsed = role_from_string(role);
    if (!parsed)
      r.fail(rv,
             "unknown role '" + role + "' (expected " + vocabulary_names<Role>(", ", " or ") + ")");
    ag.role = *parsed;
    switch (ag.role) {
      case Role::Leader:
        if (auto v = a.optional("leader")) r.fail(*v, "the leader follows no one; remove this key");
        if (auto v = a.optional("leaders"))
          r.fail(*v, "the leader follows no one; remove this key");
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
    detail::read_keys(r, a, detail::Block::AgentTail, ag);
    a.finish();
    agents.push_back(std::move(ag));
  }
}

void read_leader(YamlReader& r, MapReader& top, LeaderSpec& ls) {
  MapReader l(r, top.required("leader"));
  detail::read_keys(r, l, ls);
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
  const std::vector<Val> entries =
      r.list(fv, "a list of formations, each {agents: [...], leader: {...}}");
  if (entries.empty()) r.fail(fv, "must list at least one formation");
  s.formations.clear();
  s.single_spelling = false;
  for (const Val& e : entries) {
    MapReader m(r, e);
    FormationEntry fe;
    if (auto f = m.optional("formation")) {
      fe.own_formation = true;
      read_formation(r, *f, fe.formation);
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
    detail::read_keys(r, m, detail::Block::Velocity, out);
    for (const char* key : {"speed", "loop"})
      if (auto extra = m.optional(key))
        r.fail(*extra,
               "belongs to a waypoints motion; a velocity motion is just velocity: [vx, vy]");
  } else if (waypoints) {
    out.kind = ObstacleMotion::Kind::Waypoints;
    detail::read_keys(r, m, detail::Block::Waypoints, out);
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
      r.fail(
          e,
          "an obstacle is a mapping with one shape, circle: {...}, box: {...} or polygon: {...}, "
          "and optionally motion: {...}; got " +
              detail::describe(e.node));
    MapReader one(r, e);
    int shapes = 0;
    for (const char* k : kShapes) shapes += one.has(k) ? 1 : 0;
    if (shapes > 1 || (shapes == 0 && e.node.size() > 1 && !one.has("motion")))
      r.fail(e,
             "an obstacle has exactly one shape (circle, box or polygon), and optionally motion; "
             "got " +
                 std::to_string(e.node.size()) + " keys");
    Obstacle o;
    std::optional<Val> body;
    if ((body = one.optional("circle"))) {
      o.kind = Obstacle::Kind::Circle;
      MapReader b(r, *body);
      detail::read_keys(r, b, detail::Block::Circle, o);
      b.finish();
    } else if ((body = one.optional("box"))) {
      o.kind = Obstacle::Kind::Box;
      MapReader b(r, *body);
      detail::read_keys(r, b, detail::Block::Box, o);
      b.finish();
    } else if ((body = one.optional("polygon"))) {
      o.kind = Obstacle::Kind::Polygon;
      MapReader b(r, *body);
      detail::read_keys(r, b, detail::Block::Polygon, o);
      b.finish();
    } else {
      std::string k = "?";
      for (auto it = e.node.begin(); it != e.node.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() != "motion") {
          k = it->first.Scalar();
          break;
        }
      if (k == "?")
        r.fail(
            e,
            "a moving obstacle needs its shape too: circle: {...}, box: {...} or polygon: {...}");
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
  detail::read_keys(r, m, ex);
  for (const ExpectVariant& variant : kExpectVariants) {
    const auto uv = m.optional(variant.key);
    if (!uv) continue;
    MapReader u(r, *uv);
    detail::read_keys(r, u, ex.*variant.under);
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
    r.fail(rv,
           "a scene file is a mapping of keys (version, name, time, formation, agents, "
           "leader, ...); got " +
               detail::describe(root) + " at the top level");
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
    read_agents(r, top, s.formations.front().agents);
    read_leader(r, top, s.formations.front().leader);
  }
  resolve_formations(s);
  read_obstacles(r, top, s);
  read_expect(r, top, s);
  top.finish();
  return out;
}

std::size_t count_lines_before(const std::string& text, std::size_t pos) {
  return static_cast<std::size_t>(
      std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

// Records where each document starts; ignores everything else.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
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
    throw SceneError(
        name, line, "",
        "YAML syntax error: unexpected token (column " + std::to_string(b.column + 1) + ")");
  throw SceneError(name, line, "", "a second YAML document starts here; a scene file holds one");
}

}  // namespace

std::optional<Role> role_from_string(std::string_view name) { return from_string<Role>(name); }

namespace {
// Scene files are a few kB (the shipped ones are under 4 kB). yaml-cpp needs
// about 15 s and 1.2 GB to parse a 10 MB scene, so larger files are refused
// before parsing, with a message instead of a stall.
constexpr std::size_t kMaxSceneBytes = std::size_t{4} << 20;

SceneError too_large(const std::string& name, const std::string& size) {
  std::string msg = "the scene file is ";
  msg.append(size)
      .append(" bytes; scene files are limited to 4 MiB (")
      .append(std::to_string(kMaxSceneBytes))
      .append(" bytes)");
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
      throw SceneError(
          name, 1, "",
          "the scene file is empty (expected a mapping with version, name, time, ...)");
    std::set<std::string> overridden;
    if (!overrides.empty() && !root.IsMap())
      throw SceneError(name, std::max(1, line_of(root)), "",
                       "top level is not a mapping; cannot apply --set");
    for (const std::string& o : overrides) overridden.insert(detail::apply_scene_override(root, o));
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
    throw SceneError(
        name, e.mark.is_null() ? 0 : e.mark.line + 1, "",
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

}  // namespace formsim
