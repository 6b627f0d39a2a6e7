// Box2D as the reference for the planner's own geometry tests: the distance
// b2Distance gives between two shapes placed in world coordinates.
#pragma once

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

namespace formsim::test {

// With `radii`, the distance between the shapes with their skins (0 when
// they overlap); without, between their cores.
inline double box2d_distance(const b2Shape& a, const b2Shape& b, bool radii) {
  b2DistanceInput in;
  in.proxyA.Set(&a, 0);
  in.proxyB.Set(&b, 0);
  in.transformA = in.transformB = b2Transform(b2Vec2(0, 0), b2Rot(0));
  in.useRadii = radii;
  b2SimplexCache cache;
  cache.count = 0;
  b2DistanceOutput out;
  b2Distance(&out, &cache, &in);
  return out.distance;
}

}  // namespace formsim::test
