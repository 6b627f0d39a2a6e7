// Shared by the tests that run the formsim executable or write files: a
// temporary folder, shell quoting, and running the CLI with its output captured.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace formsim::test {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir, removed with everything in it.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag = "test") {
    static int n = 0;
    std::string name = "formsim-";
    name.append(tag).append("-").append(std::to_string(::getpid())).append("-");
    name.append(std::to_string(n++));
    path = fs::temp_directory_path() / name;
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (path / name).string(); }
  const fs::path& dir() const { return path; }
  // File names in the folder (or in its subfolder `sub`), sorted.
  std::vector<std::string> entries(const fs::path& sub = {}) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path / sub))
      out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Single-quoted for sh.
inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  q += "'";
  return q;
}

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

// Runs `formsim ARGS` (ARGS already shell-quoted), optionally with `env`
// assignments before it, capturing stdout and stderr; no standard input.
inline Result run_formsim(const std::string& args, const std::string& env = "") {
  TempDir dir("run");
  const fs::path out = dir.path / "stdout", err = dir.path / "stderr";
  std::string cmd = env;
  cmd.append(" ").append(quote(FORMSIM_BINARY)).append(" ").append(args);
  cmd.append(" >").append(quote(out.string())).append(" 2>").append(quote(err.string()));
  cmd.append(" </dev/null");
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace formsim::test
