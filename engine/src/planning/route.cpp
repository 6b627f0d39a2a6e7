#include "formsim/planning/route.hpp"

#include "formsim/sensing/point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace formsim {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
// A cell's true clearance is within half its diagonal of its centre's.
constexpr double kHalfDiagonal = 0.7072;
// How much dearer a cell is at the hard half-width than in the open, and
// inside a penalty.
constexpr double kNarrowCost = 4.0;
constexpr double kPenaltyCost = 6.0;
constexpr double kTurnCost = 4.0;

// Squared distance to the nearest point of segment ab.
double segment_dist2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// Felzenszwalb and Huttenlocher's 1-D squared distance transform of f (n
// values, stride apart) in place; v, z are scratch of n and n + 1.
void dt_1d(float* f, int n, int stride, std::vector<float>& d, std::vector<int>& v,
           std::vector<float>& z) {
  d.resize(static_cast<std::size_t>(n));
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = f[q * stride];
    if (fq == kInf) continue;
    float s = -kInf;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((fq + static_cast<float>(q) * q) - (f[p * stride] + static_cast<float>(p) * p)) /
          (2.0f * static_cast<float>(q - p));
      if (s > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -kInf : s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) return;  // nothing in this line
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < static_cast<float>(q)) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(q)] =
        static_cast<float>(q - p) * static_cast<float>(q - p) + f[p * stride];
  }
  for (int q = 0; q < n; ++q) f[q * stride] = d[static_cast<std::size_t>(q)];
}
}  // namespace

Route::Route(const Scene& scene, const FormationEntry& f, double soft, double hard, double look,
             RouteParams params)
    : params_(params),
      goal_(f.leader.goal),
      soft_(soft),
      hard_(hard),
      min_soft_(params.min_soft > 0 ? params.min_soft : soft),
      min_hard_(params.min_hard > 0 ? params.min_hard : hard),
      look_(look) {
  // The grid covers the scene's bounds (the arena the robot works in), or
  // else the start and the goal with a sensor range about them.
  const Vec2 start(f.agents.front().x, f.agents.front().y);
  Vec2 lo = start.cwiseMin(goal_), hi = start.cwiseMax(goal_);
  if (scene.bounds) {
    lo = Vec2(scene.bounds->xmin, scene.bounds->ymin);
    hi = Vec2(scene.bounds->xmax, scene.bounds->ymax);
  } else {
    lo -= Vec2::Constant(params_.sensor_range);
    hi += Vec2::Constant(params_.sensor_range);
  }
  const Vec2 size = hi - lo;
  // A third of the hard half-width resolves the passages that matter.
  cell_ = std::max({hard_ / 3, std::sqrt(size.x() * size.y() / params_.max_cells), 0.25});
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_)));
  lo_ = lo;
}

int Route::cell_of(const Vec2& p) const {
  const int ix = std::clamp(static_cast<int>(std::floor((p.x() - lo_.x()) / cell_)), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>(std::floor((p.y() - lo_.y()) / cell_)), 0, ny_ - 1);
  return iy * nx_ + ix;
}

Vec2 Route::centre(int cell) const {
  return lo_ + cell_ * Vec2(cell % nx_ + 0.5, cell / nx_ + 0.5);
}

bool Route::direct_clear(const Vec2& from, const PointGrid& map) const {
  // Clear by the free region's half-width beyond the leader's own
  // surroundings and the goal's (Table 1 has those in hand).
  const Vec2 d = goal_ - from;
  const double len = d.norm();
  if (len <= 2 * soft_) return true;
  const Vec2 u = d / len;
  const Vec2 a = from + soft_ * u, b = goal_ - soft_ * u;
  for (const Penalty& pen : penalties_)
    if (segment_dist2(pen.c, a, b) < pen.r * pen.r) return false;
  const double r2 = soft_ * soft_;
  bool clear = true;
  const Vec2 mid = 0.5 * (a + b);
  map.for_each_near(mid, 0.5 * (b - a).norm() + soft_, [&](const Vec2& p) {
    if (clear && segment_dist2(p, a, b) < r2) clear = false;
  });
  return clear;
}

bool Route::still_valid(const PointGrid& map) const {
  // Something the plan did not know of has come nearer a cell ahead than
  // the clearance it was planned with (less a cell, for the grid's error).
  if (cells_.empty()) return false;
  double ahead = 0;
  for (std::size_t i = along_; i < cells_.size() && ahead <= 2 * look_; ++i) {
    const Vec2 c = centre(cells_[i]);
    if (i > along_) ahead += (c - centre(cells_[i - 1])).norm();
    const double known = clearance_[static_cast<std::size_t>(cells_[i])];
    const double r = std::min(known - cell_, soft_);
    if (r <= 0) continue;
    bool ok = true;
    map.for_each_near(c, r, [&](const Vec2& p) {
      if (ok && (p - c).squaredNorm() < r * r) ok = false;
    });
    if (!ok) return false;
  }
  return true;
}

void Route::distance_transform(const PointGrid& map) {
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  clearance_.assign(n, kInf);
  for (const PointGrid::Tile& t : map.tiles())
    for (const Vec2& p : t.pts) {
      const Vec2 q = (p - lo_) / cell_;
      if (q.x() < 0 || q.y() < 0 || q.x() >= nx_ || q.y() >= ny_) continue;
      clearance_[static_cast<std::size_t>(static_cast<int>(q.y()) * nx_ +
                                          static_cast<int>(q.x()))] = 0;
    }
  std::vector<float> d, z;
  std::vector<int> v;
  for (int x = 0; x < nx_; ++x) dt_1d(clearance_.data() + x, ny_, nx_, d, v, z);
  for (int y = 0; y < ny_; ++y)
    dt_1d(clearance_.data() + static_cast<std::ptrdiff_t>(y) * nx_, nx_, 1, d, v, z);
  for (float& c : clearance_) c = c == kInf ? kInf : static_cast<float>(std::sqrt(c) * cell_);
}

bool Route::plan(const Vec2& from, double heading, const PointGrid& map) {
  ++plans_;
  distance_transform(map);
  reshaping_ = false;
  // A rigid formation: each cell at its centre's clearance (a door narrower
  // than the bodies by a fraction of a cell does not pass).
  if (min_hard_ >= hard_) return search(from, heading, hard_, soft_, 0.0);
  // The formation may shrink: the way for it whole, unless the way for it
  // shrunk is shorter by more than the gain (or the only one).
  // For the whole formation, a cell counts only at its worst (a door a
  // little narrower than the formation must not pass for one it fits).
  const bool whole = search(from, heading, hard_, soft_, -kHalfDiagonal);
  const double whole_length = length();
  std::vector<int> whole_cells = cells_;
  std::vector<Vec2> whole_path = path_;
  // (A cell the whole formation passes the reshaped one passes too, so this
  // search fails only when the whole one did.)
  const bool reshaped = search(from, heading, min_hard_, min_soft_, kHalfDiagonal);
  if (!reshaped || (whole && whole_length <= (1 + params_.reshape_gain) * length())) {
    cells_ = std::move(whole_cells);
    path_ = std::move(whole_path);
    return whole;
  }
  reshaping_ = true;
  return true;
}

double Route::length() const {
  double l = 0;
  for (std::size_t i = 1; i < path_.size(); ++i) l += (path_[i] - path_[i - 1]).norm();
  return l;
}

double Route::clearance_ahead(double distance) const {
  double best = std::numeric_limits<double>::infinity(), ahead = 0;
  for (std::size_t i = along_; i < cells_.size() && ahead <= distance; ++i) {
    if (i > along_) ahead += (path_[i] - path_[i - 1]).norm();
    // Where the route leaves and arrives it may pass the bubbles' way.
    if ((path_[i] - goal_).norm() <= soft_) break;
    // The cell's worst case: the formation is shrunk to fit it for sure.
    best = std::min(best, clearance_[static_cast<std::size_t>(cells_[i])] - kHalfDiagonal * cell_);
  }
  return best;
}

bool Route::search(const Vec2& from, double heading, double hard, double soft, double slack) {
  const int n = nx_ * ny_;
  const int start = cell_of(from), goal = cell_of(goal_);
  auto near = [&](int c, const Vec2& p, double r) { return (centre(c) - p).norm() <= r + cell_; };
  // Passable: the bodies fit (optimistically: the cell's best case), or the
  // leader's or the goal's own surroundings, to leave and to arrive.
  auto passable = [&](int c) {
    return clearance_[static_cast<std::size_t>(c)] + slack * cell_ >= hard || near(c, from, soft) ||
           near(c, goal_, soft);
  };
  // Near the start, going against the leader's heading costs a turn the
  // formation makes slowly: of two ways round, the one ahead.
  const Vec2 ahead(std::cos(heading), std::sin(heading));
  const double turn_reach = 2 * soft;
  auto cost = [&](int c) {
    const double clear = clearance_[static_cast<std::size_t>(c)];
    // Dearer from twice the free region's half-width down to the bodies':
    // the route keeps to the middle of what is open, where the formation
    // has room to turn.
    const double open = 2 * soft;
    double k = 1 + kNarrowCost * std::clamp((open - clear) / (open - hard), 0.0, 1.0);
    const Vec2 p = centre(c);
    for (const Penalty& pen : penalties_)
      if ((p - pen.c).squaredNorm() < pen.r * pen.r) k += kPenaltyCost;
    const Vec2 d = p - from;
    const double dist = d.norm();
    if (dist > 0 && dist < turn_reach) k += kTurnCost * 0.5 * (1 - d.dot(ahead) / dist);
    return k;
  };
  g_.assign(static_cast<std::size_t>(n), kInf);
  parent_.assign(static_cast<std::size_t>(n), -1);
  closed_.assign(static_cast<std::size_t>(n), 0);
  auto h = [&](int c) {
    const double dx = std::abs(c % nx_ - goal % nx_), dy = std::abs(c / nx_ - goal / nx_);
    return cell_ * (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy));
  };
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g_[static_cast<std::size_t>(start)] = 0;
  open.push({h(start), start});
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const int c = open.top().second;
    open.pop();
    if (closed_[static_cast<std::size_t>(c)]) continue;
    closed_[static_cast<std::size_t>(c)] = 1;
    if (c == goal) {
      found = true;
      break;
    }
    const int cx = c % nx_, cy = c / nx_;
    const double kc = cost(c);
    for (int k = 0; k < 8; ++k) {
      const int x = cx + kDx[k], y = cy + kDy[k];
      if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
      const int m = y * nx_ + x;
      if (closed_[static_cast<std::size_t>(m)] || !passable(m)) continue;
      const double step = cell_ * (k < 4 ? 1.0 : std::sqrt(2.0)) * 0.5 * (kc + cost(m));
      const double g = g_[static_cast<std::size_t>(c)] + step;
      if (g < g_[static_cast<std::size_t>(m)]) {
        g_[static_cast<std::size_t>(m)] = static_cast<float>(g);
        parent_[static_cast<std::size_t>(m)] = c;
        open.push({g + h(m), m});
      }
    }
  }
  cells_.clear();
  path_.clear();
  along_ = 0;
  if (!found) return false;
  for (int c = goal; c >= 0; c = parent_[static_cast<std::size_t>(c)]) cells_.push_back(c);
  std::reverse(cells_.begin(), cells_.end());
  for (int c : cells_) path_.push_back(centre(c));
  path_.front() = from;
  path_.back() = goal_;
  return true;
}

bool Route::line_of_sight(const Vec2& a, const Vec2& b) const {
  // Every sample of the line clear by the free region's half-width, except
  // where it is still in the leader's surroundings or already in the goal's.
  const double len = (b - a).norm();
  const int samples = std::max(1, static_cast<int>(std::ceil(len / (0.5 * cell_))));
  for (int i = 1; i <= samples; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / samples);
    if ((p - a).norm() <= soft_ || (p - goal_).norm() <= soft_) continue;
    const double clear = clearance_[static_cast<std::size_t>(cell_of(p))] + kHalfDiagonal * cell_;
    if (clear < (reshaping_ ? min_soft_ : soft_)) return false;
    for (const Penalty& pen : penalties_)
      if ((p - pen.c).squaredNorm() < pen.r * pen.r) return false;
  }
  return true;
}

Vec2 Route::waypoint(const Vec2& leader) {
  // The route's cell nearest the leader, looked for a little ahead of the last.
  double best = std::numeric_limits<double>::infinity();
  const std::size_t from = along_;
  for (std::size_t i = from; i < path_.size(); ++i) {
    const double d = (path_[i] - leader).squaredNorm();
    if (d < best) {
      best = d;
      along_ = i;
    }
    if (d > best + 4 * look_ * look_) break;
  }
  // The farthest route point within the look-ahead in sight of the leader.
  std::size_t pick = along_;
  for (std::size_t i = along_ + 1; i < path_.size(); ++i) {
    if ((path_[i] - leader).norm() > look_) break;
    if (line_of_sight(leader, path_[i])) pick = i;
  }
  if (pick + 1 < path_.size() && pick == along_) pick = std::min(path_.size() - 1, along_ + 1);
  return path_[pick];
}

Vec2 Route::target(const Vec2& leader, double heading, double time, const PointGrid& map) {
  if (unreachable_) return goal_;
  if ((leader - goal_).norm() <= params_.sensor_range) goal_seen_ = true;
  // Progress: the leader got away from where it last made some.
  if (!anchored_ || (leader - anchor_).norm() > soft_) {
    anchor_ = leader;
    anchor_time_ = time;
    anchored_ = true;
  }
  bool replan = false;
  if (time - anchor_time_ >= params_.stall_time) {
    // Recovery: here is a dead end for this formation; go round another way.
    if (penalties_.size() >= 16) penalties_.erase(penalties_.begin());
    penalties_.push_back({anchor_, 2 * soft_});
    ++recoveries_;
    anchor_time_ = time;
    replan = true;
  }
  if (time >= next_check_ || replan) {
    next_check_ = time + params_.period;
    if (!replan && direct_clear(leader, map)) {
      cells_.clear();
      path_.clear();
      reshaping_ = false;
      failing_since_ = -1;
      return goal_;
    }
    if (replan || path_.empty() || !still_valid(map)) {
      if (plan(leader, heading, map)) {
        failing_since_ = -1;
      } else {
        if (failing_since_ < 0) failing_since_ = time;
        // Not from one plan alone: a noisy return may close a gap for a moment.
        const double failing = time - failing_since_;
        if ((goal_seen_ && failing >= 2 * params_.period) || failing >= params_.stall_time)
          unreachable_ = true;
        return goal_;
      }
    }
  }
  if (path_.empty()) return goal_;
  return waypoint(leader);
}

}  // namespace formsim
