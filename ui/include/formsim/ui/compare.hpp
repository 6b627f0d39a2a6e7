// Side-by-side video of runs of one scene under different planners: one
// Renderer per panel, composited into one image per video frame.
#pragma once

#include "formsim/scene/scene.hpp"
#include "formsim/sim/frame.hpp"
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"

#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

namespace formsim::ui {

class SplitScreen {
 public:
  // Panels side by side for up to three runs, else a grid of
  // ceil(sqrt(n)) columns; each panel is (W / cols) x (H / rows).
  SplitScreen(const Scene& scene, const std::vector<std::string>& labels, cv::Size size,
              const Theme& theme);

  // Every step's frame of run i (contacts and trails accumulate).
  void accumulate(std::size_t i, const Frame& frame) { renderers_[i]->accumulate(frame); }
  // Redraws panel i from `frame` into the composite; a finished run's panel
  // keeps its last image when it is not redrawn.
  void draw(std::size_t i, const Frame& frame);
  const cv::Mat& image() const { return image_; }

  std::size_t panels() const { return renderers_.size(); }
  cv::Rect panel_rect(std::size_t i) const { return rects_[i]; }
  cv::Size size() const { return image_.size(); }

 private:
  void draw_label(std::size_t i, const Frame& frame);
  std::vector<std::unique_ptr<Renderer>> renderers_;
  std::vector<std::string> labels_;
  std::vector<cv::Rect> rects_;
  cv::Mat image_, panel_;
  Theme theme_;
};

}  // namespace formsim::ui
