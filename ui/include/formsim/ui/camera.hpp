// World (scene units, y up) to image pixels (y down), aspect preserved.
#pragma once

#include "formsim/scene/scene.hpp"

#include <opencv2/core.hpp>

namespace formsim::ui {

struct WorldRect {
  double xmin = 0, ymin = 0, xmax = 1, ymax = 1;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
};

// The region a camera should show: the scene's bounds when it has them, else
// the bounding box of agents, obstacles and goal grown by a margin.
WorldRect scene_view_rect(const Scene& scene);

class Camera {
 public:
  Camera() = default;
  // Fits `view` into `image` below its top `top_px` rows (a title's band),
  // leaving at least `margin_px` on every side and centring the other axis.
  Camera(const WorldRect& view, cv::Size image, int margin_px = 16, int top_px = 0);
  static Camera fit(const Scene& scene, cv::Size image, int margin_px = 16, int top_px = 0);

  cv::Point2d to_pixel(const Vec2& world) const;
  Vec2 to_world(const cv::Point2d& pixel) const;
  double scale() const { return scale_; }  // pixels per scene unit
  double to_pixels(double world_length) const { return world_length * scale_; }
  cv::Size image_size() const { return image_; }
  const WorldRect& view() const { return view_; }

  bool operator==(const Camera& o) const {
    return image_ == o.image_ && scale_ == o.scale_ && ox_ == o.ox_ && oy_ == o.oy_;
  }
  bool operator!=(const Camera& o) const { return !(*this == o); }

 private:
  WorldRect view_;
  cv::Size image_{0, 0};
  double scale_ = 1;
  double ox_ = 0, oy_ = 0;  // pixel of world (xmin, ymax)
};

}  // namespace formsim::ui
