// The formsim subcommands. Each add_*_command registers its options on the
// app and returns the function that runs it once parsing succeeded.
#pragma once

#include "formsim/scene/scene_io.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include "formsim/ui/exit_codes.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace formsim::app {

using formsim::kExitBadInput;
using formsim::kExitContacts;
using formsim::kExitFailure;
using formsim::kExitGoalMissed;
using formsim::kExitOk;

struct Command {
  CLI::App* app = nullptr;   // the subcommand
  std::function<int()> run;  // called when it was given
};

Command add_run_command(CLI::App& app);
Command add_check_command(CLI::App& app);
Command add_edit_command(CLI::App& app);
Command add_generate_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_sweep_command(CLI::App& app);
Command add_test_command(CLI::App& app);

// A scene argument: an existing path, or the stem of a shipped scene
// ("paper" -> scenes/paper.yaml). Unknown names are returned unchanged so
// that the loader reports them.
std::string resolve_scene_path(const std::string& arg);

// Why a scene argument names nothing: neither a file nor a shipped scene
// (one line, with the nearest shipped name and the list); "" when it does,
// or when it looks like a path, for the loader to report.
std::string no_such_scene(const std::string& arg);

// Loads the scene argument (a path or a shipped scene's name) with --set
// overrides; on a SceneError prints its one line and returns nothing, for
// the caller to exit with kExitBadInput.
std::optional<LoadedScene> load_scene_arg(const std::string& arg,
                                          const std::vector<std::string>& overrides);

// Bad input on the command line: one line, exit 2.
struct BadInput {
  std::string message;
};

// --size WxH, 64x64 to 7680x4320. Throws BadInput.
struct VideoSize {
  int width = 0, height = 0;
};
VideoSize parse_video_size(const std::string& text);

// The options run and compare share: --set KEY=VALUE (repeatable) and -q.
void add_set_and_quiet(CLI::App& sub, std::vector<std::string>& sets, bool& quiet);

// An output the writer can produce: `path` (when given) ends in `ext`
// (".mp4", ".png"), in any case. Throws BadInput.
void check_extension(const std::string& option, const std::string& path, const std::string& ext);

// A registered planner named by --planner or --planners (`option`), as
// given. Throws BadInput.
std::string parse_planner(const std::string& option, const std::string& name);

// Fails early, before a long run, when an output cannot be written: a
// folder, a device node or FIFO (the rename of the finished temporary file
// would replace it), a missing or read-only folder. Throws OutputError.
void check_writable(const std::string& target);

// Writes every output even if one fails, and keeps the first failure's
// message (an unwritable plot must not cost the user the video).
class OutputWrites {
 public:
  template <class Write>
  void attempt(Write&& write) {
    try {
      write();
    } catch (const std::exception& e) {
      if (!failure_) failure_ = e.what();
    }
  }
  const std::optional<std::string>& failure() const { return failure_; }

 private:
  std::optional<std::string> failure_;
};

// "formsim: " + message on stderr.
void print_error(const std::string& message);

}  // namespace formsim::app
