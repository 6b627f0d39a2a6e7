// formsim compare: one scene under several planners, stepped in lockstep,
// with a side-by-side video, an overlay plot and a metrics table.
#include "commands.hpp"
#include "video_look.hpp"

#include "formsim/io/atomic_file.hpp"
#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/goal_progress.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/ui/compare.hpp"
#include "formsim/ui/plot.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"

#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>

namespace formsim::app {

namespace {

struct CompareOptions {
  std::string scene;
  std::string planners = "free_region,leader_only";
  std::string video, plot;
  std::string size = "1280x720";
  std::vector<std::string> sets;
  bool quiet = false;
  VideoLook look;
};

volatile std::sig_atomic_t g_compare_stop = 0;
extern "C" void on_compare_interrupt(int) { g_compare_stop = 1; }

std::vector<std::string> split_planners(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  return out;
}

std::string cell(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

void print_table(const std::vector<Metrics>& ms, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %8s %8s %12s %11s %13s %9s %9s %8s", "planner",
                "contacts", "reached", "time_to_goal", "path_length", "min_clearance", "ferr_rms",
                "ferr_max", "wall_s");
  out << line << '\n';
  for (const auto& m : ms) {
    const std::string ttg = m.time_to_goal ? cell("%.2f", *m.time_to_goal) : std::string("-");
    std::snprintf(line, sizeof line, "%-14s %8d %8s %12s %11.2f %13.3f %9.4f %9.4f %8.2f",
                  m.planner.c_str(), m.contacts, m.reached_goal ? "true" : "false", ttg.c_str(),
                  m.path_length, m.min_clearance, m.formation_error_rms, m.formation_error_max,
                  m.wall_time_s);
    out << line << '\n';
  }
}

int compare(const CompareOptions& o) {
  cv::Size size;
  std::vector<std::string> planners = split_planners(o.planners);
  try {
    const VideoSize v = parse_video_size(o.size);
    size = cv::Size(v.width, v.height);
    check_extension("--video", o.video, ".mp4");
    check_extension("--plot", o.plot, ".png");
    if (!o.video.empty() && (size.width % 2 || size.height % 2))
      throw BadInput{std::string("--size: video needs an even width and height, got ") + o.size};
    if (planners.empty()) throw BadInput{"--planners: give at least one planner name"};
    if (planners.size() > 9) throw BadInput{"--planners: at most 9 planners"};
    for (const auto& s : o.sets)
      if (s.find('=') == std::string::npos || s.front() == '=')
        throw BadInput{std::string("--set: expected key=value, got '") + s + "'"};
  } catch (const BadInput& e) {
    print_error(e.message);
    return kExitBadInput;
  }

  const std::optional<LoadedScene> parsed = load_scene_arg(o.scene, o.sets);
  if (!parsed) return kExitBadInput;
  const LoadedScene& loaded = *parsed;
  std::vector<std::unique_ptr<Simulation>> sims;
  for (const auto& p : planners) {
    try {
      sims.push_back(std::make_unique<Simulation>(
          loaded.scene,
          SimOptions{parse_planner("--planners", p), !o.video.empty() || !o.plot.empty()}));
    } catch (const BadInput& e) {
      print_error(e.message);
      return kExitBadInput;
    }
  }

  try {
    for (const std::string* out : {&o.video, &o.plot})
      if (!out->empty()) check_writable(*out);
    const ui::Theme theme = ui::load_default_theme();
    const std::size_t n = sims.size();

    std::vector<std::unique_ptr<ui::PlotRecorder>> recorders;
    if (!o.plot.empty())
      for (auto& s : sims) {
        recorders.push_back(std::make_unique<ui::PlotRecorder>(*s));
        s->add_observer(recorders.back().get());
      }
    std::unique_ptr<ui::SplitScreen> split;
    std::unique_ptr<ui::VideoSink> sink;
    const double fps = 30;
    if (!o.video.empty()) {
      sink = std::make_unique<ui::VideoSink>(o.video, size, fps);
      split = std::make_unique<ui::SplitScreen>(
          loaded.scene, planners, size, theme,
          ui::SplitScreenOptions{o.look.title, o.look.legend, o.look.agent_scale});
      for (std::size_t i = 0; i < n; ++i) split->draw(i, sims[i]->frame());
      sink->write(split->image());
    }
    long next_frame = 1;
    std::vector<char> frozen(n, 0);
    std::vector<double> wall(n, 0);
    using Clock = std::chrono::steady_clock;
    const bool tty = ::isatty(STDERR_FILENO) == 1 && !o.quiet;
    const auto t0 = Clock::now();
    double last_progress = 0;
    g_compare_stop = 0;
    std::signal(SIGINT, on_compare_interrupt);
    std::signal(SIGTERM, on_compare_interrupt);
    auto running = [&] {
      for (auto& s : sims)
        if (!s->finished()) return true;
      return false;
    };
    double now = 0;
    while (running() && !g_compare_stop) {
      for (std::size_t i = 0; i < n; ++i) {
        if (sims[i]->finished()) continue;
        const auto ts = Clock::now();
        sims[i]->step();
        wall[i] += std::chrono::duration<double>(Clock::now() - ts).count();
        now = std::max(now, sims[i]->frame().time);
        if (split) split->accumulate(i, sims[i]->frame());
      }
      if (split) {
        bool emitted = false;
        while (now + 1e-9 >= static_cast<double>(next_frame) / fps || (!running() && !emitted)) {
          for (std::size_t i = 0; i < n; ++i) {
            if (frozen[i]) continue;
            split->draw(i, sims[i]->frame());
            if (sims[i]->finished()) frozen[i] = 1;
          }
          sink->write(split->image());
          ++next_frame;
          emitted = true;
        }
      }
      if (tty) {
        const double w = std::chrono::duration<double>(Clock::now() - t0).count();
        if (w - last_progress > 0.2) {
          last_progress = w;
          double way = 1;  // the planner farthest behind sets the pace
          for (std::size_t i = 0; i < n; ++i)
            way = std::min(way, goal_progress(sims[i]->scene(), sims[i]->frame()));
          std::fprintf(stderr,
                       "\rformsim: compare t = %.1f / %.0f s, slowest %3.0f%% of the way to the "
                       "goal\033[K",
                       now, loaded.scene.time.duration, 100.0 * way);
        }
      }
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (tty && last_progress > 0) std::fprintf(stderr, "\r\033[K");
    if (g_compare_stop) {
      print_error("interrupted; no outputs written");
      return 130;
    }

    std::vector<Metrics> ms;
    for (std::size_t i = 0; i < n; ++i) {
      ms.push_back(sims[i]->metrics());
      ms.back().wall_time_s = wall[i];
    }
    OutputWrites outputs;
    auto attempt = [&outputs](auto&& write) { outputs.attempt(write); };
    if (sink) attempt([&] { sink->finish(); });
    if (!o.plot.empty())
      attempt([&] {
        std::vector<ui::RunRecord> runs;
        for (const auto& r : recorders) runs.push_back(r->record());
        ui::write_png(o.plot, ui::plot_compare(loaded.scene, runs, ms, theme));
      });
    std::cout << (loaded.scene.name.empty() ? o.scene : loaded.scene.name) << ": " << n
              << " planners, sim time " << cell("%.2f", now) << " s\n";
    print_table(ms, std::cout);
    std::cout << std::flush;
    if (const auto& failure = outputs.failure()) {
      print_error(*failure);
      return kExitFailure;
    }
    return kExitOk;
  } catch (const NumericalError& e) {
    print_error(std::string("numerical failure: ") + e.what());
    return kExitFailure;
  }
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand(
      "compare", "Run one scene under several planners side by side (video, plot, metrics table)");
  sub->add_option("SCENE", o->scene, "Scene file (YAML), or the name of a shipped scene")
      ->required();
  sub->add_option("--planners", o->planners,
                  "Comma-separated planners to compare (of " + planner_list() + ")")
      ->type_name("A,B,...")
      ->capture_default_str();
  sub->add_option("--video", o->video,
                  "Write a split-screen MP4: one panel per planner, synchronised time")
      ->type_name("OUT.mp4");
  sub->add_option("--plot", o->plot,
                  "Write a PNG: the leaders' paths of every planner, and metric bars")
      ->type_name("OUT.png");
  sub->add_option("--size", o->size,
                  "Video size in pixels (the panels in the grid that shows the scene largest)")
      ->type_name("WxH")
      ->capture_default_str();
  add_set_and_quiet(*sub, o->sets, o->quiet);
  add_video_look_options(*sub, o->look);
  sub->footer(
      "Prints a metrics table (one row per planner) on stdout. Exit status: 0 when every run "
      "completed (contacts do not change it, unlike 'run'), 2 on bad input, 1 on any other "
      "failure, 130 when interrupted.");
  return {sub, [o]() { return compare(*o); }};
}

}  // namespace formsim::app
