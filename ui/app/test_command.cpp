// formsim test PATH...: each scene's expect: block held against its run, as
// the project's own scene tests hold them (formsim/sim/expectations.hpp):
// one line per scene, a summary, JUnit XML for CI, exit 0 only if all pass.
#include "commands.hpp"

#include "formsim/io/atomic_file.hpp"
#include "formsim/sim/expectations.hpp"
#include "formsim/sim/simulation.hpp"
#include "formsim/sim/trace_recorder.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace formsim::app {

namespace {

namespace fs = std::filesystem;

struct TestOptions {
  std::vector<std::string> paths;
  unsigned jobs = 0;
  std::string junit;
};

struct Outcome {
  std::string file;
  std::string name;   // the scene's name, or the file's stem
  std::string error;  // bad input: the loader's line
  std::vector<std::string> unmet;
  bool has_expect = false;
  Metrics metrics;
  double seconds = 0;
};

// The scene files: each file argument, and each folder's *.yaml, sorted.
std::vector<std::string> scene_files(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> here;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file() && e.path().extension() == ".yaml")
          here.push_back(e.path().string());
      std::sort(here.begin(), here.end());
      if (here.empty()) throw BadInput{p + ": no .yaml scene files in this folder"};
      out.insert(out.end(), here.begin(), here.end());
    } else {
      out.push_back(resolve_scene_path(p));
    }
  }
  return out;
}

Outcome test_one(const std::string& file) {
  Outcome o;
  o.file = file;
  o.name = fs::path(file).stem().string();
  if (const std::string why = no_such_scene(file); !why.empty()) {
    o.error = file + ":0: " + why;
    return o;
  }
  try {
    const LoadedScene loaded = load_scene_file(file);
    o.name = loaded.scene.name;
    o.has_expect = loaded.scene.expect.has_value();
    const auto t0 = std::chrono::steady_clock::now();
    Simulation sim(loaded.scene, SimOptions{{}, false});
    sim.run();
    o.metrics = sim.metrics();
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.has_expect) o.unmet = unmet_expectations(*loaded.scene.expect, o.metrics);
  } catch (const SceneError& e) {
    o.error = e.what();
  } catch (const std::exception& e) {
    o.unmet.push_back(std::string("the run failed: ") + e.what());
  }
  return o;
}

std::string xml(const std::string& s) {
  std::string out;
  for (const char c : s) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' ? '?' : c;
    }
  return out;
}

std::string junit_xml(const std::vector<Outcome>& outcomes) {
  int failures = 0, errors = 0;
  double total = 0;
  for (const Outcome& o : outcomes) {
    failures += o.error.empty() && !o.unmet.empty() ? 1 : 0;
    errors += o.error.empty() ? 0 : 1;
    total += o.seconds;
  }
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<testsuites>\n<testsuite name=\"formsim scenes\" tests=\"" +
       std::to_string(outcomes.size()) + "\" failures=\"" + std::to_string(failures) +
       "\" errors=\"" + std::to_string(errors) + "\" time=\"" + format_double(total) + "\">\n";
  for (const Outcome& o : outcomes) {
    s += "  <testcase classname=\"formsim.scenes\" name=\"" + xml(o.name) + "\" file=\"" +
         xml(o.file) + "\" time=\"" + format_double(o.seconds) + "\"";
    if (!o.error.empty()) {
      s += ">\n    <error message=\"" + xml(o.error) + "\"/>\n  </testcase>\n";
    } else if (!o.unmet.empty()) {
      std::string all;
      for (const std::string& u : o.unmet) all += (all.empty() ? "" : "; ") + u;
      s += ">\n    <failure message=\"" + xml(all) + "\"/>\n  </testcase>\n";
    } else {
      s += "/>\n";
    }
  }
  s += "</testsuite>\n</testsuites>\n";
  return s;
}

std::string line_of(const Outcome& o) {
  if (!o.error.empty()) return "ERROR " + o.error;
  if (!o.unmet.empty()) {
    std::string why;
    for (const std::string& u : o.unmet) why += (why.empty() ? "" : "; ") + u;
    return "FAIL " + o.file + ": " + why;
  }
  const Metrics& m = o.metrics;
  char facts[96];
  if (m.time_to_goal)
    std::snprintf(facts, sizeof facts, "%d contacts, goal at %.2f s", m.contacts, *m.time_to_goal);
  else
    std::snprintf(facts, sizeof facts, "%d contacts, outcome %s", m.contacts, m.outcome.c_str());
  return "PASS " + o.file + " (" + facts + (o.has_expect ? "" : "; no expect: block") + ")";
}

int test(const TestOptions& opt) {
  std::vector<std::string> files;
  try {
    files = scene_files(opt.paths);
  } catch (const BadInput& e) {
    print_error(e.message);
    return kExitBadInput;
  }
  if (!opt.junit.empty()) check_writable(opt.junit);
  std::vector<Outcome> outcomes(files.size());
  std::vector<char> finished(files.size(), 0);
  std::atomic<std::size_t> next{0};
  std::mutex print;
  std::size_t printed = 0;
  // Lines come out in the files' order, each as soon as those before it are done.
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < files.size();) {
      Outcome o = test_one(files[k]);
      std::lock_guard<std::mutex> lock(print);
      outcomes[k] = std::move(o);
      finished[k] = 1;
      for (; printed < files.size() && finished[printed]; ++printed)
        std::cout << line_of(outcomes[printed]) << '\n' << std::flush;
    }
  };
  const unsigned jobs =
      std::max(1u, std::min<unsigned>(opt.jobs ? opt.jobs : std::thread::hardware_concurrency(),
                                      static_cast<unsigned>(files.size())));
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < jobs; ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

  std::size_t passed = 0, failed = 0, bad = 0;
  for (const Outcome& o : outcomes) (o.error.empty() ? (o.unmet.empty() ? passed : failed) : bad)++;
  std::cout << passed << " passed, " << failed << " failed";
  if (bad) std::cout << ", " << bad << " not valid scenes";
  std::cout << '\n';
  if (!opt.junit.empty()) {
    try {
      write_file_atomic(opt.junit, junit_xml(outcomes));
    } catch (const std::exception& e) {
      print_error(e.what());
      return kExitFailure;
    }
  }
  if (bad) return kExitBadInput;
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

Command add_test_command(CLI::App& app) {
  auto o = std::make_shared<TestOptions>();
  CLI::App* sub = app.add_subcommand(
      "test", "Run scenes and assert their expect: blocks (a regression suite for your scenes)");
  sub->add_option("PATH", o->paths, "Scene files, shipped scenes' names, or folders of *.yaml")
      ->required();
  sub->add_option("--jobs,-j", o->jobs, "Scenes run at once (default: the hardware threads)")
      ->type_name("N")
      ->check(CLI::Range(1u, 1024u));
  sub->add_option("--junit", o->junit, "Also write the results as JUnit XML (for CI)")
      ->type_name("FILE.xml");
  sub->footer(
      "Prints PASS or FAIL (and why) per scene, then 'N passed, M failed'. Asserts contacts, "
      "reached_goal, outcome, max_formation_error_rms, max_time_to_goal and min_clearance. Exit "
      "status: 0 when every scene passes, 1 when any fails, 2 on bad input (a scene that does "
      "not load).");
  return {sub, [o]() { return test(*o); }};
}

}  // namespace formsim::app
