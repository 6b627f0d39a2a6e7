#include "formsim/scene/scene_io.hpp"

namespace formsim {

namespace {
// "FILE:LINE: key.path: message"; the key path part is left out when there is
// none (syntax errors, unreadable or empty files): "FILE:LINE: message".
// Newlines in the message are flattened so what() is always one line.
// Control characters in the key path (a key is any YAML scalar, e.g. one
// with a stray carriage return) are escaped, so they are visible and the
// line stays one line (found by fuzz/scene_fuzz.cpp).
std::string format(const std::string& file, int line, const std::string& key_path,
                   const std::string& message) {
  std::string out = file + ":" + std::to_string(line) + ": ";
  if (!key_path.empty()) {
    static const char* hex = "0123456789abcdef";
    for (char c : key_path) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '\n')
        out += "\\n";
      else if (c == '\r')
        out += "\\r";
      else if (c == '\t')
        out += "\\t";
      else if (u < 0x20 || u == 0x7f)
        out.append("\\x").append(1, hex[u >> 4]).append(1, hex[u & 15]);
      else
        out += c;
    }
    out += ": ";
  }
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
