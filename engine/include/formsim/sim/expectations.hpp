// A scene's expect: block held against a run's metrics: what `formsim test`
// and the project's scene tests assert (docs/guide.md, "Testing your scenes").
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/metrics.hpp"

#include <string>
#include <vector>

namespace formsim {

// One line per unmet expectation ("contacts 2, expected 0"); empty when
// every key of `expect` holds.
std::vector<std::string> unmet_expectations(const Expect& expect, const Metrics& metrics);

}  // namespace formsim
