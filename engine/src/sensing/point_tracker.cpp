#include "formsim/sensing/point_tracker.hpp"

#include "formsim/sensing/obstacle_memory.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace formsim {

namespace {

// The measurement's standard deviation: the centre of a cluster moves with
// the viewpoint by a fraction of the thing's size, and with its nearest
// return's range noise (3 sigma, as the map's margins).
double measurement_sigma(double radius, double range_sigma) {
  return 0.3 + 0.1 * radius + 3 * range_sigma;
}

}  // namespace

void PointTracker::predict(double time) {
  const double q = params_.accel_sigma * params_.accel_sigma;
  for (Track& t : tracks_) {
    const double dt = time - t.time;
    if (dt <= 0) continue;
    Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
    F(0, 2) = F(1, 3) = dt;
    // White acceleration noise: the constant-velocity model's process noise.
    Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
    const double a = dt * dt * dt * dt / 4, b = dt * dt * dt / 2, c = dt * dt;
    Q(0, 0) = Q(1, 1) = a * q;
    Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = b * q;
    Q(2, 2) = Q(3, 3) = c * q;
    t.x = F * t.x;
    t.P = F * t.P * F.transpose() + Q;
    t.time = time;
  }
}

int PointTracker::match(const Cluster& c) const {
  int best = -1;
  double best_d = 0;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    const double d = (c.centre - t.x.head<2>()).norm();
    const double spread = std::sqrt(0.5 * (t.P(0, 0) + t.P(1, 1)) + t.sigma_meas * t.sigma_meas);
    if (d > params_.gate + t.radius + c.radius + 3 * spread) continue;
    // Far larger than the thing tracked: a surface beside it, not that thing.
    if (c.radius > 2 * t.radius + params_.gate) continue;
    if (best < 0 || d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

void PointTracker::update(double time, const std::vector<Cluster>& movers,
                          std::vector<Vec2>& settled) {
  std::vector<char>& used = used_;
  used.assign(tracks_.size(), 0);
  for (const Cluster& c : movers) {
    int i = match(c);
    if (i >= 0 && used[static_cast<std::size_t>(i)]) {
      // Two clusters of one thing (a body seen in two pieces): the second
      // only widens the radius.
      Track& t = tracks_[static_cast<std::size_t>(i)];
      t.radius = std::min(std::max(t.radius, (c.centre - t.x.head<2>()).norm() + c.radius),
                          params_.max_radius);
      t.hits.insert(t.hits.end(), c.pts.begin(), c.pts.end());
      continue;
    }
    const double sm = measurement_sigma(c.radius, params_.range_sigma);
    if (i < 0) {
      Track t;
      t.key = next_key_++;
      t.x << c.centre.x(), c.centre.y(), 0, 0;
      const double v0 = params_.speed_sigma0 * params_.speed_sigma0;
      t.P = Eigen::Vector4d(sm * sm, sm * sm, v0, v0).asDiagonal();
      t.radius = c.radius;
      t.sigma_meas = sm;
      t.time = t.last_seen = t.born = time;
      t.first = t.anchor = c.centre;
      t.anchor_time = time;
      t.updates = 1;
      t.hits = c.pts;
      tracks_.push_back(std::move(t));
      used.push_back(1);
      continue;
    }
    used[static_cast<std::size_t>(i)] = 1;
    Track& t = tracks_[static_cast<std::size_t>(i)];
    if (c.fresh > 0 && time - t.born >= params_.fresh_after) ++t.fresh_scans;
    // Kalman update with a position measurement (H = [I 0], R = sm^2 I).
    const Eigen::Matrix2d S = t.P.topLeftCorner<2, 2>() + sm * sm * Eigen::Matrix2d::Identity();
    const Eigen::Matrix<double, 4, 2> K = t.P.leftCols<2>() * S.inverse();
    t.x += K * (c.centre - t.x.head<2>());
    t.P = (Eigen::Matrix4d::Identity() - K * Eigen::Matrix<double, 2, 4>::Identity()) * t.P;
    t.P = 0.5 * (t.P + t.P.transpose());
    // A body keeps its size: the largest of its recent sightings (each
    // corrected for the viewpoint, point_map.cpp), slowly let go so that a
    // surface once taken for part of it does not stay.
    t.radius = std::min(std::max(0.98 * t.radius, c.radius), params_.max_radius);
    t.sigma_meas = sm;
    t.last_seen = time;
    ++t.updates;
    t.hits = c.pts;
  }
  // Tracks lost for too long are dropped; those that have stood still long
  // enough, with confidence, are static after all: their returns go to the map.
  for (std::size_t i = 0; i < tracks_.size();) {
    Track& t = tracks_[i];
    const double speed = t.x.tail<2>().norm();
    const double speed_sigma = std::sqrt(0.5 * (t.P(2, 2) + t.P(3, 3)));
    const bool lost = time - t.last_seen > params_.forget_after;
    // The filter's velocity stays uncertain under measurement noise; what
    // has gone nowhere since it was first seen stands still all the same.
    const double age = time - t.born;
    const bool stayed = age > 0 && (t.x.head<2>() - t.first).norm() < params_.settle_speed * age;
    // And what moved, then stopped (a formation parked at its goal), stands
    // once it has stayed put for a while; a patrol turning back at its
    // lane's end is there for well under that.
    if ((t.x.head<2>() - t.anchor).norm() > params_.settle_speed * params_.settle_window) {
      t.anchor = t.x.head<2>();
      t.anchor_time = time;
    }
    const bool paused = time - t.anchor_time >= params_.settle_window;
    const bool still = t.updates >= params_.settle_updates &&
                       (stayed || paused || speed + 2 * speed_sigma < params_.settle_speed);
    // A moving thing keeps coming where space was free, in a good share of
    // its scans; a surface whose centre only seems to drift as the viewpoint
    // moves does not, and under noise one does so now and then.
    const bool keeps_coming = t.fresh_scans >= params_.confirm_scans &&
                              t.fresh_scans >= params_.confirm_share * t.updates;
    if (keeps_coming && speed - 2 * speed_sigma > params_.settle_speed) t.confirmed = true;
    if (lost || still) {
      if (still) settled.insert(settled.end(), t.hits.begin(), t.hits.end());
      dropped_.push_back(t.key);
      tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

void PointTracker::publish(ObstacleMemory& memory, double time, const Vec2& leader,
                           double leader_speed) {
  for (int key : dropped_) memory.tracker().forget(key, memory.tracker_body());
  dropped_.clear();
  for (const Track& t : tracks_) {
    const double sp = std::sqrt(0.5 * (t.P(0, 0) + t.P(1, 1)));
    const double sv = std::sqrt(0.5 * (t.P(2, 2) + t.P(3, 3)));
    // Until its speed is told from zero, a track is a disk where it stands:
    // noise alone must not sweep a static thing over the formation's way.
    if (t.confirmed)
      memory.tracker().estimate(t.key, t.radius, t.x.head<2>(), t.x.tail<2>(), sp, sv, time,
                                t.hits);
    else
      memory.tracker().estimate(t.key, t.radius, t.x.head<2>(), Vec2(0, 0), sp, 0, time, t.hits);
  }
  memory.publish_motion(time, leader, leader_speed);
}

}  // namespace formsim
