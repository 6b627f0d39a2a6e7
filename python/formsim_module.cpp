// The Python module formsim._formsim (pybind11): scenes in and out as YAML
// text, runs whose metrics are the CLI's JSON, and a steppable simulation
// whose state comes out as numpy arrays (docs/python.md). Long calls release
// the GIL, so Python threads run scenes in parallel.
#include "formsim/io/atomic_file.hpp"
#include "formsim/planning/planner_registry.hpp"
#include "formsim/registry.hpp"
#include "formsim/scene/formations.hpp"
#include "formsim/scene/scene_io.hpp"
#include "formsim/scene/vocabulary.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"
#include "formsim/sweep.hpp"

#ifdef FORMSIM_PY_RENDER
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"

#include <opencv2/imgproc.hpp>
#endif

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace formsim;

namespace {

// A scene argument: a path, a shipped scene's name, or a Scene; with the
// overrides of `set` (and time.seed), applied as the CLI's --set applies them.
LoadedScene scene_of(const py::object& scene, const std::vector<std::string>& sets) {
  if (py::isinstance<Scene>(scene)) {
    const Scene& s = scene.cast<const Scene&>();
    return load_scene_string(save_scene_string(s), s.name, sets);
  }
  return load_scene_file(registry::resolve_scene_path(scene.cast<std::string>()), sets);
}

// `set` as a list of "key=value" or a dict {key: value}, then the seed.
std::vector<std::string> overrides_of(const py::object& set,
                                      const std::optional<std::uint64_t>& seed) {
  std::vector<std::string> out;
  if (!set.is_none()) {
    if (py::isinstance<py::dict>(set)) {
      for (auto item : set.cast<py::dict>()) {
        const py::object value = py::reinterpret_borrow<py::object>(item.second);
        std::string text = py::isinstance<py::bool_>(value)
                               ? (value.cast<bool>() ? "true" : "false")
                               : py::str(value).cast<std::string>();
        out.push_back(py::str(item.first).cast<std::string>() + "=" + text);
      }
    } else {
      out = set.cast<std::vector<std::string>>();
    }
  }
  if (seed) out.push_back("time.seed=" + std::to_string(*seed));
  return out;
}

std::optional<std::string> planner_of(const std::optional<std::string>& name) {
  if (!name || find_planner(*name)) return name;
  throw py::value_error(unknown_planner_message(*name));
}

// Points as an (N, 2) float64 array.
py::array_t<double> points(const std::vector<Vec2>& pts) {
  py::array_t<double> out({static_cast<py::ssize_t>(pts.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    a(i, 0) = pts[i].x();
    a(i, 1) = pts[i].y();
  }
  return out;
}

// A formation leader's planner as it reasons now (Frame's PlannerView).
py::dict planner_dict(const PlannerView& v) {
  py::dict d;
  d["step"] = to_string(v.step);
  d["free_region"] = points(v.free_region);
  d["swept_region"] = points(v.swept_region);
  d["goal_heading"] = v.goal_heading;
  d["chosen_heading"] = v.chosen_heading;
  d["sensed_points"] = points(v.sensed_points);
  d["last_scan"] = points(v.last_scan);
  d["route"] = points(v.route);
  d["unreachable"] = v.unreachable;
  return d;
}

py::object json_dict(const std::string& json) {
  return py::module_::import("json").attr("loads")(json);
}

py::dict run(const py::object& scene, const std::optional<std::string>& planner,
             const py::object& set, const std::optional<std::uint64_t>& seed,
             const std::optional<std::string>& video, const std::optional<std::string>& trace) {
#ifndef FORMSIM_PY_RENDER
  if (video) throw std::runtime_error("run: this formsim was built without its UI: no video");
#endif
  const LoadedScene loaded = scene_of(scene, overrides_of(set, seed));
  if (planner && *planner == "external")
    throw py::value_error("run(): an external planner needs a Simulation to command its leaders");
  const std::optional<std::string> kind = planner_of(planner);
  std::string json;
  {
    py::gil_scoped_release free;
    // Only a video draws the planner's regions, as with the CLI.
    Simulation sim(loaded.scene, SimOptions{kind, video.has_value()});
#ifdef FORMSIM_PY_RENDER
    std::unique_ptr<ui::VideoRecorder> film;
    if (video) {
      ui::RenderOptions look;
      look.legend = true;  // as run --video draws it
      film = std::make_unique<ui::VideoRecorder>(sim, *video, cv::Size(1280, 720),
                                                 ui::load_default_theme(), 30, look);
      sim.add_observer(film.get());
    }
#endif
    std::unique_ptr<TraceRecorder> recorder;
    if (trace) {
      recorder = std::make_unique<TraceRecorder>(sim);
      sim.add_observer(recorder.get());
    }
    const auto t0 = std::chrono::steady_clock::now();
    sim.run();
    Metrics m = sim.metrics();
    m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (recorder) write_file_atomic(*trace, recorder->csv());
#ifdef FORMSIM_PY_RENDER
    if (film) film->finish();
#endif
    json = to_json(m);
  }
  return json_dict(json);
}

// A sweep as `formsim sweep` reads its arguments (SCENE, --set KEY=VALUES...,
// --seeds A..B). Throws SweepError.
sweep::SweepSpec sweep_spec(const std::string& scene, const std::vector<std::string>& sets,
                            const std::optional<std::string>& seeds) {
  sweep::SweepSpec spec;
  spec.scene_path = registry::resolve_scene_path(scene);
  for (const std::string& s : sets) spec.params.push_back(sweep::parse_sweep_set(s));
  if (seeds) spec.seeds = sweep::parse_seed_range(*seeds);
  return spec;
}

// Combination `index` of the sweep, run as `formsim sweep` runs it: its
// results.csv row. Every combination is a shard of its own.
std::string sweep_row(const std::string& scene, const std::vector<std::string>& sets,
                      const std::optional<std::string>& seeds, std::size_t index) {
  const sweep::SweepSpec spec = sweep_spec(scene, sets, seeds);
  const std::size_t n = spec.combinations();
  if (index >= n) throw py::index_error("sweep_row: index out of range");
  py::gil_scoped_release free;
  sweep::SweepOptions options;
  options.shard = {index + 1, n};
  return sweep::results_csv_row(sweep::run_sweep(spec, options).at(0));
}

// The simulation of a scene, stepped from Python.
class PySimulation {
 public:
  PySimulation(const py::object& scene, const std::optional<std::string>& planner,
               const py::object& set)
      : sim_(std::make_unique<Simulation>(scene_of(scene, overrides_of(set, std::nullopt)).scene,
                                          options_of(planner))) {}

  // planner "external": the leaders drive by command().
  static SimOptions options_of(const std::optional<std::string>& planner) {
    SimOptions o;
    if (planner && *planner == "external")
      o.external = true;
    else
      o.planner = planner_of(planner);
    return o;
  }
  void command(const std::string& agent_id, double v, double omega) {
    try {
      sim_->command(agent_id, v, omega);
    } catch (const std::invalid_argument& e) {
      throw py::key_error(e.what());
    } catch (const std::logic_error& e) {
      throw py::value_error(e.what());
    }
  }

  void step(long n) {
    if (n < 0) throw py::value_error("step(n): n must not be negative");
    py::gil_scoped_release free;
    for (long i = 0; i < n && !sim_->finished(); ++i) sim_->step();
  }
  double time() const { return sim_->frame().time; }
  bool done() const { return sim_->finished(); }
  int contacts() const { return sim_->frame().contacts_total; }
  std::vector<std::string> agent_ids() const {
    std::vector<std::string> ids;
    for (const AgentSpec& a : all_agents(sim_->scene())) ids.push_back(a.id);
    return ids;
  }
  py::array_t<double> poses() const {
    const auto& agents = sim_->frame().agents;
    py::array_t<double> out({static_cast<py::ssize_t>(agents.size()), py::ssize_t{3}});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      a(i, 0) = agents[i].p.x();
      a(i, 1) = agents[i].p.y();
      a(i, 2) = agents[i].theta;
    }
    return out;
  }
  py::array_t<double> velocities() const {
    const auto& agents = sim_->frame().agents;
    py::array_t<double> out({static_cast<py::ssize_t>(agents.size()), py::ssize_t{2}});
    auto a = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < agents.size(); ++i) {
      a(i, 0) = agents[i].v;
      a(i, 1) = agents[i].w;
    }
    return out;
  }
  py::object metrics() const { return json_dict(to_json(sim_->metrics())); }
  // The frame: time, contacts, formation error and each formation leader's
  // planner (the first one's keys at the top level too).
  py::dict frame() const {
    const Frame& f = sim_->frame();
    py::dict d = planner_dict(f.planners.front());
    d["time"] = f.time;
    d["steps"] = f.step;
    d["contacts"] = f.contacts_total;
    d["formation_error"] = f.formation_error;
    py::list planners;
    for (const PlannerView& v : f.planners) planners.append(planner_dict(v));
    d["planners"] = planners;
    return d;
  }
  py::array_t<std::uint8_t> render(int width, int height) {
#ifdef FORMSIM_PY_RENDER
    if (width < 64 || height < 64 || width > 7680 || height > 4320)
      throw py::value_error("render: size must be 64x64 to 7680x4320");
    py::array_t<std::uint8_t> out({height, width, 3});
    {
      py::gil_scoped_release free;
      if (!painter_) {
        painter_ = std::make_unique<Painter>();
        sim_->add_observer(painter_.get());  // for the simulation's life: it has no removal
      }
      if (!painter_->renderer || painter_->renderer->size() != cv::Size(width, height)) {
        painter_->renderer = std::make_unique<ui::Renderer>(sim_->scene(), cv::Size(width, height),
                                                            ui::load_default_theme());
        painter_->renderer->set_planner_name(sim_->planner_name());
      }
      cv::Mat bgr;
      painter_->renderer->draw(sim_->frame(), bgr);
      cv::Mat rgb(height, width, CV_8UC3, out.mutable_data());
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    }
    return out;
#else
    (void)width;
    (void)height;
    throw std::runtime_error("render: this formsim was built without its UI (-DFORMSIM_UI=OFF)");
#endif
  }
  const Scene& scene() const { return sim_->scene(); }

 private:
  std::unique_ptr<Simulation> sim_;
#ifdef FORMSIM_PY_RENDER
  // Draws like a video does: every step's trail points and contacts are
  // accumulated from the first render() on (at a new size, from then on).
  struct Painter : StepObserver {
    void after_step(const Simulation&, const Frame& f) override { renderer->accumulate(f); }
    std::unique_ptr<ui::Renderer> renderer;
  };
  std::unique_ptr<Painter> painter_;
#endif
};

}  // namespace

PYBIND11_MODULE(_formsim, m) {
  m.doc() = "formsim's engine: scenes, runs and simulations (docs/python.md)";
  static py::exception<SceneError> scene_error(m, "SceneError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SceneError& e) {
      PyErr_SetString(scene_error.ptr(), e.what());
    }
  });

  py::class_<Scene>(m, "Scene", "A scene: what a scene file holds")
      .def_property_readonly("name", [](const Scene& s) { return s.name; })
      .def("to_yaml", &save_scene_string,
           "The scene as version-1 YAML text, as the editor saves it")
      .def_property_readonly(
          "formations",
          [](const Scene& s) {
            py::list out;
            for (const FormationEntry& e : s.formations) {
              py::dict d;
              std::vector<std::string> ids;
              for (const AgentSpec& a : e.agents) ids.push_back(a.id);
              d["leader"] = ids.front();
              d["agents"] = ids;
              d["goal"] = py::make_tuple(e.leader.goal.x(), e.leader.goal.y());
              d["goal_tolerance"] = e.leader.goal_tolerance;
              d["speed"] = e.leader.speed;
              d["max_speed"] = e.formation.max_speed;
              d["spacing"] = e.formation.spacing;
              d["epsilon"] = e.formation.epsilon;
              d["agent_radius"] = e.formation.agent_radius;
              d["planner"] = e.leader.planner;
              d["planner_options"] = e.leader.planner_options;
              out.append(d);
            }
            return out;
          },
          "Each formation: leader, agents (ids), goal (x, y), goal_tolerance, speed, max_speed, "
          "spacing, epsilon, agent_radius, planner, planner_options (those the scene sets)")
      .def("__repr__", [](const Scene& s) { return "<formsim.Scene '" + s.name + "'>"; });

  m.def(
      "load",
      [](const std::string& path) {
        return load_scene_file(registry::resolve_scene_path(path)).scene;
      },
      py::arg("path"),
      "Reads a scene file, or a shipped scene by name. Raises SceneError with the CLI's "
      "FILE:LINE: key.path: message line.");
  m.def(
      "loads",
      [](const std::string& text, const std::string& name) {
        return load_scene_string(text, name).scene;
      },
      py::arg("text"), py::arg("name") = "<string>",
      "Reads a scene from YAML text; errors name the file as `name`.");
  m.def(
      "planners",
      [] {
        py::list out;
        for (const std::string& name : planner_names()) {
          const PlannerInfo& p = *find_planner(name);
          py::list options;
          for (const PlannerOption& o : p.options) {
            py::dict d;
            d["name"] = o.name;
            d["default"] = o.default_value;
            d["help"] = o.help;
            d["min"] = o.min;
            d["max"] = o.max;
            options.append(d);
          }
          py::dict d;
          d["name"] = p.name;
          d["help"] = p.help;
          d["options"] = options;
          out.append(d);
        }
        return out;
      },
      "The registered planners, as leader.planner and `planner=` name them: a dict each of "
      "name, help and options (each name, default, help, min, max)");
  m.def("run", &run, py::arg("scene"), py::arg("planner") = py::none(), py::arg("set") = py::none(),
        py::arg("seed") = py::none(), py::arg("video") = py::none(), py::arg("trace") = py::none(),
        "Runs a scene to the end; returns the metrics as `formsim run --metrics` writes them. "
        "video: an MP4 as `run --video` writes it (1280x720); trace: the `run --trace` CSV.");

  static py::exception<sweep::SweepError> sweep_error(m, "SweepError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sweep::SweepError& e) {
      PyErr_SetString(sweep_error.ptr(), e.what());
    }
  });
  m.def(
      "sweep_size",
      [](const std::string& scene, const std::vector<std::string>& sets,
         const std::optional<std::string>& seeds) {
        return sweep_spec(scene, sets, seeds).combinations();
      },
      py::arg("scene"), py::arg("sets"), py::arg("seeds") = py::none(),
      "How many runs `formsim sweep SCENE --set ... --seeds ...` makes");
  m.def(
      "sweep_header",
      [](const std::string& scene, const std::vector<std::string>& sets,
         const std::optional<std::string>& seeds) {
        return sweep::results_csv_header(sweep_spec(scene, sets, seeds));
      },
      py::arg("scene"), py::arg("sets"), py::arg("seeds") = py::none(),
      "The header line of that sweep's results.csv");
  m.def("sweep_row", &sweep_row, py::arg("scene"), py::arg("sets"), py::arg("seeds"),
        py::arg("index"), "Runs that sweep's run `index`; returns its results.csv line");

  py::class_<PySimulation>(m, "Simulation", "A scene's simulation, stepped from Python")
      .def(py::init<const py::object&, const std::optional<std::string>&, const py::object&>(),
           py::arg("scene"), py::arg("planner") = py::none(), py::arg("set") = py::none())
      .def("command", &PySimulation::command, py::arg("agent_id"), py::arg("v"), py::arg("omega"),
           "With planner='external': leader agent_id's command (v, omega in rad/s), held "
           "until the next call and saturated as a planner's")
      .def("step", &PySimulation::step, py::arg("n") = 1,
           "Advances n fixed steps (fewer when the run finishes)")
      .def_property_readonly("time", &PySimulation::time, "Simulated time, s")
      .def_property_readonly("done", &PySimulation::done, "The goal is reached or time is up")
      .def_property_readonly("contacts", &PySimulation::contacts, "Contacts begun so far")
      .def_property_readonly("agent_ids", &PySimulation::agent_ids, "Agent ids, in pose order")
      .def("poses", &PySimulation::poses, "(N, 3) float64: x, y, theta (rad) of each agent")
      .def("velocities", &PySimulation::velocities,
           "(N, 2) float64: commanded v and omega (rad/s) of each agent")
      .def("metrics", &PySimulation::metrics, "The metrics so far, as run() returns them")
      .def("frame", &PySimulation::frame,
           "The state after the last step: time, contacts, formation_error, and the leader's "
           "planner (Table 1 step, free_region, swept_region, goal and chosen heading in rad, "
           "sensed_points, last_scan, route as (N, 2) arrays); `planners` has each formation's")
      .def("render", &PySimulation::render, py::arg("width") = 1280, py::arg("height") = 720,
           "The frame drawn as a video draws it: an (H, W, 3) uint8 RGB array")
      .def_property_readonly("scene", &PySimulation::scene, "The scene being run");
}
