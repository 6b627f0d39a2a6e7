#include "formsim/ui/sweep.hpp"

#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"
#include "formsim/ui/plot.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace formsim::ui {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::optional<double> to_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string err(const std::string& a, const std::string& b) {
  std::string m = a;
  m += b;
  return m;
}

// A range value, printed with 12 significant digits so that 0.1 * 3 reads 0.3.
std::string range_value(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

}  // namespace

std::vector<std::string> expand_values(const std::string& spec) {
  std::vector<std::string> out;
  if (trim(spec).empty()) throw SweepError("empty value list");
  for (const std::string& raw : split(spec, ',')) {
    const std::string item = trim(raw);
    if (item.empty()) throw SweepError(err("empty value in list '", spec + "'"));
    const auto parts = split(item, ':');
    if (parts.size() == 1) {
      out.push_back(item);
      continue;
    }
    if (parts.size() != 3)
      throw SweepError(err("bad range '", item + "' (expected start:stop:step)"));
    const auto a = to_number(trim(parts[0])), b = to_number(trim(parts[1])),
               st = to_number(trim(parts[2]));
    if (!a || !b || !st) throw SweepError(err("bad range '", item + "': not numbers"));
    if (*st == 0 || (*b - *a) * *st < 0)
      throw SweepError(err("bad range '", item + "': the step does not lead from start to stop"));
    const double n = std::floor((*b - *a) / *st + 1e-9 / std::abs(*st));
    if (n > 1e6) throw SweepError(err("range '", item + "' has more than a million values"));
    for (long i = 0; i <= static_cast<long>(n); ++i) out.push_back(range_value(*a + i * *st));
  }
  return out;
}

SweepParam parse_sweep_set(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SweepError(err("--set: expected key=values, got '", text + "'"));
  SweepParam p;
  p.key = trim(text.substr(0, eq));
  try {
    p.values = expand_values(text.substr(eq + 1));
  } catch (const SweepError& e) {
    throw SweepError(err("--set ", p.key + ": " + e.what()));
  }
  return p;
}

std::pair<std::uint64_t, std::uint64_t> parse_seed_range(const std::string& text) {
  auto num = [&](const std::string& s) {
    const std::string t = trim(s);
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 19)
      throw SweepError(err("--seeds: expected A..B or N, got '", text + "'"));
    return static_cast<std::uint64_t>(std::stoull(t));
  };
  const auto dots = text.find("..");
  if (dots == std::string::npos) {
    const auto n = num(text);
    return {n, n};
  }
  const auto a = num(text.substr(0, dots)), b = num(text.substr(dots + 2));
  if (b < a) throw SweepError(err("--seeds: empty range '", text + "'"));
  if (b - a >= 1000000) throw SweepError(err("--seeds: too many seeds in '", text + "'"));
  return {a, b};
}

std::size_t SweepSpec::combinations() const {
  std::size_t n = 1;
  for (const auto& p : params) n *= p.values.size();
  if (seeds) n *= static_cast<std::size_t>(seeds->second - seeds->first + 1);
  return n;
}

std::vector<std::string> Combination::overrides(const SweepSpec& spec) const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < spec.params.size(); ++i) {
    std::string s = spec.params[i].key;
    s += '=';
    s += values[i];
    out.push_back(std::move(s));
  }
  if (seed) {
    std::string s = "time.seed=";
    s += std::to_string(*seed);
    out.push_back(std::move(s));
  }
  return out;
}

Combination combination(const SweepSpec& spec, std::size_t index) {
  Combination c;
  c.index = index;
  std::size_t rest = index;
  if (spec.seeds) {
    const std::size_t n = static_cast<std::size_t>(spec.seeds->second - spec.seeds->first + 1);
    c.seed = spec.seeds->first + rest % n;
    rest /= n;
  }
  c.values.resize(spec.params.size());
  for (std::size_t k = spec.params.size(); k-- > 0;) {
    const auto& v = spec.params[k].values;
    c.values[k] = v[rest % v.size()];
    rest /= v.size();
  }
  return c;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto bad = [&] { return SweepError(err("--shard: expected i/n with 1 <= i <= n, got '", text + "'")); };
  if (slash == std::string::npos) throw bad();
  const std::string a = trim(text.substr(0, slash)), b = trim(text.substr(slash + 1));
  for (const auto* s : {&a, &b})
    if (s->empty() || s->size() > 9 || s->find_first_not_of("0123456789") != std::string::npos)
      throw bad();
  Shard sh{std::stoul(a), std::stoul(b)};
  if (sh.count < 1 || sh.index < 1 || sh.index > sh.count) throw bad();
  return sh;
}

std::vector<std::size_t> shard_indices(std::size_t combinations, Shard shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = shard.index - 1; i < combinations; i += shard.count) out.push_back(i);
  return out;
}

// ------------------------------------------------------------------ running

std::vector<RunResult> run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  std::ifstream in(spec.scene_path, std::ios::binary);
  if (!in) throw SceneError(spec.scene_path, 0, "", "cannot read the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();

  const auto indices = shard_indices(spec.combinations(), options.shard);
  std::vector<RunResult> results(indices.size());
  std::vector<Scene> scenes(indices.size());
  // Load (and so validate) every scene before running any: bad input fails fast.
  for (std::size_t k = 0; k < indices.size(); ++k) {
    results[k].combo = combination(spec, indices[k]);
    scenes[k] = load_scene_string(text, spec.scene_path, results[k].combo.overrides(spec)).scene;
    results[k].metrics.scene = scenes[k].name;
    results[k].metrics.planner = scenes[k].leader.planner;
    results[k].metrics.seed = scenes[k].time.seed;
  }

  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  std::size_t done = 0;
  auto worker = [&] {
    for (;;) {
      if (options.stop && options.stop->load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size()) return;
      RunResult& r = results[k];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        Simulation sim(std::move(scenes[k]), SimOptions{"", false});  // metrics only
        while (!sim.finished()) {
          sim.step();
          if (options.stop && (sim.frame().step & 255u) == 0 && options.stop->load()) return;
        }
        r.metrics = sim.metrics();
        r.metrics.wall_time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } catch (const std::exception& e) {
        r.error = e.what();
        for (char& c : r.error)
          if (c == '\n' || c == '\r') c = ' ';
      }
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, indices.size());
      }
    }
  };
  const unsigned jobs = std::max(1u, std::min<unsigned>(options.jobs,
                                                        static_cast<unsigned>(indices.size())));
  if (jobs <= 1) {
    worker();
  } else {
    std::vector<std::thread> threads;
    for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(worker);
    for (auto& t : threads) t.join();
  }
  return results;
}

// ---------------------------------------------------------------------- CSV

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  q += '"';
  return q;
}

namespace {

const char* const kMetricColumns[] = {
    "status",        "scene",          "planner",         "steps",
    "sim_time",      "contacts",       "contacts_agent_obstacle",
    "contacts_agent_agent",            "reached_goal",    "time_to_goal",
    "path_length",   "min_clearance",  "formation_error_rms",
    "formation_error_max",             "saturated_time",  "wall_time_s",
    "omega_tv_per_s",                  "omega_sign_changes_per_s"};

}  // namespace

std::string results_csv_header(const SweepSpec& spec) {
  std::string h = "index";
  for (const auto& p : spec.params) {
    h += ',';
    h += csv_field(p.key);
  }
  h += ",seed";
  for (const char* c : kMetricColumns) {
    h += ',';
    h += c;
  }
  h += '\n';
  return h;
}

std::string results_csv_row(const RunResult& r) {
  std::string row = std::to_string(r.combo.index);
  for (const auto& v : r.combo.values) {
    row += ',';
    row += csv_field(v);
  }
  const Metrics& m = r.metrics;
  row += ',';
  row += std::to_string(r.combo.seed ? *r.combo.seed : m.seed);
  row += ',';
  if (!r.error.empty()) {
    std::string s = "error: ";
    s += r.error;
    row += csv_field(s);
    row += ',';
    row += csv_field(m.scene);
    row += ',';
    row += csv_field(m.planner);
    for (int i = 0; i < 13; ++i) row += ',';
    row += '\n';
    return row;
  }
  row += "ok,";
  row += csv_field(m.scene);
  row += ',';
  row += csv_field(m.planner);
  row += ',';
  row += std::to_string(m.steps);
  auto num = [&row](double v) {
    row += ',';
    append_double(row, v);
  };
  auto integer = [&row](long v) {
    row += ',';
    row += std::to_string(v);
  };
  num(m.sim_time);
  integer(m.contacts);
  integer(m.contacts_agent_obstacle);
  integer(m.contacts_agent_agent);
  row += m.reached_goal ? ",true" : ",false";
  if (m.time_to_goal)
    num(*m.time_to_goal);
  else
    row += ',';
  num(m.path_length);
  num(m.min_clearance);
  num(m.formation_error_rms);
  num(m.formation_error_max);
  num(m.saturated_time);
  num(m.wall_time_s);
  num(m.omega_tv_per_s);
  num(m.omega_sign_changes_per_s);
  row += '\n';
  return row;
}

std::string results_csv(const SweepSpec& spec, const std::vector<RunResult>& results) {
  std::string out = results_csv_header(spec);
  for (const auto& r : results) out += results_csv_row(r);
  return out;
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

std::vector<std::string> parse_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw SweepError("unterminated quoted field");
  out.push_back(cur);
  return out;
}

}  // namespace

CsvTable parse_csv(const std::string& text) {
  CsvTable t;
  std::size_t pos = 0;
  bool first = true;
  int lineno = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    std::string line = text.substr(pos, e - pos);
    pos = e + 1;
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields;
    try {
      fields = parse_csv_line(line);
    } catch (const SweepError& ex) {
      throw SweepError(err("line ", std::to_string(lineno) + ": " + ex.what()));
    }
    if (first) {
      t.header = std::move(fields);
      first = false;
      continue;
    }
    if (fields.size() != t.header.size())
      throw SweepError(err("line ", std::to_string(lineno) + ": " + std::to_string(fields.size()) +
                                        " fields, the header has " +
                                        std::to_string(t.header.size())));
    t.rows.push_back(std::move(fields));
    t.lines.push_back(std::move(line));
  }
  if (first) throw SweepError("empty file (no header)");
  return t;
}

std::string sweep_manifest(const SweepSpec& spec, Shard shard) {
  nlohmann::ordered_json j;
  j["scene"] = spec.scene_path;
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (const auto& p : spec.params) params.push_back({{"key", p.key}, {"values", p.values}});
  j["params"] = params;
  if (spec.seeds)
    j["seeds"] = {spec.seeds->first, spec.seeds->second};
  else
    j["seeds"] = nullptr;
  j["combinations"] = spec.combinations();
  j["shard"] = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  return j.dump(2) + "\n";
}

std::string merge_results(const std::vector<NamedText>& files,
                          std::optional<std::size_t> expected) {
  if (files.empty()) throw SweepError("--merge: no input");
  std::vector<std::string> header;
  std::string header_line;
  std::map<std::size_t, std::string> rows;
  for (const auto& f : files) {
    CsvTable t;
    try {
      t = parse_csv(f.text);
    } catch (const SweepError& e) {
      throw SweepError(err(f.name, std::string(": ") + e.what()));
    }
    if (t.header.empty() || t.header[0] != "index")
      throw SweepError(err(f.name, ": not a sweep results.csv (no index column)"));
    if (header.empty()) {
      header = t.header;
    } else if (t.header != header) {
      throw SweepError(err(f.name, ": its columns differ from the first file's"));
    }
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const std::string& idx = t.rows[i][0];
      if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos)
        throw SweepError(err(f.name, std::string(": bad index '") + idx + "'"));
      const std::size_t n = std::stoull(idx);
      if (!rows.emplace(n, t.lines[i]).second)
        throw SweepError(err(f.name, std::string(": combination ") + idx + " appears twice"));
    }
  }
  if (expected) {
    if (rows.size() != *expected || (!rows.empty() && rows.rbegin()->first >= *expected)) {
      std::size_t missing = 0;
      for (std::size_t i = 0; i < *expected; ++i) missing += rows.count(i) ? 0 : 1;
      throw SweepError(err("--merge: ", std::to_string(missing) + " of " +
                                            std::to_string(*expected) +
                                            " combinations are missing (a shard not run?)"));
    }
  }
  std::string out;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i) out += ',';
    out += csv_field(header[i]);
  }
  out += '\n';
  for (const auto& [n, line] : rows) {
    out += line;
    out += '\n';
  }
  return out;
}

// ------------------------------------------------------------------ figures

namespace {

struct Group {
  std::string label;
  std::map<double, std::vector<std::size_t>> at;  // x -> row indices
};

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

void write_summary_png(const std::string& path, const CsvTable& table) {
  const int seed_col = table.column("seed");
  if (seed_col < 1) throw SweepError("results table has no seed column");
  std::vector<int> params;
  for (int c = 1; c < seed_col; ++c) params.push_back(c);
  // x: the first swept parameter with more than one value, else the seed.
  int xcol = seed_col;
  for (int c : params) {
    std::set<std::string> distinct;
    for (const auto& r : table.rows) distinct.insert(r[c]);
    if (distinct.size() > 1) {
      xcol = c;
      break;
    }
  }
  // Numeric x, or categories in order of appearance.
  bool numeric = true;
  for (const auto& r : table.rows) numeric = numeric && to_number(r[xcol]).has_value();
  std::vector<std::string> categories;
  auto xval = [&](const std::string& s) {
    if (numeric) return *to_number(s);
    auto it = std::find(categories.begin(), categories.end(), s);
    if (it == categories.end()) {
      categories.push_back(s);
      return static_cast<double>(categories.size() - 1);
    }
    return static_cast<double>(it - categories.begin());
  };
  std::vector<Group> groups;
  std::map<std::string, std::size_t> group_of;
  const int status = table.column("status");
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& r = table.rows[i];
    if (status >= 0 && r[status] != "ok") continue;
    std::string label;
    for (int c : params) {
      if (c == xcol) continue;
      if (!label.empty()) label += ", ";
      label += table.header[c];
      label += '=';
      label += r[c];
    }
    auto [it, fresh] = group_of.emplace(label, groups.size());
    if (fresh) groups.push_back({label, {}});
    groups[it->second].at[xval(r[xcol])].push_back(i);
  }
  const bool seeds = xcol != seed_col && [&] {
    std::set<std::string> s;
    for (const auto& r : table.rows) s.insert(r[seed_col]);
    return s.size() > 1;
  }();
  auto series_of = [&](const char* metric, bool only_reached) {
    const int col = table.column(metric);
    const int reached = table.column("reached_goal");
    std::vector<Series> out;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      Series s;
      s.label = groups[g].label.empty() ? std::string(seeds ? "mean over seeds" : "")
                                        : groups[g].label;
      s.color = series_color(g);
      for (const auto& [x, rows] : groups[g].at) {
        std::vector<double> v;
        for (std::size_t i : rows) {
          const auto& r = table.rows[i];
          if (only_reached && reached >= 0 && r[reached] != "true") continue;
          if (auto n = to_number(r[col])) v.push_back(*n);
        }
        s.x.push_back(x);
        s.y.push_back(mean(v));
      }
      out.push_back(std::move(s));
    }
    return out;
  };
  std::vector<std::pair<double, std::string>> xticks;
  if (!numeric)
    for (std::size_t i = 0; i < categories.size(); ++i)
      xticks.emplace_back(static_cast<double>(i), categories[i]);
  const std::string xl = table.header[xcol];
  const std::string per = seeds ? " (mean over seeds)" : "";
  Chart contacts{std::string("contacts") + per, xl, "contacts", series_of("contacts", false), xticks, {}, true};
  Chart ttg{std::string("time to goal") + (seeds ? std::string(" (mean over seeds that reached)") : ""), xl,
            "time to goal (s)", series_of("time_to_goal", true), xticks, {}, false};
  Chart clr{std::string("minimum clearance") + per, xl, "clearance (units)", series_of("min_clearance", false),
            xticks, {}, true};
  std::string title = "sweep summary: ";
  title += std::to_string(table.rows.size());
  title += " runs";
  const int sc = table.column("scene");
  if (sc >= 0 && !table.rows.empty()) {
    title += " of ";
    title += table.rows[0][sc];
  }
  write_png(path, plot_charts(title, {contacts, ttg, clr}, {1200, 1200}));
}

EpsilonChoice choose_epsilon(const SweepSpec& spec, const std::vector<RunResult>& results) {
  EpsilonChoice c;
  std::size_t k = spec.params.size();
  for (std::size_t i = 0; i < spec.params.size(); ++i)
    if (spec.params[i].key == "formation.epsilon") k = i;
  if (k == spec.params.size()) throw SweepError("the sweep does not vary formation.epsilon");
  std::map<double, std::vector<const RunResult*>> by;
  std::map<double, std::string> text;
  for (const auto& r : results) {
    const auto e = to_number(r.combo.values[k]);
    if (!e) throw SweepError(err("formation.epsilon is not a number: ", r.combo.values[k]));
    by[*e].push_back(&r);
    text[*e] = r.combo.values[k];
  }
  for (const auto& [eps, runs] : by) {
    EpsilonChoice::Row row;
    row.value = text[eps];
    row.epsilon = eps;
    row.runs = runs.size();
    row.all_reached = true;
    double csum = 0;
    std::vector<double> ttg;
    bool failed = false;
    for (const RunResult* r : runs) {
      if (!r->error.empty()) {
        failed = true;
        row.all_reached = false;
        continue;
      }
      csum += r->metrics.contacts;
      row.contacts_max = std::max(row.contacts_max, r->metrics.contacts);
      if (r->metrics.reached_goal && r->metrics.time_to_goal)
        ttg.push_back(*r->metrics.time_to_goal);
      else
        row.all_reached = false;
    }
    row.contacts_mean = csum / static_cast<double>(runs.size());
    row.time_to_goal_mean = mean(ttg);
    const std::size_t idx = c.rows.size();
    c.rows.push_back(row);
    if (!failed && row.contacts_max == 0) {
      if (!c.safest) c.safest = idx;
      if (row.all_reached &&
          (!c.fastest || row.time_to_goal_mean < c.rows[*c.fastest].time_to_goal_mean))
        c.fastest = idx;
    }
  }
  return c;
}

void write_epsilon_png(const std::string& path, const EpsilonChoice& choice,
                       const std::string& scene_name) {
  Series cm{"mean contacts", {}, {}, series_color(0), false, true};
  Series cx{"max contacts", {}, {}, series_color(1), true, true};
  Series tt{"mean (all runs reached)", {}, {}, series_color(2), false, true};
  Series tp{"mean (not all reached)", {}, {}, series_color(4), true, true};
  for (const auto& r : choice.rows) {
    cm.x.push_back(r.epsilon);
    cm.y.push_back(r.contacts_mean);
    cx.x.push_back(r.epsilon);
    cx.y.push_back(r.contacts_max);
    tt.x.push_back(r.epsilon);
    tt.y.push_back(r.all_reached ? r.time_to_goal_mean : NAN);
    tp.x.push_back(r.epsilon);
    tp.y.push_back(r.time_to_goal_mean);
  }
  std::vector<std::pair<double, std::string>> marks1, marks2;
  if (choice.safest) {
    std::string s = "smallest safe eps = ";
    s += choice.rows[*choice.safest].value;
    marks1.emplace_back(choice.rows[*choice.safest].epsilon, s);
  }
  if (choice.fastest) {
    std::string s = "fastest safe eps = ";
    s += choice.rows[*choice.fastest].value;
    marks2.emplace_back(choice.rows[*choice.fastest].epsilon, s);
  }
  std::size_t runs = choice.rows.empty() ? 0 : choice.rows[0].runs;
  std::string per = runs > 1 ? std::string(" over ") + std::to_string(runs) + " runs per epsilon" : "";
  Chart a{std::string("contacts vs epsilon") + per, "formation.epsilon (scene units)", "contacts",
          {cm, cx}, {}, marks1, true};
  Chart b{std::string("time to goal vs epsilon") + per + " (gaps: no run reached)", "formation.epsilon (scene units)", "time to goal (s)",
          {tp, tt}, {}, marks2, false};
  std::string title = "choosing epsilon: ";
  title += scene_name;
  write_png(path, plot_charts(title, {a, b}, kChartPlotSize));
}

}  // namespace formsim::ui
