#include "formsim/ui/camera.hpp"

#include "formsim/scene/formations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace formsim::ui {

WorldRect scene_view_rect(const Scene& scene) {
  if (scene.bounds && scene.bounds->xmax > scene.bounds->xmin &&
      scene.bounds->ymax > scene.bounds->ymin)
    return {scene.bounds->xmin, scene.bounds->ymin, scene.bounds->xmax, scene.bounds->ymax};

  constexpr double inf = std::numeric_limits<double>::infinity();
  WorldRect r{inf, inf, -inf, -inf};
  auto add = [&r](double x, double y, double pad) {
    r.xmin = std::min(r.xmin, x - pad);
    r.ymin = std::min(r.ymin, y - pad);
    r.xmax = std::max(r.xmax, x + pad);
    r.ymax = std::max(r.ymax, y + pad);
  };
  const FormationSpec& f = scene.formations.front().formation;
  for (const auto& a : all_agents(scene)) add(a.x, a.y, f.agent_radius);
  for (std::size_t k = 0; k < scene.formations.size(); ++k) {
    const LeaderSpec& l = scene.formations[k].leader;
    add(l.goal.x(), l.goal.y(), l.goal_tolerance);
  }
  for (const auto& o : scene.obstacles) {
    switch (o.kind) {
      case Obstacle::Kind::Circle:
        add(o.center.x(), o.center.y(), o.radius);
        break;
      case Obstacle::Kind::Box:
        add(o.center.x(), o.center.y(), 0.5 * o.size.norm());
        break;
      case Obstacle::Kind::Polygon:
        for (const auto& p : o.points) add(p.x(), p.y(), 0);
        break;
    }
  }
  if (!(r.xmax > r.xmin)) {
    r.xmin = -10;
    r.xmax = 10;
  }
  if (!(r.ymax > r.ymin)) {
    r.ymin = -10;
    r.ymax = 10;
  }
  // Margin: the formation swings about d around the path; keep it in view.
  const double margin = std::max(
      {0.08 * std::max(r.width(), r.height()), scene.formations.front().formation.spacing, 5.0});
  r.xmin -= margin;
  r.ymin -= margin;
  r.xmax += margin;
  r.ymax += margin;
  return r;
}

Camera::Camera(const WorldRect& view, cv::Size image, int margin_px, int top_px)
    : view_(view), image_(image) {
  top_px = std::clamp(top_px, 0, image.height / 2);
  const double w = std::max(1.0, image.width - 2.0 * margin_px);
  const double h = std::max(1.0, image.height - top_px - 2.0 * margin_px);
  const double vw = std::max(view.width(), 1e-9);
  const double vh = std::max(view.height(), 1e-9);
  scale_ = std::min(w / vw, h / vh);
  // Centre the view in the image.
  ox_ = 0.5 * (image.width - scale_ * vw);
  oy_ = top_px + 0.5 * (image.height - top_px - scale_ * vh);
}

Camera Camera::fit(const Scene& scene, cv::Size image, int margin_px, int top_px) {
  return Camera(scene_view_rect(scene), image, margin_px, top_px);
}

cv::Point2d Camera::to_pixel(const Vec2& world) const {
  return {ox_ + (world.x() - view_.xmin) * scale_, oy_ + (view_.ymax - world.y()) * scale_};
}

Vec2 Camera::to_world(const cv::Point2d& pixel) const {
  return {view_.xmin + (pixel.x - ox_) / scale_, view_.ymax - (pixel.y - oy_) / scale_};
}

}  // namespace formsim::ui
