// The trace CSV: one row per step per agent, "t,id,x,y,theta,v,omega".
// Numbers are printed in their shortest round-trip form, so two runs of the
// same scene and seed give byte-identical traces exactly when their states
// are bit-identical.
#pragma once

#include "formsim/sim/simulation.hpp"

#include <string>

namespace formsim {

class TraceRecorder : public StepObserver {
 public:
  // Records the initial state (t = 0) at once, then every step.
  explicit TraceRecorder(const Simulation& sim);
  void after_step(const Simulation& sim, const Frame& frame) override;
  const std::string& csv() const { return csv_; }

 private:
  void append(const Simulation& sim, const Frame& frame);
  std::string csv_;
};

// Shortest decimal text that reads back to the same double.
std::string format_double(double value);
void append_double(std::string& out, double value);

}  // namespace formsim
