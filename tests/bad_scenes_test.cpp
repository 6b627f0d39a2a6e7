// Every broken scene in tests/bad-scenes/ through the real binary:
// `formsim check` and `formsim run` exit 2 with at most a few lines on
// stderr, the first `FILE:LINE: key.path: message` (the key path left out
// for syntax errors), and nothing on stdout. Each file's first line,
// `# expect: LINE key.path`, says which line and key path the first output
// line must name (scene_io_test.cpp checks the same through the library).
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using formsim::test::slurp;

struct Outcome {
  int code = -1;  // exit code; -1 when killed by a signal
  std::string out, err;
  double seconds = 0;
};

// A scratch folder for one test.
struct ScratchDir : formsim::test::TempDir {
  ScratchDir() : TempDir("bad-scenes") {}
  const fs::path& path() const { return dir(); }
};

// Runs FORMSIM_BINARY with `args` (no shell), stdin from /dev/null.
Outcome run_formsim(const std::vector<std::string>& args) {
  ScratchDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  formsim::test::Child child(dir.path(), args);
  Outcome r;
  const int code = child.wait();
  r.code = code >= 0 ? code : -1;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.out = child.out();
  r.err = child.err();
  return r;
}

std::vector<std::string> bad_scenes() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(FORMSIM_TEST_DIR) / "bad-scenes"))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string regex_escape(const std::string& s) {
  return std::regex_replace(s, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// FILE:LINE: key.path: message, or FILE:LINE: message.
void expect_error_format(const Outcome& r, const std::string& file) {
  const std::string key =
      R"([A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])*(\.[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])*)*)";
  std::string pattern = "^";
  pattern.append(regex_escape(file)).append(":[0-9]+: (").append(key).append(": )?[^ ].*$");
  const std::regex first(pattern);
  const auto lines = lines_of(r.err);
  ASSERT_FALSE(lines.empty()) << "no message on stderr";
  EXPECT_TRUE(std::regex_match(lines[0], first)) << lines[0];
  EXPECT_LE(lines.size(), 3u) << r.err;
  EXPECT_EQ(r.out, "");
}

struct Case {
  std::string file;
  std::string command;  // check or run
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::string s = info.param.command + "_" + fs::path(info.param.file).stem().string();
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const std::string& f : bad_scenes())
    for (const char* cmd : {"check", "run"}) out.push_back({f, cmd});
  return out;
}

}  // namespace

// All of them are found: a broken glob would leave the parameterised test
// below with nothing to run. (A new bad scene raises the count.)
TEST(BadScenes, AllOfThemAreFound) { EXPECT_EQ(bad_scenes().size(), 107u); }

class BadScene : public testing::TestWithParam<Case> {};

TEST_P(BadScene, ExitsTwoWithOneFileLineKeyMessage) {
  const Case& c = GetParam();
  std::vector<std::string> args = {c.command, c.file};
  if (c.command == "run") args.push_back("--quiet");
  const Outcome r = run_formsim(args);
  EXPECT_EQ(r.code, 2) << r.err;
  expect_error_format(r, c.file);

  // The line and key path promised by the file's `# expect:` header.
  std::ifstream in(c.file, std::ios::binary);
  std::string header;
  std::getline(in, header);
  std::istringstream hdr(header);
  std::string hash, tag, want_path;
  int want_line = -1;
  hdr >> hash >> tag >> want_line >> want_path;
  ASSERT_EQ(hash + " " + tag, "# expect:") << c.file;
  std::string prefix = c.file + ":" + std::to_string(want_line) + ": ";
  if (want_path != "-") prefix.append(want_path).append(": ");
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Files, BadScene, testing::ValuesIn(cases()), case_name);

// A 10 MB scene (a valid scene padded with 200k obstacles) is generated here
// rather than committed. Parsing it would take yaml-cpp ~15 s and over 1 GB;
// the loader refuses files over 4 MiB before parsing, fast, with exit 2.
TEST(BadScenes, TenMegabyteSceneFailsFast) {
  ScratchDir dir;
  const fs::path big = dir.path() / "huge.yaml";
  {
    std::ofstream out(big, std::ios::binary);
    out << "version: 1\nname: huge\ntime: {dt: 0.01, duration: 10}\n"
           "bounds: [0, 0, 100000, 100000]\nformation: {spacing: 20}\nagents:\n"
           "  - {id: A1, role: leader, pose: [30, 50, 0]}\n"
           "leader: {goal: [90, 50]}\nobstacles:\n";
    std::size_t written = 0;
    for (int i = 0; written < 10u * 1024 * 1024; ++i) {
      std::string line = "  - circle: {center: [";
      line.append(std::to_string(200 + (i % 2000) * 40)).append(", ");
      line.append(std::to_string(200 + (i / 2000) * 40)).append("], radius: 1}\n");
      out << line;
      written += line.size();
    }
  }
  ASSERT_GE(fs::file_size(big), 10u * 1024 * 1024);
  for (const char* cmd : {"check", "run"}) {
    std::vector<std::string> args = {cmd, big.string()};
    if (std::string(cmd) == "run") args.push_back("--quiet");
    const Outcome r = run_formsim(args);
    SCOPED_TRACE(cmd);
    EXPECT_EQ(r.code, 2) << r.err;
    expect_error_format(r, big.string());
    EXPECT_NE(r.err.find("limited to 4 MiB"), std::string::npos) << r.err;
    EXPECT_LT(r.seconds, 5.0);  // ASan builds included; about 0.05 s in Release
  }
}

// An endless "file" is not read to the end.
TEST(BadScenes, EndlessInputIsCutOffAtTheLimit) {
  const Outcome r = run_formsim({"check", "/dev/zero"});
  EXPECT_EQ(r.code, 2) << r.err;
  expect_error_format(r, "/dev/zero");
  EXPECT_NE(r.err.find("more than"), std::string::npos) << r.err;
}
