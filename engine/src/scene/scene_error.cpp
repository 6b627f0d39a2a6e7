#include "formsim/scene/scene_io.hpp"

namespace formsim {

namespace {
// "FILE:LINE: key.path: message"; the key path part is left out when there is
// none (syntax errors, unreadable or empty files): "FILE:LINE: message".
// Newlines in the message are flattened so what() is always one line.
std::string format(const std::string& file, int line, const std::string& key_path,
                   const std::string& message) {
  std::string out = file + ":" + std::to_string(line) + ": ";
  if (!key_path.empty()) out += key_path + ": ";
  for (char c : message) out += (c == '\n' || c == '\r') ? ' ' : c;
  return out;
}
}  // namespace

SceneError::SceneError(std::string file, int line, std::string key_path, std::string message)
    : std::runtime_error(format(file, line, key_path, message)),
      file_(std::move(file)),
      line_(line),
      key_path_(std::move(key_path)),
      message_(std::move(message)) {}

}  // namespace formsim
