#include "formsim/sim/expectations.hpp"

#include "formsim/sim/trace_recorder.hpp"

namespace formsim {

namespace {
std::string number(double v) { return format_double(v); }
std::string boolean(bool b) { return b ? "true" : "false"; }
}  // namespace

std::vector<std::string> unmet_expectations(const Expect& e, const Metrics& m) {
  std::vector<std::string> out;
  if (e.contacts && m.contacts != *e.contacts)
    out.push_back("contacts " + std::to_string(m.contacts) + ", expected " +
                  std::to_string(*e.contacts));
  if (e.reached_goal && m.reached_goal != *e.reached_goal)
    out.push_back("reached_goal " + boolean(m.reached_goal) + ", expected " +
                  boolean(*e.reached_goal) + " (outcome " + m.outcome + ")");
  if (e.outcome && m.outcome != *e.outcome)
    out.push_back("outcome " + m.outcome + ", expected " + *e.outcome);
  if (e.max_formation_error_rms && !(m.formation_error_rms <= *e.max_formation_error_rms))
    out.push_back("formation_error_rms " + number(m.formation_error_rms) + ", expected at most " +
                  number(*e.max_formation_error_rms));
  if (e.max_time_to_goal) {
    if (!m.time_to_goal)
      out.push_back("the goal was not reached, expected within " + number(*e.max_time_to_goal) +
                    " s");
    else if (!(*m.time_to_goal <= *e.max_time_to_goal))
      out.push_back("time_to_goal " + number(*m.time_to_goal) + " s, expected at most " +
                    number(*e.max_time_to_goal) + " s");
  }
  if (e.min_clearance && !(m.min_clearance >= *e.min_clearance))
    out.push_back("min_clearance " + number(m.min_clearance) + ", expected at least " +
                  number(*e.min_clearance));
  return out;
}

}  // namespace formsim
