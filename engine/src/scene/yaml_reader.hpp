// Internal: a strict reader over a yaml-cpp tree. Every value is read through
// a Val (node + key path + 1-based line); maps are read through MapReader,
// which tracks the keys consumed (Flatland style) so that finish() can report
// the first key nobody read. Every problem throws SceneError.
#pragma once

#include "formsim/scene/scene_io.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace formsim::detail {

struct Val {
  YAML::Node node;
  std::string path;
  int line = 0;  // 1-based; 0 when unknown
};

// 1-based line of a node; 0 for nodes without a mark (made in code).
int line_of(const YAML::Node& node);
// "a mapping", "a list", "nothing (null)", "\"text\"".
std::string describe(const YAML::Node& node);

class YamlReader {
 public:
  // Errors at a path in `overridden` (set from the command line) name the file
  // "--set" and line 0 instead of the scene file.
  YamlReader(std::string file, SourceLines& lines, std::set<std::string> overridden)
      : file_(std::move(file)), lines_(lines), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail(const std::string& path, int line, const std::string& message) const;
  [[noreturn]] void fail(const Val& v, const std::string& message) const {
    fail(v.path, v.line, message);
  }
  void record(const Val& v) { lines_[v.path] = v.line; }
  // The first path set from the command line at or under `prefix`, or "".
  std::string overridden_under(const std::string& prefix) const {
    for (const std::string& p : overridden_)
      if (p == prefix || p.rfind(prefix + ".", 0) == 0) return p;
    return "";
  }

  double number(const Val& v);
  long long integer(const Val& v);
  std::uint64_t unsigned_integer(const Val& v);
  int int32(const Val& v);
  bool boolean(const Val& v);
  std::string string(const Val& v);
  // One of E's names (scene/vocabulary.hpp).
  template <Vocabulary E>
  E name(const Val& v) {
    const std::string s = string(v);
    if (const std::optional<E> e = from_string<E>(s)) return *e;
    fail(v, "unknown value '" + s + "' (expected one of: " + vocabulary_names<E>() + ")");
  }
  std::vector<Val> list(const Val& v, const std::string& what);
  // A list of exactly n numbers; `shape` describes it, e.g. "[x, y, theta_deg]".
  std::vector<double> numbers(const Val& v, std::size_t n, const std::string& shape);
  Vec2 vec2(const Val& v, const std::string& shape = "[x, y]");

 private:
  void scalar_or_fail(const Val& v, const std::string& wanted) const;
  std::string file_;
  SourceLines& lines_;
  std::set<std::string> overridden_;
};

class MapReader {
 public:
  // Fails unless v is a mapping with plain-scalar, distinct keys.
  MapReader(YamlReader& reader, const Val& v);
  bool has(const std::string& key) const;
  // Every key, in document order: for maps whose keys are names, not a schema.
  std::vector<std::string> keys() const;
  std::optional<Val> optional(const std::string& key);
  Val required(const std::string& key);
  // Reports the first key (in document order) that was never read.
  void finish() const;
  const Val& self() const { return self_; }
  std::string child(const std::string& key) const {
    return self_.path.empty() ? key : self_.path + "." + key;
  }

 private:
  struct Entry {
    std::string key;
    YAML::Node value;
    int line;
    bool used = false;
  };
  YamlReader& reader_;
  Val self_;
  std::vector<Entry> entries_;
  mutable std::vector<std::string> asked_;  // every key looked for: finish()'s suggestions
};

}  // namespace formsim::detail
