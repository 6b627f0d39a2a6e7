// Moving things as the points sensor model sees them: clusters of returns
// that appeared where the leader had seen free space, associated scan to
// scan with the nearest prediction and tracked with a constant-velocity
// Kalman filter (state x, y, vx, vy). Each track is handed to the memory's
// MotionTracker as a disk with its estimated velocity and the standard
// deviations of both, which widen the sweep the planner keeps out of.
#pragma once

#include "formsim/scene/scene.hpp"

#include <Eigen/Core>

#include <vector>

namespace formsim {

class ObstacleMemory;

// Consecutive returns of one scan that lie close together.
struct Cluster {
  Vec2 centre{0, 0};  // the estimated centre of what was hit
  double radius = 0;  // its estimated radius
  std::vector<Vec2> pts;
  int fresh = 0;  // returns where the sensor had seen free space a moment before
};

struct TrackerParams {
  double accel_sigma = 3.0;    // units/s^2: how fast a tracked thing may change its velocity
  double speed_sigma0 = 4.0;   // units/s: a new track's velocity uncertainty
  double gate = 3.0;           // units beyond both radii and 3 sigma: the association gate
  double max_radius = 10.0;    // units: no tracked thing is larger (half PointMap's max_mover)
  double forget_after = 2.0;   // s without a matching cluster
  double settle_speed = 0.4;   // units/s: a track slower than this (with confidence, or on
                               // average since it was first seen, or over the last
  double settle_window = 3.0;  // ...this many seconds)...
  int settle_updates = 20;     // ...after this many updates is something static
  double fresh_after = 0.3;    // s: free-space evidence this long after a track began...
  int confirm_scans = 1;       // ...in this many of its scans...
  double confirm_share = 0;    // ...and this share of its updates confirms it
  double range_sigma = 0;      // units: the sensor's range noise, which each centre carries
};

class PointTracker {
 public:
  explicit PointTracker(TrackerParams params = {}) : params_(params) {}

  // Moves every track's prediction to `time`.
  void predict(double time);
  // The index of the track whose prediction `c` falls in, or -1.
  int match(const Cluster& c) const;
  // Associates the clusters with the tracks (new tracks for the rest) and
  // updates them. Tracks found static are removed and their last returns
  // appended to `settled`.
  void update(double time, const std::vector<Cluster>& movers, std::vector<Vec2>& settled);
  // Hands every live track to the memory's tracker, forgets the dropped ones
  // and publishes the sweeps.
  void publish(ObstacleMemory& memory, double time, const Vec2& leader, double leader_speed);

  struct Track {
    int key = 0;
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
    double radius = 0;
    double sigma_meas = 0.5;
    double time = 0;  // of x
    double last_seen = 0;
    int updates = 0;
    Vec2 first{0, 0};  // where it was first seen
    double born = 0;   // when
    // Where it has stayed, within settle_speed * settle_window, since when.
    Vec2 anchor{0, 0};
    double anchor_time = 0;
    bool confirmed = false;  // its speed has been told from zero
    int fresh_scans = 0;     // later scans that saw it come where space was free
    std::vector<Vec2> hits;
  };
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  TrackerParams params_;
  std::vector<Track> tracks_;
  std::vector<char> used_;  // update()'s per-track flags, kept to spare the allocation
  std::vector<int> dropped_;
  int next_key_ = 0;
};

}  // namespace formsim
