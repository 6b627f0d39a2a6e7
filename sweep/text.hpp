// Text helpers the sweep's files share (spec.cpp, results.cpp, epsilon.cpp).
// Internal to formsim_sweep.
#pragma once

#include <string>

namespace formsim::sweep::text {

inline std::string err(const std::string& a, const std::string& b) {
  std::string m = a;
  m += b;
  return m;
}

}  // namespace formsim::sweep::text
