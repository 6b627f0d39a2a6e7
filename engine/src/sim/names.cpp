#include "formsim/sim/contact_event.hpp"
#include "formsim/sim/frame.hpp"

namespace formsim {

const char* to_string(TableStep step) {
  switch (step) {
    case TableStep::Detect:
      return "Step 1: detecting obstacle";
    case TableStep::LookForFreeRegion:
      return "Step 2: looking for free region";
    case TableStep::Avoid:
      return "Step 3: avoiding obstacle";
    case TableStep::GoToDestination:
      return "Step 4: going to the destination";
    case TableStep::Arrived:
      return "arrived";
  }
  return "?";
}

const char* to_string(ContactEvent::Other kind) {
  switch (kind) {
    case ContactEvent::Other::Agent:
      return "agent";
    case ContactEvent::Other::Obstacle:
      return "obstacle";
    case ContactEvent::Other::Wall:
      return "wall";
  }
  return "?";
}

}  // namespace formsim
