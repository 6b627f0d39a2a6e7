// The sweep's spec: value lists and ranges, seeds, combinations and shards.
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
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

namespace formsim::sweep {

using namespace text;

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

Shard shard_from_slurm(const std::function<const char*(const char*)>& env) {
  auto number = [&](const char* name, bool required) -> std::optional<long long> {
    const char* v = env(name);
    if (!v || !*v) {
      if (!required) return std::nullopt;
      throw SweepError(std::string("--shard auto: ") + name +
                       " is not set: run it as a Slurm job array (sbatch --array=...), "
                       "or give --shard i/n");
    }
    const std::string t = trim(v);
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos)
      throw SweepError(std::string("--shard auto: ") + name + " is '" + v +
                       "', not a whole number");
    return std::stoll(t);
  };
  const long long id = *number("SLURM_ARRAY_TASK_ID", true);
  const long long min = *number("SLURM_ARRAY_TASK_MIN", true);
  const long long count = *number("SLURM_ARRAY_TASK_COUNT", true);
  const long long step = number("SLURM_ARRAY_TASK_STEP", false).value_or(1);
  if (count < 1 || step < 1 || id < min || (id - min) % step != 0 || (id - min) / step >= count)
    throw SweepError("--shard auto: task " + std::to_string(id) + " is not one of " +
                     std::to_string(count) + " tasks from " + std::to_string(min) +
                     " in steps of " + std::to_string(step));
  return Shard{static_cast<std::size_t>((id - min) / step + 1), static_cast<std::size_t>(count)};
}

Shard parse_shard(const std::string& text) {
  if (trim(text) == "auto")
    return shard_from_slurm([](const char* name) { return std::getenv(name); });
  const auto slash = text.find('/');
  auto bad = [&] {
    return SweepError(err("--shard: expected i/n with 1 <= i <= n, got '", text + "'"));
  };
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

}  // namespace formsim::sweep
