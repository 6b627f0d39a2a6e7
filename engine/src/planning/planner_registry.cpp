// The planner registry (planning/planner_registry.hpp). The shipped planners
// are entered when the registry is first used, not by static registrars: an
// object file of a static library that nothing references is never linked,
// and its registrar would never run.
#include "formsim/planning/planner_registry.hpp"

#include "formsim/io/number_text.hpp"
#include "formsim/io/suggest.hpp"
#include "formsim/planning/planner.hpp"
#include "formsim/sensing/obstacle_memory.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <set>
#include <stdexcept>

namespace formsim {

namespace {

struct Entry {
  PlannerInfo info;
  EnginePlannerFactory engine = nullptr;  // the shipped planners'
};

// Entries are only ever added; a deque keeps the earlier ones where they are,
// so find_planner's pointers stay valid.
struct Registry {
  std::mutex mutex;
  std::deque<Entry> entries;
  Registry() {
    for (EnginePlanner& p : shipped_planners()) entries.push_back({std::move(p.info), p.make});
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

// The entry of `name`, or null; entries stay where they are (see Registry).
const Entry* find_entry(std::string_view name) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  for (const Entry& e : r.entries)
    if (e.info.name == name) return &e;
  return nullptr;
}

const PlannerOption* find_option(const PlannerInfo& info, const std::string& name) {
  for (const PlannerOption& o : info.options)
    if (o.name == name) return &o;
  return nullptr;
}

// A planner the engine did not write: its ticks are built from the engine's
// input, and it senses when its entry says so.
class RegisteredPlanner : public Planner {
 public:
  RegisteredPlanner(std::unique_ptr<LeaderPlanner> planner, bool uses_sensor)
      : planner_(std::move(planner)), uses_sensor_(uses_sensor) {}
  bool uses_sensor() const override { return uses_sensor_; }
  Command plan(const PlannerInput& in, PlannerView& view) override {
    PlannerTick tick;
    tick.time = in.time;
    tick.dt = in.dt;
    tick.position = in.leader.p;
    tick.theta = in.leader.theta;
    tick.v = in.leader.v;
    tick.w = in.leader.w;
    if (in.memory) {
      tick.sensed_points = &in.memory->points();
      tick.scanned = in.scanned;
    }
    const PlannerCommand u = planner_->plan(tick, view);
    return {u.v, u.w};
  }

 private:
  std::unique_ptr<LeaderPlanner> planner_;
  bool uses_sensor_;
};

}  // namespace

double PlannerSetup::option(const std::string& name) const {
  const auto it = options.find(name);
  if (it == options.end()) throw std::out_of_range("no planner option '" + name + "'");
  return it->second;
}

void register_planner(PlannerInfo info) {
  if (!valid_name(info.name))
    throw std::invalid_argument("planner name '" + info.name +
                                "' must be lowercase letters, digits and '_'");
  if (info.name == "external")
    throw std::invalid_argument("planner name 'external' is the caller's commands' own");
  if (!info.make) throw std::invalid_argument("planner '" + info.name + "' has no factory");
  std::set<std::string> seen;
  for (const PlannerOption& o : info.options) {
    if (!valid_name(o.name))
      throw std::invalid_argument("planner '" + info.name + "': option name '" + o.name +
                                  "' must be lowercase letters, digits and '_'");
    if (!seen.insert(o.name).second)
      throw std::invalid_argument("planner '" + info.name + "': option '" + o.name +
                                  "' is listed twice");
    if (!(o.min <= o.default_value && o.default_value <= o.max))
      throw std::invalid_argument("planner '" + info.name + "': option '" + o.name +
                                  "' has its default " + number_text(o.default_value) +
                                  " outside its range");
  }
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  for (const Entry& e : r.entries)
    if (e.info.name == info.name)
      throw std::invalid_argument("planner '" + info.name + "' is already registered");
  r.entries.push_back({std::move(info), nullptr});
}

PlannerRegistrar::PlannerRegistrar(PlannerInfo info) {
  try {
    register_planner(std::move(info));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "formsim: cannot register a planner: %s\n", e.what());
    std::exit(2);
  }
}

std::vector<std::string> planner_names() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> out;
  for (const Entry& e : r.entries) out.push_back(e.info.name);
  return out;
}

const PlannerInfo* find_planner(std::string_view name) {
  const Entry* e = find_entry(name);
  return e ? &e->info : nullptr;
}

std::string planner_list(std::string_view separator, std::string_view last_separator) {
  const std::vector<std::string> names = planner_names();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? last_separator : separator;
    out += names[i];
  }
  return out;
}

std::string unknown_planner_message(const std::string& name) {
  return "unknown planner '" + name + "'" + did_you_mean(name, planner_names()) +
         " (registered: " + planner_list() + ")";
}

std::string planner_option_problem(const PlannerInfo& info, const std::string& name, double value) {
  const PlannerOption* o = find_option(info, name);
  if (!o) {
    if (info.options.empty())
      return "planner '" + info.name + "' takes no options, got '" + name + "'";
    std::vector<std::string> names;
    std::string list;
    for (const PlannerOption& p : info.options) {
      names.push_back(p.name);
      list.append(list.empty() ? "" : ", ").append(p.name);
    }
    return "planner '" + info.name + "' has no option '" + name + "'" + did_you_mean(name, names) +
           " (its options: " + list + ")";
  }
  if (!std::isfinite(value)) return "must be a finite number, got " + number_text(value);
  if (value < o->min || value > o->max) {
    std::string range = std::isinf(o->min) ? "at most " + number_text(o->max)
                        : std::isinf(o->max)
                            ? "at least " + number_text(o->min)
                            : "in [" + number_text(o->min) + ", " + number_text(o->max) + "]";
    return "planner '" + info.name + "': option '" + name + "' must be " + range + ", got " +
           number_text(value);
  }
  return "";
}

std::map<std::string, double> resolve_planner_options(const PlannerInfo& info,
                                                      const std::map<std::string, double>& given) {
  for (const auto& [name, value] : given)
    if (const std::string why = planner_option_problem(info, name, value); !why.empty())
      throw std::invalid_argument(why);
  std::map<std::string, double> out;
  for (const PlannerOption& o : info.options) {
    const auto it = given.find(o.name);
    out[o.name] = it == given.end() ? o.default_value : it->second;
  }
  return out;
}

std::unique_ptr<Planner> make_planner(const std::string& name, const Scene& scene,
                                      const FormationEntry& f, const Formation& formation) {
  const Entry* entry = find_entry(name);
  if (!entry) throw std::invalid_argument(unknown_planner_message(name));
  // The scene's options are its own planner's; another one (--planner) runs
  // with its defaults.
  static const std::map<std::string, double> kNone;
  const PlannerSetup setup{
      scene, f,
      resolve_planner_options(entry->info,
                              f.leader.planner == name ? f.leader.planner_options : kNone)};
  if (entry->engine) return entry->engine(setup, formation);
  std::unique_ptr<LeaderPlanner> made = entry->info.make(setup);
  if (!made) throw std::invalid_argument("planner '" + name + "': its factory made nothing");
  return std::make_unique<RegisteredPlanner>(std::move(made), entry->info.uses_sensor);
}

}  // namespace formsim
