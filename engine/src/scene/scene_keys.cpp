// The key tables of scene_keys.hpp. A row names the key, the member it
// fills (its type says how it is read and written, its initialiser is the
// default) and when it is saved; the order of the rows is the order keys are
// read, and so which of two bad keys is reported, and the order they are saved.
#include "scene_keys.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>

namespace formsim::detail {

namespace {

using KeyMap = std::map<std::string, std::set<std::string>>;

// How a value of type T is read from and written to YAML. `shape`, when not
// null, describes a list value in errors ("[width, height]").
template <class T>
struct Codec;
template <>
struct Codec<double> {
  static double read(YamlReader& r, const Val& v, const char*) { return r.number(v); }
  static void emit(YAML::Emitter& out, double x) { out << number_text(x); }
};
template <>
struct Codec<int> {
  static int read(YamlReader& r, const Val& v, const char*) { return r.int32(v); }
  static void emit(YAML::Emitter& out, int x) { out << x; }
};
template <>
struct Codec<std::uint64_t> {
  static std::uint64_t read(YamlReader& r, const Val& v, const char*) {
    return r.unsigned_integer(v);
  }
  static void emit(YAML::Emitter& out, std::uint64_t x) {
    out << static_cast<unsigned long long>(x);
  }
};
template <>
struct Codec<bool> {
  static bool read(YamlReader& r, const Val& v, const char*) { return r.boolean(v); }
  static void emit(YAML::Emitter& out, bool x) { out << x; }
};
template <>
struct Codec<std::string> {
  static std::string read(YamlReader& r, const Val& v, const char*) { return r.string(v); }
  static void emit(YAML::Emitter& out, const std::string& x) { out << x; }
};
template <>
struct Codec<Vec2> {
  static Vec2 read(YamlReader& r, const Val& v, const char* shape) {
    return shape ? r.vec2(v, shape) : r.vec2(v);
  }
  static void emit(YAML::Emitter& out, const Vec2& x) {
    out << YAML::Flow << YAML::BeginSeq << number_text(x.x()) << number_text(x.y()) << YAML::EndSeq;
  }
};
// A list of points, each [x, y]; `shape` says what the list is.
template <>
struct Codec<std::vector<Vec2>> {
  static std::vector<Vec2> read(YamlReader& r, const Val& v, const char* shape) {
    std::vector<Vec2> out;
    for (const Val& p : r.list(v, shape ? shape : "a list of [x, y] points"))
      out.push_back(r.vec2(p));
    return out;
  }
  static void emit(YAML::Emitter& out, const std::vector<Vec2>& x) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const Vec2& p : x) Codec<Vec2>::emit(out, p);
    out << YAML::EndSeq;
  }
};
template <Vocabulary E>
struct Codec<E> {
  static E read(YamlReader& r, const Val& v, const char*) { return r.name<E>(v); }
  static void emit(YAML::Emitter& out, E x) { out << to_string(x); }
};
// A map of names to numbers (leader.planner_options): which names are valid
// is the planner's to say, checked by validation.
template <>
struct Codec<std::map<std::string, double>> {
  static std::map<std::string, double> read(YamlReader& r, const Val& v, const char*) {
    MapReader m(r, v);
    std::map<std::string, double> out;
    for (const std::string& key : m.keys()) out[key] = r.number(m.required(key));
    m.finish();
    return out;
  }
  static void emit(YAML::Emitter& out, const std::map<std::string, double>& x) {
    out << YAML::Flow << YAML::BeginMap;
    for (const auto& [key, value] : x) out << YAML::Key << key << YAML::Value << number_text(value);
    out << YAML::EndMap;
  }
};
template <class T>
struct Codec<std::optional<T>> {
  static std::optional<T> read(YamlReader& r, const Val& v, const char* shape) {
    return Codec<T>::read(r, v, shape);
  }
  static void emit(YAML::Emitter& out, const std::optional<T>& x) { Codec<T>::emit(out, *x); }
};

template <class S>
struct Field {
  const char* key;
  bool required;
  bool scalar;  // --set may set it; a list (leader.goal) it may not
  bool open;    // a map whose every key --set may set (kAnyKey)
  void (*read)(YamlReader&, const Val&, S&);
  bool (*saved)(const S&);
  void (*emit)(YAML::Emitter&, const S&);  // the value
  // A nested block: its keys under `path`.
  void (*nested)(const std::string& path, KeyMap&, std::set<std::string>&) = nullptr;
};

template <auto M>
struct MemberOf;
template <class S, class T, T S::*M>
struct MemberOf<M> {
  using Owner = S;
  using Type = T;
};

enum class Save { Always, IfSet, IfChanged };

// A list value ([x, y], a list of points) is no scalar: --set cannot set it.
template <class T>
constexpr bool kIsList = std::is_same_v<T, Vec2> || std::is_same_v<T, std::vector<Vec2>>;
template <class T>
constexpr bool kIsList<std::optional<T>> = kIsList<T>;
template <class T>
constexpr bool kIsOpenMap = std::is_same_v<T, std::map<std::string, double>>;

template <auto M, Save save, bool required = false, const char* shape = nullptr>
constexpr Field<typename MemberOf<M>::Owner> row(const char* key) {
  using S = typename MemberOf<M>::Owner;
  using T = typename MemberOf<M>::Type;
  return {key,
          required,
          !kIsList<T> && !kIsOpenMap<T>,
          kIsOpenMap<T>,
          [](YamlReader& r, const Val& v, S& s) { s.*M = Codec<T>::read(r, v, shape); },
          [](const S& s) {
            if constexpr (save == Save::IfSet)
              return (s.*M).has_value();
            else if constexpr (save == Save::IfChanged)
              return s.*M != S{}.*M;
            else
              return true;
          },
          [](YAML::Emitter& out, const S& s) { Codec<T>::emit(out, s.*M); }};
}
// Read when present (else the default), always saved.
template <auto M>
constexpr auto always(const char* key) {
  return row<M, Save::Always>(key);
}
// Must be in the file; always saved. `shape` describes a list value in errors.
template <auto M, const char* shape = nullptr>
constexpr auto required(const char* key) {
  return row<M, Save::Always, true, shape>(key);
}
// An optional member: saved when set.
template <auto M>
constexpr auto if_set(const char* key) {
  return row<M, Save::IfSet>(key);
}
// Saved only when it differs from the default, so that scenes not using it
// keep the docs/design.md layout.
template <auto M>
constexpr auto if_changed(const char* key) {
  return row<M, Save::IfChanged>(key);
}

template <class S>
void read_table(YamlReader& r, MapReader& m, std::span<const Field<S>> fields, S& s) {
  for (const Field<S>& f : fields) {
    if (f.required)
      f.read(r, m.required(f.key), s);
    else if (const auto v = m.optional(f.key))
      f.read(r, *v, s);
  }
}

template <class S>
void emit_table(YAML::Emitter& out, std::span<const Field<S>> fields, const S& s) {
  for (const Field<S>& f : fields) {
    if (!f.saved(s)) continue;
    out << YAML::Key << f.key << YAML::Value;
    f.emit(out, s);
  }
}

template <class S>
void add_table(std::span<const Field<S>> fields, const std::string& path, KeyMap& keys,
               std::set<std::string>& maps) {
  std::set<std::string>& here = keys[path];
  for (const Field<S>& f : fields) {
    if (f.nested) {
      f.nested(path + "." + f.key, keys, maps);
    } else if (f.open) {
      maps.insert(path + "." + f.key);
      keys[path + "." + f.key].insert(kAnyKey);
    } else if (f.scalar) {
      here.insert(f.key);
    }
  }
}

// A nested block, optional in the file, saved always as a flow map.
template <auto M, const auto& Table>
constexpr Field<typename MemberOf<M>::Owner> block(const char* key) {
  using S = typename MemberOf<M>::Owner;
  using Sub = typename MemberOf<M>::Type;
  return {key,
          false,
          false,
          false,
          [](YamlReader& r, const Val& v, S& s) {
            MapReader m(r, v);
            read_table<Sub>(r, m, Table, s.*M);
            m.finish();
          },
          [](const S&) { return true; },
          [](YAML::Emitter& out, const S& s) {
            out << YAML::Flow << YAML::BeginMap;
            emit_table<Sub>(out, Table, s.*M);
            out << YAML::EndMap;
          },
          [](const std::string& path, KeyMap& keys, std::set<std::string>& maps) {
            maps.insert(path);
            add_table<Sub>(Table, path, keys, maps);
          }};
}

constexpr Field<TimeSpec> kTimeKeys[] = {
    always<&TimeSpec::dt>("dt"),
    required<&TimeSpec::duration>("duration"),
    always<&TimeSpec::seed>("seed"),
};

constexpr Field<Gains> kGainsKeys[] = {
    always<&Gains::k1>("k1"),
    always<&Gains::k2>("k2"),
};

constexpr Field<FormationSpec> kFormationKeys[] = {
    required<&FormationSpec::spacing>("spacing"),
    always<&FormationSpec::epsilon>("epsilon"),
    always<&FormationSpec::offset>("offset"),
    always<&FormationSpec::agent_radius>("agent_radius"),
    always<&FormationSpec::max_speed>("max_speed"),
    always<&FormationSpec::max_turn_rate_deg>("max_turn_rate_deg"),
    if_set<&FormationSpec::max_turn_accel_deg>("max_turn_accel_deg"),
    if_set<&FormationSpec::max_accel>("max_accel"),
    block<&FormationSpec::gains, kGainsKeys>("gains"),
    if_changed<&FormationSpec::chain_bearing>("chain_bearing"),
    always<&FormationSpec::settle_time>("settle_time"),
    if_changed<&FormationSpec::start_jitter>("start_jitter"),
    if_changed<&FormationSpec::reshape>("reshape"),
    if_set<&FormationSpec::min_spacing>("min_spacing"),
    if_changed<&FormationSpec::reshape_gain>("reshape_gain"),
};

constexpr Field<SensorSpec> kSensorKeys[] = {
    always<&SensorSpec::range>("range"),
    always<&SensorSpec::rays>("rays"),
    always<&SensorSpec::rate_hz>("rate_hz"),
    if_changed<&SensorSpec::noise>("noise"),
    if_changed<&SensorSpec::bearing_noise_deg>("bearing_noise_deg"),
    if_changed<&SensorSpec::dropout>("dropout"),
    if_changed<&SensorSpec::model>("model"),
};

constexpr Field<LeaderSpec> kLeaderKeys[] = {
    always<&LeaderSpec::speed>("speed"),
    required<&LeaderSpec::goal>("goal"),
    always<&LeaderSpec::goal_tolerance>("goal_tolerance"),
    always<&LeaderSpec::planner>("planner"),
    if_changed<&LeaderSpec::planner_options>("planner_options"),
    block<&LeaderSpec::sensor, kSensorKeys>("sensor"),
    always<&LeaderSpec::free_region_test>("free_region_test"),
    always<&LeaderSpec::free_region_shape>("free_region_shape"),
    if_changed<&LeaderSpec::route>("route"),
    if_changed<&LeaderSpec::stall_time>("stall_time"),
    if_changed<&LeaderSpec::predict_followers>("predict_followers"),
    if_changed<&LeaderSpec::predict_movers>("predict_movers"),
    if_changed<&LeaderSpec::speed_for_movers>("speed_for_movers"),
    if_changed<&LeaderSpec::nearer_heading_deg>("nearer_heading_deg"),
};

// The parts of an agent and an obstacle that map one to one onto members.
// Around them the reader and writer handle by hand what depends on a value:
// an agent's leader or leaders (by role) and pose (three members), an
// obstacle's one shape and a motion's kind.
constexpr Field<AgentSpec> kAgentHeadKeys[] = {required<&AgentSpec::id>("id")};
constexpr Field<AgentSpec> kAgentTailKeys[] = {if_set<&AgentSpec::slot>("slot")};
constexpr char kSizeShape[] = "[width, height]";
constexpr Field<Obstacle> kCircleKeys[] = {
    required<&Obstacle::center>("center"),
    required<&Obstacle::radius>("radius"),
};
constexpr Field<Obstacle> kBoxKeys[] = {
    required<&Obstacle::center>("center"),
    required<&Obstacle::size, kSizeShape>("size"),
    always<&Obstacle::angle_deg>("angle_deg"),
};
constexpr Field<Obstacle> kPolygonKeys[] = {required<&Obstacle::points>("points")};
constexpr char kVelocityShape[] = "[vx, vy]";
constexpr char kWaypointsShape[] = "a list of [x, y] waypoints";
constexpr Field<ObstacleMotion> kVelocityKeys[] = {
    required<&ObstacleMotion::velocity, kVelocityShape>("velocity"),
};
constexpr Field<ObstacleMotion> kWaypointsKeys[] = {
    required<&ObstacleMotion::waypoints, kWaypointsShape>("waypoints"),
    required<&ObstacleMotion::speed>("speed"),
    always<&ObstacleMotion::loop>("loop"),
};

// The variant blocks (kExpectVariants) follow these.
constexpr Field<Expect> kExpectKeys[] = {
    if_set<&Expect::contacts>("contacts"),
    if_set<&Expect::reached_goal>("reached_goal"),
    if_set<&Expect::max_formation_error_rms>("max_formation_error_rms"),
    if_set<&Expect::max_time_to_goal>("max_time_to_goal"),
    if_set<&Expect::outcome>("outcome"),
    if_set<&Expect::min_clearance>("min_clearance"),
};

constexpr Field<ExpectUnder> kExpectUnderKeys[] = {
    if_set<&ExpectUnder::reached_goal>("reached_goal"),
    if_changed<&ExpectUnder::reason>("reason"),
};

std::span<const Field<AgentSpec>> table(Block part, const AgentSpec*) {
  return part == Block::AgentHead ? std::span<const Field<AgentSpec>>(kAgentHeadKeys)
                                  : std::span<const Field<AgentSpec>>(kAgentTailKeys);
}
std::span<const Field<Obstacle>> table(Block part, const Obstacle*) {
  if (part == Block::Circle) return kCircleKeys;
  if (part == Block::Box) return kBoxKeys;
  return kPolygonKeys;
}
std::span<const Field<ObstacleMotion>> table(Block part, const ObstacleMotion*) {
  return part == Block::Velocity ? std::span<const Field<ObstacleMotion>>(kVelocityKeys)
                                 : std::span<const Field<ObstacleMotion>>(kWaypointsKeys);
}

}  // namespace

void read_keys(YamlReader& r, MapReader& m, Block part, AgentSpec& out) {
  read_table<AgentSpec>(r, m, table(part, &out), out);
}
void read_keys(YamlReader& r, MapReader& m, Block part, Obstacle& out) {
  read_table<Obstacle>(r, m, table(part, &out), out);
}
void read_keys(YamlReader& r, MapReader& m, Block part, ObstacleMotion& out) {
  read_table<ObstacleMotion>(r, m, table(part, &out), out);
}
void emit_keys(YAML::Emitter& out, Block part, const AgentSpec& v) {
  emit_table<AgentSpec>(out, table(part, &v), v);
}
void emit_keys(YAML::Emitter& out, Block part, const Obstacle& v) {
  emit_table<Obstacle>(out, table(part, &v), v);
}
void emit_keys(YAML::Emitter& out, Block part, const ObstacleMotion& v) {
  emit_table<ObstacleMotion>(out, table(part, &v), v);
}

void read_keys(YamlReader& r, MapReader& m, TimeSpec& out) {
  read_table<TimeSpec>(r, m, kTimeKeys, out);
}
void read_keys(YamlReader& r, MapReader& m, FormationSpec& out) {
  read_table<FormationSpec>(r, m, kFormationKeys, out);
}
void read_keys(YamlReader& r, MapReader& m, LeaderSpec& out) {
  read_table<LeaderSpec>(r, m, kLeaderKeys, out);
}
void read_keys(YamlReader& r, MapReader& m, Expect& out) {
  read_table<Expect>(r, m, kExpectKeys, out);
}
void read_keys(YamlReader& r, MapReader& m, ExpectUnder& out) {
  read_table<ExpectUnder>(r, m, kExpectUnderKeys, out);
}

void emit_keys(YAML::Emitter& out, const TimeSpec& v) { emit_table<TimeSpec>(out, kTimeKeys, v); }
void emit_keys(YAML::Emitter& out, const FormationSpec& v) {
  emit_table<FormationSpec>(out, kFormationKeys, v);
}
void emit_keys(YAML::Emitter& out, const LeaderSpec& v) {
  emit_table<LeaderSpec>(out, kLeaderKeys, v);
}
void emit_keys(YAML::Emitter& out, const Expect& v) { emit_table<Expect>(out, kExpectKeys, v); }
void emit_keys(YAML::Emitter& out, const ExpectUnder& v) {
  emit_table<ExpectUnder>(out, kExpectUnderKeys, v);
}

void add_scalar_keys(Block block, const std::string& path, KeyMap& keys,
                     std::set<std::string>& maps) {
  switch (block) {
    case Block::Time:
      return add_table<TimeSpec>(kTimeKeys, path, keys, maps);
    case Block::Formation:
      return add_table<FormationSpec>(kFormationKeys, path, keys, maps);
    case Block::Leader:
      return add_table<LeaderSpec>(kLeaderKeys, path, keys, maps);
    case Block::Expect:
      return add_table<Expect>(kExpectKeys, path, keys, maps);
    case Block::ExpectUnder:
      return add_table<ExpectUnder>(kExpectUnderKeys, path, keys, maps);
    case Block::AgentHead:
    case Block::AgentTail:
      return add_table<AgentSpec>(table(block, static_cast<const AgentSpec*>(nullptr)), path, keys,
                                  maps);
    case Block::Circle:
    case Block::Box:
    case Block::Polygon:
      return add_table<Obstacle>(table(block, static_cast<const Obstacle*>(nullptr)), path, keys,
                                 maps);
    case Block::Velocity:
    case Block::Waypoints:
      return add_table<ObstacleMotion>(table(block, static_cast<const ObstacleMotion*>(nullptr)),
                                       path, keys, maps);
  }
}

}  // namespace formsim::detail
