#include "formsim/io/number_text.hpp"

#include <charconv>

namespace formsim {

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace formsim
