// Running a sweep over worker threads, its results CSV, manifest and merge.
#include "formsim/sweep.hpp"
#include "text.hpp"

#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace formsim::sweep {

using namespace text;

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
    results[k].metrics.planner = scenes[k].formations.front().leader.planner;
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
        Simulation sim(std::move(scenes[k]), SimOptions{{}, false});  // metrics only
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
  const unsigned jobs =
      std::max(1u, std::min<unsigned>(options.jobs, static_cast<unsigned>(indices.size())));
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

const char* const kMetricColumns[] = {"status",
                                      "scene",
                                      "planner",
                                      "steps",
                                      "sim_time",
                                      "contacts",
                                      "contacts_agent_obstacle",
                                      "contacts_agent_agent",
                                      "reached_goal",
                                      "time_to_goal",
                                      "path_length",
                                      "min_clearance",
                                      "formation_error_rms",
                                      "formation_error_max",
                                      "saturated_time",
                                      "wall_time_s",
                                      "omega_tv_per_s",
                                      "omega_sign_changes_per_s",
                                      "outcome",
                                      "longest_stall",
                                      "min_clearance_after_settle"};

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
    // Every metric column after status, scene and planner, left empty.
    for (std::size_t i = 3; i < std::size(kMetricColumns); ++i) row += ',';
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
  row += ',' + m.outcome;
  num(m.longest_stall);
  if (m.min_clearance_after_settle)
    num(*m.min_clearance_after_settle);
  else
    row += ',';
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

}  // namespace formsim::sweep
