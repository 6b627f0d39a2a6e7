// Checks on command-line values shared by the subcommands (commands.hpp).
#include "commands.hpp"

#include <cctype>

#include "formsim/io/atomic_file.hpp"
#include "formsim/planning/planner_registry.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>

namespace formsim::app {

VideoSize parse_video_size(const std::string& text) {
  static const std::regex re(R"((\d{1,5})[xX](\d{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    throw BadInput{"--size: expected WxH such as 1280x720, got '" + text + "'"};
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 64 || h < 64 || w > 7680 || h > 4320)
    throw BadInput{"--size: " + text + " is out of range (64x64 to 7680x4320)"};
  return {w, h};
}

void check_extension(const std::string& option, const std::string& path, const std::string& ext) {
  if (path.empty()) return;
  std::string tail = path.size() >= ext.size() ? path.substr(path.size() - ext.size()) : "";
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (tail != ext)
    throw BadInput{option + ": " + path + ": formsim writes " + ext.substr(1) +
                   " files only; name it *" + ext};
}

void add_set_and_quiet(CLI::App& sub, std::vector<std::string>& sets, bool& quiet) {
  sub.add_option("--set", sets,
                 "Override a scalar scene key, e.g. formation.epsilon=5 (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  sub.add_flag("-q,--quiet", quiet, "No progress output on stderr");
}

std::string parse_planner(const std::string& option, const std::string& name) {
  if (find_planner(name)) return name;
  throw BadInput{option + ": " + unknown_planner_message(name)};
}

void check_writable(const std::string& target) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(target, ec))
    throw OutputError("cannot write " + target + ": is a directory");
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec))
    throw OutputError("cannot write " + target + ": not a regular file");
  fs::path dir = fs::path(target).parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec))
    throw OutputError("cannot write " + target + ": " + dir.string() + " is not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError("cannot write " + target + ": " + std::strerror(errno));
}

}  // namespace formsim::app
