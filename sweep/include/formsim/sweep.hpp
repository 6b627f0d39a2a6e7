// Parameter sweeps: the Cartesian product of --set value lists (and seeds),
// run in parallel, one Simulation per run, written as one CSV row per run in
// the order of the combination index whatever the number of jobs. No
// OpenCV: the figures are formsim_ui's (formsim/ui/sweep_figures.hpp).
#pragma once

#include "formsim/sim/metrics.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace formsim::sweep {

// A bad sweep specification (the CLI reports it and exits 2).
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One swept key and its values, as text for the scene loader.
struct SweepParam {
  std::string key;
  std::vector<std::string> values;
};

// "a", "a,b,c" or "start:stop:step" (inclusive of stop within 1e-9; comma
// lists may mix single values and ranges). Throws SweepError.
std::vector<std::string> expand_values(const std::string& spec);
// "key=spec" -> SweepParam. Throws SweepError.
SweepParam parse_sweep_set(const std::string& text);
// "A..B" or "N" -> [first, last]. Throws SweepError.
std::pair<std::uint64_t, std::uint64_t> parse_seed_range(const std::string& text);

struct SweepSpec {
  std::string scene_path;
  std::vector<SweepParam> params;                                // first varies slowest
  std::optional<std::pair<std::uint64_t, std::uint64_t>> seeds;  // fastest; sets time.seed

  std::size_t combinations() const;
};

// One run of a sweep: the combination index and its values.
struct Combination {
  std::size_t index = 0;
  std::vector<std::string> values;    // one per param
  std::optional<std::uint64_t> seed;  // when the spec has seeds
  // The --set overrides for the scene loader.
  std::vector<std::string> overrides(const SweepSpec& spec) const;
};
Combination combination(const SweepSpec& spec, std::size_t index);

// Shard i of n (1-based): the combinations whose index % n == i - 1.
struct Shard {
  std::size_t index = 1, count = 1;
};
// "i/n", or "auto": the slice of a Slurm job array, from the environment
// (shard_from_slurm with std::getenv). Throws SweepError.
Shard parse_shard(const std::string& text);
// The Slurm array task's slice: task SLURM_ARRAY_TASK_ID of
// SLURM_ARRAY_TASK_COUNT tasks numbered from SLURM_ARRAY_TASK_MIN in steps of
// SLURM_ARRAY_TASK_STEP (1 when unset). `env` looks a variable up (null:
// unset). Throws SweepError naming what is missing or inconsistent.
Shard shard_from_slurm(const std::function<const char*(const char*)>& env);
std::vector<std::size_t> shard_indices(std::size_t combinations, Shard shard);

struct RunResult {
  Combination combo;
  Metrics metrics;
  std::string error;  // empty when the run completed
};

struct SweepOptions {
  unsigned jobs = 1;
  Shard shard;
  // Called after each run, from a worker thread but serialised: done, total.
  std::function<void(std::size_t, std::size_t)> progress;
  const std::atomic<bool>* stop = nullptr;  // set it to abandon the sweep
};

// Loads every combination's scene first (throws SceneError on a bad one,
// naming the combination's overrides), then runs them over `jobs` threads.
// Results are in combination-index order.
std::vector<RunResult> run_sweep(const SweepSpec& spec, const SweepOptions& options);

// The CSV: index, the swept keys, seed, status, then every metric, with
// wall_time_s last. Numbers in shortest round-trip form.
std::string results_csv_header(const SweepSpec& spec);
std::string results_csv_row(const RunResult& r);
std::string results_csv(const SweepSpec& spec, const std::vector<RunResult>& results);

// A parsed CSV: header and rows of fields, plus each row's line verbatim.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> lines;
  int column(const std::string& name) const;  // -1 if absent
};
CsvTable parse_csv(const std::string& text);  // throws SweepError
std::string csv_field(const std::string& s);  // quoted when needed

// The sweep's manifest (DIR/sweep.json): what merging checks shards against.
std::string sweep_manifest(const SweepSpec& spec, Shard shard);

// Joins shards' results.csv texts into the CSV the unsharded sweep writes:
// same header, rows sorted by index. `expected` (from the manifests) is the
// number of combinations; when given, every index must appear exactly once.
// Throws SweepError naming the file.
struct NamedText {
  std::string name;  // for messages: the file it came from
  std::string text;
};
std::string merge_results(const std::vector<NamedText>& files, std::optional<std::size_t> expected);

// A CSV field or swept value as a number; none unless all of it is a finite number.
std::optional<double> to_number(const std::string& s);
// The mean of `v`; NaN when it is empty.
double mean(const std::vector<double>& v);

// Choosing epsilon from a sweep over formation.epsilon.
// An epsilon is safe when every run at it completed with zero contacts,
// reached the goal, and kept a clearance of at least epsilon/2 after
// formation.settle_time (min_clearance_after_settle; the whole run's
// min_clearance when the run ended before then).
struct EpsilonChoice {
  struct Row {
    std::string value;
    double epsilon = 0;
    std::size_t runs = 0;
    std::size_t reached = 0;  // runs that reached the goal
    std::size_t failed = 0;   // runs that did not complete
    double contacts_mean = 0;
    int contacts_max = 0;
    bool all_reached = false;
    double time_to_goal_mean = 0;  // over runs that reached; NaN if none
    double clearance_min = 0;      // the least over the runs; +inf if nothing in reach
    bool safe = false;
    std::string unsafe_because;  // empty when safe: which of the three it failed
  };
  std::vector<Row> rows;               // by epsilon
  std::optional<std::size_t> safest;   // smallest safe epsilon
  std::optional<std::size_t> fastest;  // least mean time to goal among the safe ones
};
EpsilonChoice choose_epsilon(const SweepSpec& spec, const std::vector<RunResult>& results);

}  // namespace formsim::sweep
