// Loading, validating and saving version-1 scene files (docs/design.md §5).
// Every problem is reported as one line: FILE:LINE: key.path: what is wrong.
#pragma once

#include "formsim/scene/scene.hpp"

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace formsim {

// A bad scene. what() is the full one-line message.
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, int line, std::string key_path, std::string message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based; 0 when unknown
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string key_path_;
  std::string message_;
};

// Where each key path was found in the source text (1-based lines), so that
// semantic checks made after parsing can still name a line.
using SourceLines = std::map<std::string, int>;

struct LoadedScene {
  Scene scene;
  SourceLines lines;
};

// Parses and validates. `overrides` are "a.b.c=value" assignments to scalar
// keys (the CLI's --set), applied to the YAML tree before it is read, so they
// get the same type checks as the file. Throws SceneError.
LoadedScene load_scene_file(const std::string& path,
                            const std::vector<std::string>& overrides = {});
LoadedScene load_scene_string(const std::string& text, const std::string& name = "<string>",
                              const std::vector<std::string>& overrides = {});

// Every scalar key a scene accepts (and --set can set), as key paths with
// lists written `[]`: "time.dt", "agents[].role", "formations[].leader.speed".
std::vector<std::string> scene_scalar_keys();

// Semantic validation of a model (used by the loader and by the editor before
// accepting an edit). Throws SceneError naming `file` and the line from `lines`.
void validate_scene(const Scene& scene, const std::string& file = "<scene>",
                    const SourceLines& lines = {});

// What a valid scene may still get wrong, one line each (key path first):
// a follower none of whose references is the leader, whose error adds to
// theirs down the chain.
std::vector<std::string> scene_warnings(const Scene& scene);

// "leader", "sbc", "ssc" -> Role; nullopt for anything else.
std::optional<Role> role_from_string(std::string_view name);

// Version-1 YAML text; save(load(save(s))) == save(s) byte for byte.
std::string save_scene_string(const Scene& scene);
// Writes atomically: a temporary file in the same folder, then a rename.
void save_scene_file(const Scene& scene, const std::string& path);

}  // namespace formsim
