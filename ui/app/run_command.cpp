#include "commands.hpp"
#include "video_look.hpp"

#include "formsim/io/atomic_file.hpp"
#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/sim/goal_progress.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"
#include "formsim/ui/editor.hpp"
#include "formsim/ui/plot.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"

#include <unistd.h>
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

struct RunOptions {
  std::string scene;
  std::string video, metrics, trace;
  std::string plot;  // --plot OUT.png
  std::string planner;
  std::string size = "1280x720";
  std::vector<std::string> sets;
  bool quiet = false;
  bool window = false;
  bool strict = false;  // exit 4 when the goal is not reached
  VideoLook look;
};

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int sig) { g_interrupted = sig; }  // SIGINT or SIGTERM

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Progress on stderr: a live line on a terminal, occasional plain lines otherwise.
class Progress {
 public:
  Progress(bool quiet, const Scene& scene)
      : enabled_(!quiet),
        tty_(::isatty(STDERR_FILENO) == 1),
        scene_(scene),
        duration_(scene.time.duration) {}

  void update(const Frame& frame, std::uint64_t steps) {
    if (!enabled_) return;
    const double wall = seconds_since(start_);
    if (wall < 1.0) return;  // short runs stay silent
    const double interval = tty_ ? 0.2 : 5.0;
    if (shown_ && wall - last_ < interval) return;
    last_ = wall;
    shown_ = true;
    // Both: the time limit bounds the run, the goal usually ends it.
    const double pct = duration_ > 0 ? 100.0 * frame.time / duration_ : 0.0;
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "formsim: t = %.1f / %.0f s (%3.0f%%), %3.0f%% of the way to the goal, %.0f "
                  "steps/s, contacts %d",
                  frame.time, duration_, pct, 100.0 * goal_progress(scene_, frame),
                  static_cast<double>(steps) / wall, frame.contacts_total);
    if (tty_)
      std::cerr << '\r' << buf << "\033[K" << std::flush;
    else
      std::cerr << buf << '\n' << std::flush;
  }

  void done() {
    if (enabled_ && tty_ && shown_) std::cerr << "\r\033[K" << std::flush;
  }

 private:
  bool enabled_;
  bool tty_;
  const Scene& scene_;
  double duration_;
  Clock::time_point start_ = Clock::now();
  double last_ = 0;
  bool shown_ = false;
};

int run(const RunOptions& o) {
  cv::Size size;
  try {
    const VideoSize v = parse_video_size(o.size);
    size = cv::Size(v.width, v.height);
    check_extension("--video", o.video, ".mp4");
    check_extension("--plot", o.plot, ".png");
    if (!o.video.empty() && (size.width % 2 || size.height % 2))
      throw BadInput{"--size: video needs an even width and height, got " + o.size};
    for (const auto& s : o.sets)
      if (s.find('=') == std::string::npos || s.front() == '=')
        throw BadInput{"--set: expected key=value, got '" + s + "'"};
  } catch (const BadInput& e) {
    print_error(e.message);
    return kExitBadInput;
  }

  // --window: the interactive editor, started in play mode.
  if (o.window) {
    if (!ui::display_available()) {
      print_error("no display");
      return kExitFailure;
    }
    ui::EditorOptions eo;
    eo.scene_path = resolve_scene_path(o.scene);
    eo.size = size;
    eo.play = true;
    eo.planner = o.planner;
    eo.overrides = o.sets;
    eo.agent_scale = o.look.agent_scale;
    try {
      return ui::run_editor(eo);
    } catch (const ui::EditorUnavailable& e) {
      print_error(e.what());
      return kExitFailure;
    }
  }

  const std::optional<LoadedScene> parsed = load_scene_arg(o.scene, o.sets);
  if (!parsed) return kExitBadInput;
  const LoadedScene& loaded = *parsed;
  if (!o.quiet)
    for (const std::string& w : scene_warnings(loaded.scene))
      std::cerr << o.scene << ": warning: " << w << '\n';

  std::optional<std::string> planner;
  try {
    if (!o.planner.empty()) planner = parse_planner("--planner", o.planner);
  } catch (const BadInput& e) {
    print_error(e.message);
    return kExitBadInput;
  }
  // Only a video or a plot draws the planner's regions.
  auto sim = std::make_unique<Simulation>(loaded.scene,
                                          SimOptions{planner, !o.video.empty() || !o.plot.empty()});

  try {
    // Ctrl-C stops the run; unfinished outputs are discarded on the way out.
    // Installed before any output (the video's temporary file) exists, so a
    // signal during start-up cannot leave one behind either.
    g_interrupted = 0;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    for (const std::string* out : {&o.video, &o.metrics, &o.trace, &o.plot})
      if (!out->empty()) check_writable(*out);

    std::unique_ptr<TraceRecorder> trace;
    if (!o.trace.empty()) {
      trace = std::make_unique<TraceRecorder>(*sim);
      sim->add_observer(trace.get());
    }
    std::unique_ptr<ui::VideoRecorder> video;
    if (!o.video.empty()) {
      ui::RenderOptions ro;
      ro.agent_scale = o.look.agent_scale;
      ro.legend = o.look.legend;
      ro.title = o.look.title;
      video = std::make_unique<ui::VideoRecorder>(*sim, o.video, size, ui::load_default_theme(), 30,
                                                  ro);
      sim->add_observer(video.get());
    }
    std::unique_ptr<ui::PlotRecorder> plot;
    if (!o.plot.empty()) {
      plot = std::make_unique<ui::PlotRecorder>(*sim);
      sim->add_observer(plot.get());
    }

    Progress progress(o.quiet, sim->scene());
    const auto t0 = Clock::now();
    std::uint64_t steps = 0;
    while (!sim->finished() && !g_interrupted) {
      sim->step();
      if ((++steps & 15u) == 0) progress.update(sim->frame(), steps);
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (g_interrupted) {
      progress.done();
      print_error(g_interrupted == SIGTERM ? "terminated; no outputs written"
                                           : "interrupted; no outputs written");
      return 128 + g_interrupted;  // 130 for SIGINT, 143 for SIGTERM
    }
    const double wall = seconds_since(t0);
    progress.done();

    Metrics m = sim->metrics();
    m.wall_time_s = wall;

    // Write every output even if one fails; report the first failure.
    OutputWrites outputs;
    auto attempt = [&outputs](auto&& write) { outputs.attempt(write); };
    if (video) attempt([&] { video->finish(); });
    if (trace) attempt([&] { write_file_atomic(o.trace, trace->csv()); });
    if (!o.metrics.empty()) attempt([&] { write_file_atomic(o.metrics, to_json(m)); });
    if (plot)
      attempt([&] {
        ui::write_png(o.plot,
                      ui::plot_run(sim->scene(), plot->record(), &m, ui::load_default_theme()));
      });

    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%s: %llu steps, sim time %.2f s, contacts %d, reached_goal %s, %.0f steps/s, "
                  "outcome %s",
                  m.scene.empty() ? o.scene.c_str() : m.scene.c_str(),
                  static_cast<unsigned long long>(m.steps), m.sim_time, m.contacts,
                  m.reached_goal ? "true" : "false",
                  wall > 0 ? static_cast<double>(m.steps) / wall : 0.0, m.outcome.c_str());
    std::cout << buf << '\n' << std::flush;

    if (const auto& failure = outputs.failure()) {
      print_error(*failure);
      return kExitFailure;
    }
    if (m.contacts > 0) return kExitContacts;
    return o.strict && !m.reached_goal ? kExitGoalMissed : kExitOk;
  } catch (const NumericalError& e) {
    print_error(e.what());  // "agent A1 has a non-finite state at step N"
    return kExitFailure;
  }
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub =
      app.add_subcommand("run", "Run a scene headless and write video, metrics and trace");
  sub->add_option("SCENE", o->scene, "Scene file (YAML), or the name of a shipped scene")
      ->required();
  sub->add_option("--video", o->video, "Write an MP4 video (30 frames per simulated second)")
      ->type_name("OUT.mp4");
  sub->add_option("--metrics", o->metrics, "Write the run metrics as JSON")->type_name("OUT.json");
  sub->add_option("--trace", o->trace, "Write the per-step trace as CSV")->type_name("OUT.csv");
  sub->add_option("--plot", o->plot,
                  "Write a PNG figure: paths, formation snapshots with free regions, contacts, "
                  "and time series")
      ->type_name("OUT.png");
  sub->add_option("--planner", o->planner, "Override leader.planner (" + planner_list() + ")")
      ->type_name("NAME");
  sub->add_option("--size", o->size, "Video size in pixels")
      ->type_name("WxH")
      ->capture_default_str();
  add_set_and_quiet(*sub, o->sets, o->quiet);
  add_video_look_options(*sub, o->look);
  sub->add_flag("--strict", o->strict,
                "Exit 4 when the run completes without contacts but the goal is not reached");
  sub->add_flag("--window", o->window,
                "Watch (and edit) the run in the interactive window; needs a display "
                "(see `formsim edit --help` for the controls)")
      ->excludes("--video")
      ->excludes("--metrics")
      ->excludes("--trace")
      ->excludes("--title");
  return {sub, [o]() { return run(*o); }};
}

}  // namespace formsim::app
