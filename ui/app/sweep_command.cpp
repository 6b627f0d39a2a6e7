// formsim sweep: parameter sweeps in parallel, sharding and merging, and
// choosing epsilon.
#include "commands.hpp"

#include "formsim/io/atomic_file.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sweep.hpp"
#include "formsim/ui/sweep_figures.hpp"
#include "formsim/ui/theme.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

namespace formsim::app {

namespace {

namespace fs = std::filesystem;

struct SweepCliOptions {
  std::string scene;
  std::vector<std::string> sets;
  std::string seeds;
  unsigned jobs = 0;
  std::string out;
  std::string shard;
  std::vector<std::string> merge;
  bool choose_epsilon = false;
  bool quiet = false;
};

std::atomic<bool> g_sweep_stop{false};
extern "C" void on_sweep_interrupt(int) { g_sweep_stop.store(true); }

using Clock = std::chrono::steady_clock;

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

// done/total, rate and ETA on stderr: a bar redrawn in place on a terminal,
// plain lines (every 10 % and at most every 2 s, and the last) otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

  void operator()(std::size_t done, std::size_t total) {
    if (quiet_) return;
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    const bool last = done == total;
    const double rate = wall > 0 ? static_cast<double>(done) / wall : 0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : NAN;
    if (tty_) {
      if (!last && wall - shown_ < 0.1) return;
      shown_ = wall;
      const int width = 30;
      const int filled = total ? static_cast<int>(width * done / total) : width;
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.append(static_cast<std::size_t>(width - filled), '.');
      std::fprintf(stderr, "\r[%s] %zu/%zu %3.0f%%  %.2f runs/s  ETA %s\033[K", bar.c_str(), done,
                   total, total ? 100.0 * done / total : 100.0, rate, clock_text(eta).c_str());
      if (last) std::fprintf(stderr, "\n");
      std::fflush(stderr);
      return;
    }
    const std::size_t decile = total ? 10 * done / total : 10;
    if (!last && (decile == last_decile_ || wall - shown_ < 2.0)) return;
    last_decile_ = decile;
    shown_ = wall;
    std::fprintf(stderr, "formsim: sweep %zu/%zu runs (%.0f%%), %.2f runs/s, ETA %s\n", done, total,
                 total ? 100.0 * done / total : 100.0, rate, clock_text(last ? 0 : eta).c_str());
    std::fflush(stderr);
  }

 private:
  bool quiet_, tty_;
  Clock::time_point start_ = Clock::now();
  double shown_ = -1e9;
  std::size_t last_decile_ = 0;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw OutputError(std::string("cannot read ") + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void make_out_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    std::string msg = "--out: cannot create directory ";
    msg += dir;
    if (ec) {
      msg += ": ";
      msg += ec.message();
    }
    throw OutputError(msg);
  }
}

int merge(const SweepCliOptions& o, const ui::Theme& theme) {
  std::vector<sweep::NamedText> files;
  std::optional<std::size_t> expected;
  std::optional<std::string> params;
  for (const auto& d : o.merge) {
    const fs::path csv = fs::path(d) / "results.csv";
    if (!fs::is_regular_file(csv)) {
      print_error(std::string("--merge: ") + csv.string() + " does not exist");
      return kExitBadInput;
    }
    files.push_back({csv.string(), slurp(csv)});
    const fs::path manifest = fs::path(d) / "sweep.json";
    if (fs::is_regular_file(manifest)) {
      try {
        const auto j = nlohmann::json::parse(slurp(manifest));
        const std::size_t n = j.at("combinations").get<std::size_t>();
        const std::string p = j.at("params").dump() + j.at("seeds").dump();
        if ((expected && *expected != n) || (params && *params != p)) {
          print_error(std::string("--merge: ") + manifest.string() +
                      " describes a different sweep");
          return kExitBadInput;
        }
        expected = n;
        params = p;
      } catch (const nlohmann::json::exception& e) {
        print_error(std::string("--merge: ") + manifest.string() + ": " + e.what());
        return kExitBadInput;
      }
    }
  }
  std::string merged;
  try {
    merged = sweep::merge_results(files, expected);
  } catch (const sweep::SweepError& e) {
    print_error(e.what());
    return kExitBadInput;
  }
  make_out_dir(o.out);
  const std::string out_csv = (fs::path(o.out) / "results.csv").string();
  write_file_atomic(out_csv, merged);
  const sweep::CsvTable table = sweep::parse_csv(merged);
  ui::write_summary_png((fs::path(o.out) / "summary.png").string(), table, theme);
  // The merged manifest: the first shard's, as one shard of one.
  for (const auto& d : o.merge) {
    const fs::path manifest = fs::path(d) / "sweep.json";
    if (!fs::is_regular_file(manifest)) continue;
    auto j = nlohmann::ordered_json::parse(slurp(manifest));
    j["shard"] = "1/1";
    write_file_atomic((fs::path(o.out) / "sweep.json").string(), j.dump(2) + "\n");
    break;
  }
  std::cout << "merged " << table.rows.size() << " runs from " << o.merge.size() << " folders into "
            << out_csv << '\n';
  return kExitOk;
}

// The choice of epsilon as text: each value's verdict, then the answers,
// each saying what "safe" means, and where the grid bounds the answer.
std::string epsilon_report(const sweep::EpsilonChoice& c) {
  const std::size_t per = c.rows.empty() ? 0 : c.rows[0].runs;
  std::string out =
      "epsilon: safe means, in every run, zero contacts, the goal reached and a "
      "clearance after formation.settle_time of at least epsilon/2\n";
  char buf[256];
  for (const auto& r : c.rows) {
    std::string clearance = "(nothing in reach)";
    if (std::isfinite(r.clearance_min)) {
      std::snprintf(buf, sizeof buf, "%.2f", r.clearance_min);
      clearance = buf;
    }
    const std::string verdict = r.safe ? "safe" : "not safe (" + r.unsafe_because + ")";
    std::snprintf(buf, sizeof buf,
                  "  epsilon %s: %zu/%zu reached, contacts at most %d, clearance at least %s: %s\n",
                  r.value.c_str(), r.reached, r.runs, r.contacts_max, clearance.c_str(),
                  verdict.c_str());
    out += buf;
  }
  if (c.safest) {
    // Safety need not grow with epsilon (a wider region takes another way):
    // the values above the answer that are not safe are named with it.
    std::string above;
    for (std::size_t i = *c.safest + 1; i < c.rows.size(); ++i)
      if (!c.rows[i].safe) above += (above.empty() ? "" : ", ") + c.rows[i].value;
    if (!above.empty()) above = "; larger but not safe: " + above;
    out += "smallest safe epsilon over all " + std::to_string(per) +
           " runs: " + c.rows[*c.safest].value +
           (*c.safest == 0 ? " (the lowest value swept: a smaller one may do too; sweep "
                             "lower to find the edge)"
                           : "") +
           above + "\n";
  } else {
    std::snprintf(buf, sizeof buf, "smallest safe epsilon over all %zu runs: none%s\n", per,
                  c.rows.empty() ? ""
                                 : (" up to " + c.rows.back().value +
                                    ", the highest value swept: sweep higher, or a longer duration "
                                    "if runs missed the goal")
                                       .c_str());
    out += buf;
  }
  if (c.fastest)
    std::snprintf(buf, sizeof buf,
                  "safe epsilon with the least mean time to goal: %s (mean %.2f s)\n",
                  c.rows[*c.fastest].value.c_str(), c.rows[*c.fastest].time_to_goal_mean);
  else
    std::snprintf(buf, sizeof buf, "safe epsilon with the least mean time to goal: none\n");
  return out + buf;
}

int sweep(const SweepCliOptions& o) {
  // Read before any run: a malformed theme file fails the sweep at once.
  const ui::Theme theme = ui::load_default_theme();
  if (!o.merge.empty()) {
    if (!o.scene.empty() || !o.sets.empty() || !o.seeds.empty() || !o.shard.empty() ||
        o.choose_epsilon) {
      print_error("--merge takes only folders and --out (no SCENE, --set, --seeds, --shard)");
      return kExitBadInput;
    }
    return merge(o, theme);
  }
  if (o.scene.empty()) {
    print_error("sweep: SCENE is required (or --merge DIR...)");
    return kExitBadInput;
  }

  sweep::SweepSpec spec;
  spec.scene_path = resolve_scene_path(o.scene);
  sweep::Shard shard;
  try {
    std::set<std::string> keys;
    for (const auto& s : o.sets) {
      sweep::SweepParam p = sweep::parse_sweep_set(s);
      if (!keys.insert(p.key).second)
        throw sweep::SweepError(std::string("--set: ") + p.key + " is given twice");
      spec.params.push_back(std::move(p));
    }
    if (!o.seeds.empty()) {
      if (keys.count("time.seed"))
        throw sweep::SweepError("--seeds and --set time.seed=... both set the seed; use one");
      spec.seeds = sweep::parse_seed_range(o.seeds);
    }
    if (!o.shard.empty()) shard = sweep::parse_shard(o.shard);
    if (o.choose_epsilon) {
      if (shard.count != 1)
        throw sweep::SweepError("--choose-epsilon needs every run: it cannot be sharded");
      auto it =
          std::find_if(spec.params.begin(), spec.params.end(),
                       [](const sweep::SweepParam& p) { return p.key == "formation.epsilon"; });
      sweep::SweepParam eps;
      if (it == spec.params.end()) {
        eps = {"formation.epsilon", sweep::expand_values("0.5:8:0.5")};
      } else {
        eps = *it;
        spec.params.erase(it);
      }
      spec.params.insert(spec.params.begin(), eps);
    }
    if (spec.combinations() > 10'000'000) throw sweep::SweepError("more than 10 million runs");
  } catch (const sweep::SweepError& e) {
    print_error(e.what());
    return kExitBadInput;
  }

  make_out_dir(o.out);
  const fs::path out(o.out);
  for (const char* f : {"results.csv", "summary.png", "sweep.json"}) {
    // Fail before the runs when an output cannot be written.
    if (fs::is_directory(out / f)) throw OutputError((out / f).string() + " is a directory");
  }
  if (::access(o.out.c_str(), W_OK) != 0)
    throw OutputError(std::string("cannot write into ") + o.out);

  sweep::SweepOptions so;
  so.jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  so.shard = shard;
  ProgressBar bar(o.quiet);
  so.progress = [&bar](std::size_t d, std::size_t t) { bar(d, t); };
  g_sweep_stop = false;
  so.stop = &g_sweep_stop;

  std::vector<sweep::RunResult> results;
  const auto t0 = Clock::now();
  std::signal(SIGINT, on_sweep_interrupt);
  std::signal(SIGTERM, on_sweep_interrupt);
  try {
    results = sweep::run_sweep(spec, so);
  } catch (const SceneError& e) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::cerr << e.what() << '\n';
    return kExitBadInput;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (g_sweep_stop) {
    print_error("interrupted; no outputs written");
    return 130;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();

  write_file_atomic((out / "results.csv").string(), sweep::results_csv(spec, results));
  write_file_atomic((out / "sweep.json").string(), sweep::sweep_manifest(spec, shard));
  const sweep::CsvTable table = sweep::parse_csv(sweep::results_csv(spec, results));
  ui::write_summary_png((out / "summary.png").string(), table, theme);

  std::size_t failed = 0, with_contacts = 0, reached = 0;
  for (const auto& r : results) {
    if (!r.error.empty()) {
      ++failed;
      print_error(std::string("run ") + std::to_string(r.combo.index) + " failed: " + r.error);
      continue;
    }
    with_contacts += r.metrics.contacts > 0;
    reached += r.metrics.reached_goal;
  }
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "sweep: %zu runs%s in %.2f s with %u jobs: %zu reached the goal, %zu had "
      "contacts, %zu failed; wrote %s",
      results.size(),
      shard.count > 1 ? (std::string(" (shard ") + std::to_string(shard.index) + "/" +
                         std::to_string(shard.count) + ")")
                            .c_str()
                      : "",
      wall,
      std::min<unsigned>(so.jobs, static_cast<unsigned>(std::max<std::size_t>(1, results.size()))),
      reached, with_contacts, failed, (out / "results.csv").c_str());
  std::cout << buf << '\n';

  if (o.choose_epsilon) {
    const sweep::EpsilonChoice c = sweep::choose_epsilon(spec, results);
    ui::write_epsilon_png((out / "epsilon.png").string(), c,
                          results.empty() ? o.scene : results[0].metrics.scene, theme);
    std::cout << epsilon_report(c);
  }
  std::cout << std::flush;
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

Command add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Run a scene over the Cartesian product of parameter values, in parallel");
  sub->add_option("SCENE", o->scene, "Scene file (YAML), or the name of a shipped scene");
  sub->add_option("--set", o->sets,
                  "Swept key and its values: a single value, a list a,b,c or a range "
                  "start:stop:step (stop included), e.g. formation.epsilon=1:8:0.5 (repeatable; "
                  "the first varies slowest)")
      ->type_name("KEY=VALUES")
      ->allow_extra_args(false);
  sub->add_option("--seeds", o->seeds, "Seeds to run each combination with (sets time.seed)")
      ->type_name("A..B");
  sub->add_option("--jobs,-j", o->jobs, "Worker threads (default: the number of hardware threads)")
      ->type_name("N")
      ->check(CLI::Range(1u, 1024u));
  sub->add_option("--out", o->out,
                  "Output folder: results.csv, summary.png, sweep.json (and epsilon.png)")
      ->type_name("DIR")
      ->required();
  sub->add_option("--shard", o->shard,
                  "Run only slice i of n: the combinations whose index % n == i - 1; auto: "
                  "this Slurm array task's slice (SLURM_ARRAY_TASK_ID, _MIN, _COUNT)")
      ->type_name("i/n|auto");
  sub->add_option("--merge", o->merge,
                  "Join the results.csv of sharded sweeps' folders into --out, in the "
                  "unsharded order")
      ->type_name("DIR...")
      ->expected(1, -1);
  sub->add_flag("--choose-epsilon", o->choose_epsilon,
                "Sweep formation.epsilon (default 0.5:8:0.5) and report the smallest epsilon "
                "with zero contacts and the one with the least mean time to goal; writes "
                "DIR/epsilon.png");
  sub->add_flag("-q,--quiet", o->quiet, "No progress bar on stderr");
  sub->footer(
      "results.csv has one row per run, ordered by combination index whatever --jobs is; "
      "wall_time_s is its last column. Exit status: 0 when every run completed (contacts do "
      "not change it), 1 when a run failed (its row says why), 2 on bad input, 130 when "
      "interrupted.");
  return {sub, [o]() { return sweep(*o); }};
}

}  // namespace formsim::app
