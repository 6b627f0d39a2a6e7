// Text helpers the sweep's files share (sweep_spec.cpp, sweep_results.cpp,
// sweep_summary.cpp). Internal to formsim_ui.
#pragma once

#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

namespace formsim::ui::sweep_text {

inline std::optional<double> to_number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

inline std::string err(const std::string& a, const std::string& b) {
  std::string m = a;
  m += b;
  return m;
}

}  // namespace formsim::ui::sweep_text
