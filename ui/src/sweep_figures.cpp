// A sweep's summary figure, and the figure of the choice of epsilon.
#include "formsim/ui/sweep_figures.hpp"

#include "formsim/ui/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace formsim::ui {

using sweep::CsvTable;
using sweep::EpsilonChoice;
using sweep::mean;
using sweep::SweepError;
using sweep::to_number;

namespace {

struct Group {
  std::string label;
  std::map<double, std::vector<std::size_t>> at;  // x -> row indices
};

// The most runs any point of any group stands for.
std::size_t runs_per_point(const std::vector<Group>& groups) {
  std::size_t n = 0;
  for (const Group& g : groups)
    for (const auto& [x, rows] : g.at) n = std::max(n, rows.size());
  return n;
}

// Per group, how many runs at each x satisfy `pred`.
template <class Pred>
std::vector<Series> count_of(Pred pred, const std::vector<Group>& groups, const CsvTable& table,
                             bool seeds, const Theme& theme) {
  std::vector<Series> out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Series s;
    s.label = groups[g].label.empty() ? std::string(seeds ? "over seeds" : "") : groups[g].label;
    s.color = theme.series_color(g).bgr();
    for (const auto& [x, rows] : groups[g].at) {
      s.x.push_back(x);
      s.y.push_back(static_cast<double>(std::count_if(
          rows.begin(), rows.end(), [&](std::size_t i) { return pred(table.rows[i]); })));
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

void write_summary_png(const std::string& path, const CsvTable& table, const Theme& theme) {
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
      s.label =
          groups[g].label.empty() ? std::string(seeds ? "mean over seeds" : "") : groups[g].label;
      s.color = theme.series_color(g).bgr();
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
  Chart contacts{std::string("contacts") + per,
                 xl,
                 "contacts",
                 series_of("contacts", false),
                 xticks,
                 {},
                 true};
  Chart ttg{std::string("time to goal") + (seeds ? std::string(" (mean over seeds that reached)")
                                                 : " (gaps: missed the goal)"),
            xl,
            "time to goal (s)",
            series_of("time_to_goal", true),
            xticks,
            {},
            false};
  // Where the agents start (a wall just behind them) would set the whole
  // run's minimum; the figure shows the one once under way when the table
  // has it.
  const bool settled = table.column("min_clearance_after_settle") >= 0;
  Chart clr{std::string(settled ? "minimum clearance after formation.settle_time"
                                : "minimum clearance over the whole run") +
                per,
            xl,
            "clearance (units)",
            series_of(settled ? "min_clearance_after_settle" : "min_clearance", false),
            xticks,
            {},
            true};
  // Runs that missed the goal have no time to goal: counted here, they are
  // not only gaps in the line above.
  Chart missed{
      "runs that missed the goal (of " + std::to_string(runs_per_point(groups)) + " per point)",
      xl,
      "runs",
      count_of(
          [&](const std::vector<std::string>& r) {
            const int reached = table.column("reached_goal");
            return reached >= 0 && r[reached] != "true";
          },
          groups, table, seeds, theme),
      xticks,
      {},
      true};
  std::string title = "sweep summary: ";
  title += std::to_string(table.rows.size());
  title += " runs";
  const int sc = table.column("scene");
  if (sc >= 0 && !table.rows.empty()) {
    title += " of ";
    title += table.rows[0][sc];
  }
  write_png(path, plot_charts(title, {contacts, ttg, missed, clr}, theme, {1200, 1500}));
}

void write_epsilon_png(const std::string& path, const EpsilonChoice& choice,
                       const std::string& scene_name, const Theme& theme) {
  Series cm{"mean contacts", {}, {}, theme.series_color(0).bgr(), false, true};
  Series cx{"max contacts", {}, {}, theme.series_color(1).bgr(), true, true};
  Series tt{"mean (all runs reached)", {}, {}, theme.series_color(2).bgr(), false, true};
  Series tp{"mean (not all reached)", {}, {}, theme.series_color(4).bgr(), true, true};
  Series cl{"least over runs", {}, {}, theme.series_color(3).bgr(), false, true};
  Series half{"epsilon / 2 (safe above)", {}, {}, theme.series_color(5).bgr(), true, false};
  for (const auto& r : choice.rows) {
    cl.x.push_back(r.epsilon);
    cl.y.push_back(std::isfinite(r.clearance_min) ? r.clearance_min : NAN);
    half.x.push_back(r.epsilon);
    half.y.push_back(r.epsilon / 2);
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
  std::string per =
      runs > 1 ? std::string(" over ") + std::to_string(runs) + " runs per epsilon" : "";
  Chart a{std::string("contacts vs epsilon") + per,
          "formation.epsilon (scene units)",
          "contacts",
          {cm, cx},
          {},
          marks1,
          true};
  Chart b{std::string("time to goal vs epsilon") + per + " (gaps: no run reached)",
          "formation.epsilon (scene units)",
          "time to goal (s)",
          {tp, tt},
          {},
          marks2,
          false};
  Chart d{std::string("clearance after settle_time vs epsilon") + per +
              " (safe: above epsilon/2, no contacts, all reached)",
          "formation.epsilon (scene units)",
          "clearance (units)",
          {half, cl},
          {},
          marks1,
          true};
  std::string title = "choosing epsilon: ";
  title += scene_name;
  write_png(path, plot_charts(title, {a, b, d}, theme, {1200, 1400}));
}

}  // namespace formsim::ui
