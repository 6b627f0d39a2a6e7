// Where compare's panels go: the grid that shows the scene largest.
#pragma once

#include <opencv2/core.hpp>

#include <vector>

namespace formsim::ui {

struct PanelGrid {
  int cols = 1, rows = 1;
};

// The grid of `n` panels over `area` in which a scene view of world
// width / height `aspect` is drawn at the largest scale. Each panel is
// (W / cols) x (H / rows); `label_px` at its bottom hold its label, and the
// view keeps `margin_px` clear on every side of the rest. Of grids of equal
// scale, the one with fewer empty cells, then the wider one, wins.
PanelGrid choose_panel_grid(cv::Size area, int n, double aspect, int label_px, int margin_px);

// The pixels per world height unit that grid gives (0 when nothing fits).
double panel_view_scale(cv::Size area, PanelGrid grid, double aspect, int label_px, int margin_px);

// The `n` panel rectangles of `grid` over `area`, row by row, offset by `origin`.
std::vector<cv::Rect> panel_rects(cv::Size area, PanelGrid grid, int n, cv::Point origin = {});

}  // namespace formsim::ui
