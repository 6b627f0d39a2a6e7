// Shared by the tests that run the formsim executable or write files: a
// temporary folder, shell quoting, and running the CLI with its output
// captured, through the shell or as a child process of its own (no shell).
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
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

// Sets an environment variable for the scope, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_.c_str(), old_->c_str(), 1);
    else
      ::unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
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

#ifdef FORMSIM_BINARY  // the UI and CLI suite: running the formsim binary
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

// A formsim child process, stdout and stderr to files in `dir`.
class Child {
 public:
  Child(const fs::path& dir, std::vector<std::string> args)
      : out_(dir / ".stdout"), err_(dir / ".stderr") {
    std::string bin = FORMSIM_BINARY;
    std::vector<char*> argv{bin.data()};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ == 0) {
      const int in = ::open("/dev/null", O_RDONLY);
      const int o = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || o < 0 || e < 0) ::_exit(127);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  // Exit code, or -signal when killed by one.
  int wait() {
    int status = 0;
    if (::waitpid(pid_, &status, 0) != pid_) return -1000;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    err_text_ = slurp(err_);
    out_text_ = slurp(out_);
    std::error_code ec;
    fs::remove(out_, ec);
    fs::remove(err_, ec);
    return code_;
  }
  const std::string& err() const { return err_text_; }
  const std::string& out() const { return out_text_; }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  int code_ = -1;
  std::string err_text_, out_text_;
};
#endif  // FORMSIM_BINARY

}  // namespace formsim::test
