// Choosing epsilon from a sweep over formation.epsilon, and the number
// helpers that reading results takes.
#include "formsim/sweep.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

namespace formsim::sweep {

using namespace text;

std::optional<double> to_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

namespace {

// The clearance a run kept once under way.
double kept_clearance(const Metrics& m) {
  return m.min_clearance_after_settle.value_or(m.min_clearance);
}

std::string why_unsafe(const EpsilonChoice::Row& row) {
  std::string why;
  auto add = [&why](const std::string& part) { why += (why.empty() ? "" : "; ") + part; };
  if (row.failed) add(std::to_string(row.failed) + " failed");
  if (row.contacts_max > 0) add("contacts");
  if (row.reached + row.failed < row.runs)
    add(std::to_string(row.runs - row.failed - row.reached) + " missed the goal");
  if (row.clearance_min < row.epsilon / 2) add("clearance below epsilon/2");
  return why;
}

}  // namespace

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
    row.clearance_min = std::numeric_limits<double>::infinity();
    double csum = 0;
    std::vector<double> ttg;
    for (const RunResult* r : runs) {
      if (!r->error.empty()) {
        ++row.failed;
        continue;
      }
      csum += r->metrics.contacts;
      row.contacts_max = std::max(row.contacts_max, r->metrics.contacts);
      row.clearance_min = std::min(row.clearance_min, kept_clearance(r->metrics));
      if (r->metrics.reached_goal && r->metrics.time_to_goal) {
        ++row.reached;
        ttg.push_back(*r->metrics.time_to_goal);
      }
    }
    row.all_reached = row.reached == row.runs;
    row.contacts_mean = csum / static_cast<double>(runs.size());
    row.time_to_goal_mean = mean(ttg);
    row.unsafe_because = why_unsafe(row);
    row.safe = row.unsafe_because.empty();
    const std::size_t idx = c.rows.size();
    c.rows.push_back(row);
    if (row.safe) {
      if (!c.safest) c.safest = idx;
      if (!c.fastest || row.time_to_goal_mean < c.rows[*c.fastest].time_to_goal_mean)
        c.fastest = idx;
    }
  }
  return c;
}

}  // namespace formsim::sweep
