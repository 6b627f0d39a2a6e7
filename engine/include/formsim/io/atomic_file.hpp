// Outputs are written atomically: to a temporary file in the target's folder,
// renamed over the target only when complete. Nothing truncated is ever left
// at the target path.
#pragma once

#include <stdexcept>
#include <string>

namespace formsim {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A temporary path beside `target` ("DIR/.NAME.tmp-PID-N.EXT": same folder so the
// rename is atomic, same extension so writers that pick a format by it work).
std::string temp_path_for(const std::string& target);

// Writes `content` to `target` atomically. Throws OutputError with a clear
// message (path and reason) on any failure, leaving the target untouched.
void write_file_atomic(const std::string& target, const std::string& content);

// Renames a finished temporary file over the target; fsyncs first. Throws
// OutputError and removes the temporary file on failure.
void commit_temp_file(const std::string& temp, const std::string& target);

// Removes a temporary file, ignoring errors (for abandoned outputs).
void discard_temp_file(const std::string& temp) noexcept;

}  // namespace formsim
