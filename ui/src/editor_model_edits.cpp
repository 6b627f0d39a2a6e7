// The editor's edits: hit testing, selecting and dragging, adding,
// deleting, resizing and rotating obstacles, and the planner; each is
// validated before it is applied.
#include "formsim/ui/editor_model.hpp"

#include "formsim/planning/planner_registry.hpp"
#include "formsim/scene/geometry.hpp"
#include "formsim/scene/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formsim::ui {

namespace {

// Edited coordinates are kept to 0.01 scene units (1 mm), so saved files stay
// readable: round(x * 100) / 100 is the double nearest to k / 100.
double snap(double v) { return std::round(v * 100.0) / 100.0; }
Vec2 snap(const Vec2& v) { return {snap(v.x()), snap(v.y())}; }

double wrap_deg(double a) {
  a = std::fmod(a, 360.0);
  if (a > 180) a -= 360;
  if (a <= -180) a += 360;
  return snap(a);
}

Vec2 centroid(const std::vector<Vec2>& pts) {
  Vec2 c(0, 0);
  for (const auto& p : pts) c += p;
  return pts.empty() ? c : Vec2(c / static_cast<double>(pts.size()));
}

// Names the formation in messages when there is more than one.
std::string formation_suffix(const Scene& s, int formation) {
  return s.formations.size() > 1 ? " of formation " + std::to_string(formation) : "";
}

std::string describe(const SceneError& e) {
  std::string s = "refused: ";
  if (!e.key_path().empty()) {
    s += e.key_path();
    s += ": ";
  }
  s += e.message();
  return s;
}

}  // namespace

const AgentSpec* selected_agent(const Scene& scene, const Selection& s) {
  if (s.kind != Selection::Kind::Agent || s.formation < 0 ||
      static_cast<std::size_t>(s.formation) >= scene.formations.size())
    return nullptr;
  const auto& agents = scene.formations[static_cast<std::size_t>(s.formation)].agents;
  return s.index >= 0 && static_cast<std::size_t>(s.index) < agents.size()
             ? &agents[static_cast<std::size_t>(s.index)]
             : nullptr;
}

bool EditorModel::apply(const Scene& candidate, const std::string& what) {
  try {
    validate_scene(candidate, path_);
  } catch (const SceneError& e) {
    status_ = describe(e);
    return false;
  }
  scene_ = candidate;
  dirty_ = true;
  ++revision_;
  status_ = what;
  return true;
}

int EditorModel::obstacle_at(const Vec2& p, double tolerance) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene_.obstacles.size(); ++i) {
    const double d = geom::signed_distance(p, scene_.obstacles[i]);
    if (d <= tolerance && d <= best_d) {  // ties: the later (drawn on top) wins
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

Selection EditorModel::hit_test(const Vec2& p, double tolerance) const {
  // One agent radius for every formation (scene_validate_formations.cpp).
  const double r = scene_.formations.front().formation.agent_radius;
  Selection best_agent;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < scene_.formations.size(); ++k) {
    const auto& agents = scene_.formations[k].agents;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const double d = (p - Vec2(agents[i].x, agents[i].y)).norm();
      if (d <= r + tolerance && d < best_d) {
        best_agent = {Selection::Kind::Agent, static_cast<int>(i), -1, static_cast<int>(k)};
        best_d = d;
      }
    }
  }
  if (best_agent.kind != Selection::Kind::None) return best_agent;
  for (std::size_t k = 0; k < scene_.formations.size(); ++k) {
    const LeaderSpec& leader = scene_.formations[k].leader;
    if ((p - leader.goal).norm() <= std::max(leader.goal_tolerance, r) + tolerance)
      return {Selection::Kind::Goal, -1, -1, static_cast<int>(k)};
  }
  // Waypoints before obstacles: a path often starts or ends on or near one.
  constexpr double kWaypointRadius = 2.0;
  for (std::size_t i = scene_.obstacles.size(); i-- > 0;) {
    const auto& m = scene_.obstacles[i].motion;
    if (!m) continue;
    for (std::size_t k = 0; k < m->waypoints.size(); ++k)
      if ((p - m->waypoints[k]).norm() <= kWaypointRadius + tolerance)
        return {Selection::Kind::Waypoint, static_cast<int>(i), static_cast<int>(k)};
  }
  if (const int o = obstacle_at(p, tolerance); o >= 0) return {Selection::Kind::Obstacle, o};
  return {};
}

bool EditorModel::begin_drag(const Vec2& p, double tolerance) {
  selection_ = hit_test(p, tolerance);
  dragging_ = selection_.kind != Selection::Kind::None;
  switch (selection_.kind) {
    case Selection::Kind::None:
      break;
    case Selection::Kind::Goal:
      status_ = "selected the goal" + formation_suffix(scene_, selection_.formation);
      break;
    case Selection::Kind::Agent: {
      const AgentSpec& a = *selected_agent(scene_, selection_);
      status_ = "selected ";
      status_ += a.id;
      if (a.role == Role::Leader) status_ += " (the leader: dragging moves the formation)";
      status_ += formation_suffix(scene_, selection_.formation);
      break;
    }
    case Selection::Kind::Waypoint:
      status_ = "selected waypoint " + std::to_string(selection_.waypoint) + " of obstacle " +
                std::to_string(selection_.index);
      break;
    case Selection::Kind::Obstacle: {
      const auto& o = scene_.obstacles[static_cast<std::size_t>(selection_.index)];
      status_ = "selected ";
      status_ += geom::to_string(o.kind);
      status_ += ' ';
      status_ += std::to_string(selection_.index);
      status_ += o.kind == Obstacle::Kind::Box ? " (+/- resize, [/] rotate)" : " (+/- resize)";
      break;
    }
  }
  drag_start_ = p;
  drag_origin_ = scene_;
  return dragging_;
}

bool EditorModel::drag_to(const Vec2& p) {
  if (!dragging_) return false;
  return move_selection_to(snap(Vec2(p - drag_start_)));
}

void EditorModel::end_drag() { dragging_ = false; }

bool EditorModel::move_selection_to(const Vec2& delta) {
  Scene s = drag_origin_;
  std::string what;
  switch (selection_.kind) {
    case Selection::Kind::None:
      return false;
    case Selection::Kind::Goal: {
      const auto f = static_cast<std::size_t>(selection_.formation);
      if (f >= s.formations.size()) return false;
      LeaderSpec& leader = s.formations[f].leader;
      leader.goal = snap(Vec2(leader.goal + delta));
      what = "moved the goal" + formation_suffix(s, selection_.formation);
      break;
    }
    case Selection::Kind::Agent: {
      const auto f = static_cast<std::size_t>(selection_.formation);
      const auto i = static_cast<std::size_t>(selection_.index);
      if (f >= s.formations.size() || i >= s.formations[f].agents.size()) return false;
      auto& agents = s.formations[f].agents;
      const bool whole = agents[i].role == Role::Leader;
      for (std::size_t k = 0; k < agents.size(); ++k) {
        if (!whole && k != i) continue;
        agents[k].x = snap(agents[k].x + delta.x());
        agents[k].y = snap(agents[k].y + delta.y());
      }
      what = (whole ? "moved the formation" : "moved " + agents[i].id) +
             formation_suffix(s, selection_.formation);
      break;
    }
    case Selection::Kind::Obstacle: {
      const auto i = static_cast<std::size_t>(selection_.index);
      if (i >= s.obstacles.size()) return false;
      auto& o = s.obstacles[i];
      if (o.kind == Obstacle::Kind::Polygon)
        for (auto& q : o.points) q = snap(Vec2(q + delta));
      else
        o.center = snap(Vec2(o.center + delta));
      what = "moved obstacle " + std::to_string(i);
      break;
    }
    case Selection::Kind::Waypoint: {
      const auto i = static_cast<std::size_t>(selection_.index);
      const auto k = static_cast<std::size_t>(selection_.waypoint);
      if (i >= s.obstacles.size() || !s.obstacles[i].motion ||
          k >= s.obstacles[i].motion->waypoints.size())
        return false;
      Vec2& w = s.obstacles[i].motion->waypoints[k];
      w = snap(Vec2(w + delta));
      what = "moved waypoint " + std::to_string(k) + " of obstacle " + std::to_string(i);
      break;
    }
  }
  if (save_scene_string(s) == save_scene_string(scene_)) return true;  // no change
  return apply(s, what);
}

bool EditorModel::add_circle(const Vec2& p, double radius) {
  Scene s = scene_;
  Obstacle o;
  o.kind = Obstacle::Kind::Circle;
  o.center = snap(p);
  o.radius = radius;
  s.obstacles.push_back(o);
  if (!apply(s, "added a circle")) return false;
  selection_ = {Selection::Kind::Obstacle, static_cast<int>(scene_.obstacles.size()) - 1};
  return true;
}

bool EditorModel::add_box(const Vec2& p, Vec2 size, double angle_deg) {
  Scene s = scene_;
  Obstacle o;
  o.kind = Obstacle::Kind::Box;
  o.center = snap(p);
  o.size = size;
  o.angle_deg = wrap_deg(angle_deg);
  s.obstacles.push_back(o);
  if (!apply(s, "added a box")) return false;
  selection_ = {Selection::Kind::Obstacle, static_cast<int>(scene_.obstacles.size()) - 1};
  return true;
}

bool EditorModel::delete_at(const Vec2& p, double tolerance) {
  const int i = obstacle_at(p, tolerance);
  if (i < 0) {
    status_ = "no obstacle under the cursor";
    return false;
  }
  Scene s = scene_;
  s.obstacles.erase(s.obstacles.begin() + i);
  const Selection before = selection_;
  if (!apply(s, "deleted obstacle " + std::to_string(i))) return false;
  if (before.kind == Selection::Kind::Obstacle || before.kind == Selection::Kind::Waypoint) {
    if (before.index == i)
      selection_ = {};
    else if (before.index > i)
      selection_.index = before.index - 1;
  }
  return true;
}

bool EditorModel::delete_selected() {
  if (selection_.kind != Selection::Kind::Obstacle) {
    status_ = "select an obstacle first";
    return false;
  }
  Scene s = scene_;
  const int i = selection_.index;
  if (i < 0 || static_cast<std::size_t>(i) >= s.obstacles.size()) return false;
  s.obstacles.erase(s.obstacles.begin() + i);
  if (!apply(s, "deleted obstacle " + std::to_string(i))) return false;
  selection_ = {};
  return true;
}

bool EditorModel::resize_selected(double factor) {
  if (selection_.kind != Selection::Kind::Obstacle ||
      static_cast<std::size_t>(selection_.index) >= scene_.obstacles.size()) {
    status_ = "select an obstacle first";
    return false;
  }
  if (!(factor > 0) || !std::isfinite(factor)) return false;
  Scene s = scene_;
  auto& o = s.obstacles[static_cast<std::size_t>(selection_.index)];
  switch (o.kind) {
    case Obstacle::Kind::Circle:
      o.radius = snap(std::clamp(o.radius * factor, 0.5, 500.0));
      break;
    case Obstacle::Kind::Box:
      o.size = Vec2(snap(std::clamp(o.size.x() * factor, 0.5, 1000.0)),
                    snap(std::clamp(o.size.y() * factor, 0.5, 1000.0)));
      break;
    case Obstacle::Kind::Polygon: {
      const Vec2 c = centroid(o.points);
      for (auto& q : o.points) q = snap(Vec2(c + (q - c) * factor));
      break;
    }
  }
  return apply(s, factor > 1 ? "enlarged the obstacle" : "shrank the obstacle");
}

bool EditorModel::rotate_selected(double deg) {
  if (selection_.kind != Selection::Kind::Obstacle ||
      static_cast<std::size_t>(selection_.index) >= scene_.obstacles.size()) {
    status_ = "select a box first";
    return false;
  }
  Scene s = scene_;
  auto& o = s.obstacles[static_cast<std::size_t>(selection_.index)];
  if (o.kind == Obstacle::Kind::Box) {
    o.angle_deg = wrap_deg(o.angle_deg + deg);
  } else if (o.kind == Obstacle::Kind::Polygon) {
    const Vec2 c = centroid(o.points);
    const double a = deg * M_PI / 180.0, ca = std::cos(a), sa = std::sin(a);
    for (auto& q : o.points) {
      const Vec2 d = q - c;
      q = snap(Vec2(c.x() + ca * d.x() - sa * d.y(), c.y() + sa * d.x() + ca * d.y()));
    }
  } else {
    status_ = "a circle has no angle";
    return false;
  }
  return apply(s, "rotated the obstacle");
}

std::string EditorModel::cycle_planner() {
  const std::vector<std::string> planners = planner_names();
  std::size_t next = 0;
  for (std::size_t i = 0; i < planners.size(); ++i)
    if (scene_.formations.front().leader.planner == planners[i]) next = (i + 1) % planners.size();
  Scene s = scene_;
  // Options are their planner's own: the next one starts from its defaults.
  for (FormationEntry& e : s.formations) {
    e.leader.planner = planners[next];
    e.leader.planner_options.clear();
  }
  apply(s, "planner " + planners[next]);
  return scene_.formations.front().leader.planner;
}

}  // namespace formsim::ui
