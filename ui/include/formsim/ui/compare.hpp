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

struct SplitScreenOptions {
  std::string title;       // a band across the top of the frame, when not empty
  bool legend = false;     // one legend for every panel's overlays, top right
  double agent_scale = 0;  // RenderOptions::agent_scale of every panel
};

class SplitScreen {
 public:
  // Below the title, the panels in the grid that shows the scene largest
  // (choose_panel_grid); each panel is its scene over its label bar.
  SplitScreen(const Scene& scene, const std::vector<std::string>& labels, cv::Size size,
              const Theme& theme, const SplitScreenOptions& options = {});

  // Every step's frame of run i (contacts and trails accumulate).
  void accumulate(std::size_t i, const Frame& frame) { renderers_[i]->accumulate(frame); }
  // Redraws panel i from `frame` into the composite; a finished run's panel
  // keeps its last image when it is not redrawn.
  void draw(std::size_t i, const Frame& frame);
  // The composite: the panels as last drawn, the title and the legend.
  const cv::Mat& image();

  std::size_t panels() const { return renderers_.size(); }
  cv::Rect panel_rect(std::size_t i) const { return rects_[i]; }  // scene and label bar
  cv::Size size() const { return image_.size(); }
  const Renderer& renderer(std::size_t i) const { return *renderers_[i]; }

 private:
  void draw_label(std::size_t i, const Frame& frame);
  int label_height() const;
  std::vector<std::unique_ptr<Renderer>> renderers_;
  std::vector<std::string> labels_;
  std::vector<cv::Rect> rects_;
  cv::Mat image_, panel_, composed_;
  Theme theme_;
  SplitScreenOptions options_;
  double unit_ = 1;  // the frame's height / 720: text and lines of every panel
};

}  // namespace formsim::ui
