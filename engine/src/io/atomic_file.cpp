#include "formsim/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace formsim {

namespace fs = std::filesystem;

namespace {
std::string errno_text() { return std::strerror(errno); }

// Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
OutputError write_error(const std::string& target, const std::string& why) {
  std::string msg = "cannot write ";
  msg.append(target).append(": ").append(why);
  return OutputError(msg);
}
}  // namespace

std::string temp_path_for(const std::string& target) {
  static std::atomic<int> counter{0};
  const fs::path p(target);
  std::string name = ".";
  name.append(p.stem().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(counter++)).append(p.extension().string());
  return (p.parent_path() / name).string();
}

void write_file_atomic(const std::string& target, const std::string& content) {
  const std::string temp = temp_path_for(target);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw write_error(target, errno_text());
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = errno_text();
      ::close(fd);
      discard_temp_file(temp);
      throw write_error(target, why);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const std::string why = errno_text();
    ::close(fd);
    discard_temp_file(temp);
    throw write_error(target, why);
  }
  if (::close(fd) != 0) {
    const std::string why = errno_text();
    discard_temp_file(temp);
    throw write_error(target, why);
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string why = errno_text();
    discard_temp_file(temp);
    throw write_error(target, why);
  }
}

void commit_temp_file(const std::string& temp, const std::string& target) {
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const std::string why = errno_text();
    throw write_error(target, why);
  }
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const std::string why = synced ? std::string() : errno_text();
  ::close(fd);
  if (!synced) {
    discard_temp_file(temp);
    throw write_error(target, why);
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string why2 = errno_text();
    discard_temp_file(temp);
    throw write_error(target, why2);
  }
}

void discard_temp_file(const std::string& temp) noexcept { ::unlink(temp.c_str()); }

}  // namespace formsim
