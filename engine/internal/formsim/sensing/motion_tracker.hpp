// What the leader knows of the things that move: moving obstacles
// and, with several formations, the other formations' agents. Each one its
// rays hit is a track: its shape, the pose it was last seen at, and a
// velocity estimated from its successive sightings (a finite difference over
// the scans between them). After every scan each track is presented to the
// planner as a shape of its own: the body swept over the stretch of time in
// which the formation could meet it, from `window` seconds before the
// leader could reach it to `window` seconds after. So the planner, which only
// tests its free region against shapes, keeps out of where a moving thing
// will be when the formation gets there, not of where it is now (a sweep
// from "now" sent the formation the way a crossing obstacle moves, and the
// obstacle caught it up). Tracks not seen for `forget_after` seconds are
// dropped.
#pragma once

#include "formsim/scene/scene.hpp"

#include <box2d/b2_circle_shape.h>
#include <box2d/b2_math.h>
#include <box2d/b2_polygon_shape.h>

#include <algorithm>
#include <vector>

class b2Body;
class b2Fixture;

namespace formsim {

struct MotionParams {
  double window = 0;        // s either side of the leader's arrival
  double forget_after = 0;  // s unseen before a track is dropped
  double max_growth = 0;    // most an estimate's uncertainty widens a sweep, units
};
// What the leader uses (motion_tracker.cpp says why).
MotionParams default_motion_params();

class MotionTracker {
 public:
  explicit MotionTracker(MotionParams params = default_motion_params()) : params_(params) {}

  // A ray of the current scan hit body `key` (its shape in the body's frame,
  // the body at pose xf) at `point`.
  void observe(int key, const b2Shape& shape, const b2Transform& xf, const Vec2& point);
  // After the scan at `time`, the leader at `leader` cruising at
  // `leader_speed`: updates the velocity estimates, drops stale tracks and
  // rebuilds each track's swept fixtures on `body` (world coordinates,
  // sensors). `points` gets sample points of the sweeps, for the eq. (7)
  // test, which looks at points rather than shapes.
  void update(double time, const Vec2& leader, double leader_speed, b2Body& body,
              std::vector<Vec2>& points);
  // The points sensor model's estimate of body `key` at `time` (point_tracker.hpp):
  // a disk of `radius` at `position` moving at `velocity`, with the standard
  // deviations of both, and the returns it was estimated from.
  void estimate(int key, double radius, const Vec2& position, const Vec2& velocity,
                double sigma_pos, double sigma_vel, double time, const std::vector<Vec2>& hits);
  void forget(int key, b2Body& body);
  // Drops tracks unseen for forget_after and rebuilds every other one's sweep
  // (update() ends with it).
  void publish(double time, const Vec2& leader, double leader_speed, b2Body& body,
               std::vector<Vec2>& points);

  struct Track {
    int key = 0;
    bool circle = true;
    b2CircleShape disk;                           // in the body's frame
    b2PolygonShape polygon;                       // in the body's frame
    b2Transform seen{b2Vec2(0, 0), b2Rot(0)};     // pose at the last finished scan that saw it
    b2Transform pending{b2Vec2(0, 0), b2Rot(0)};  // pose seen by the scan in progress
    double seen_time = 0;
    bool moving_known = false;  // seen on two scans: the velocity is an estimate
    Vec2 velocity{0, 0};
    std::vector<Vec2> hits;  // world points of the last sighting
    bool seen_this_scan = false;
    std::vector<b2Fixture*> fixtures;  // the sweep, in the memory's world
    std::vector<Vec2> outline;         // the sweep's outline, for drawing
    bool estimated = false;            // from estimate(): the disk grows with the uncertainty
    double sigma_pos = 0, sigma_vel = 0;
    // The radius about its centre (the disk's, or the polygon's centroid)
    // that holds it.
    double enclosing_radius() const {
      if (circle) return disk.m_radius;
      double r = 0;
      for (int i = 0; i < polygon.m_count; ++i)
        r = std::max(r, static_cast<double>((polygon.m_vertices[i] - polygon.m_centroid).Length()));
      return r;
    }
  };
  const std::vector<Track>& tracks() const { return tracks_; }
  const MotionParams& params() const { return params_; }

 private:
  void rebuild(Track& t, double time, const Vec2& leader, double leader_speed, b2Body& body,
               std::vector<Vec2>& points);
  MotionParams params_;
  std::vector<Track> tracks_;
};

}  // namespace formsim
