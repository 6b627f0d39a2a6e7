// How far a run has come toward its goals, for progress lines: a run that
// ends at its goal ends well before `duration`, so the fraction of the
// duration alone would stop short.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"

namespace formsim {

// The fraction, 0 to 1, of the straight-line way from the leaders' start
// poses to their goals covered so far, averaged over the formations; a
// leader at its goal (within goal_tolerance) counts 1, one farther away than
// it started counts 0.
double goal_progress(const Scene& scene, const Frame& frame);

}  // namespace formsim
