// Choosing epsilon from a sweep over formation.epsilon, and the number
// helpers that reading results takes.
#include "formsim/sweep.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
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

}  // namespace formsim::sweep
