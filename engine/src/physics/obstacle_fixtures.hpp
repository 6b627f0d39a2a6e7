// Internal: building obstacle fixtures, shared by the static body and the
// moving obstacles' kinematic bodies.
#pragma once

#include "formsim/physics/world.hpp"

class b2Body;
class b2Shape;

namespace formsim {

// A fixture tagged (kind, index), frictionless and without restitution.
void add_fixture(b2Body* body, const b2Shape& shape, FixtureTag::Kind kind, int index);
// The obstacle's shape as a fixture of `body`, in the body's frame.
void add_obstacle(b2Body* body, const Obstacle& o, int index);

}  // namespace formsim
