#include "formsim/sim/trace_recorder.hpp"

#include <charconv>

namespace formsim {

void append_double(std::string& out, double value) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, res.ptr);
}

std::string format_double(double value) {
  std::string s;
  append_double(s, value);
  return s;
}

TraceRecorder::TraceRecorder(const Simulation& sim) {
  csv_ = "t,id,x,y,theta,v,omega\n";
  append(sim, sim.frame());
}

void TraceRecorder::after_step(const Simulation& sim, const Frame& frame) { append(sim, frame); }

void TraceRecorder::append(const Simulation& sim, const Frame& frame) {
  // Frame::agents lists every formation's agents, formation by formation.
  std::size_t i = 0;
  for (const FormationEntry& e : sim.scene().formations)
    for (const AgentSpec& spec : e.agents) {
      const AgentFrame& a = frame.agents[i++];
      append_double(csv_, frame.time);
      csv_ += ',';
      csv_ += spec.id;
      for (double value : {a.p.x(), a.p.y(), a.theta, a.v, a.w}) {
        csv_ += ',';
        append_double(csv_, value);
      }
      csv_ += '\n';
    }
}

}  // namespace formsim
