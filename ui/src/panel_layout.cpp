#include "formsim/ui/panel_layout.hpp"

#include <algorithm>

namespace formsim::ui {

double panel_view_scale(cv::Size area, PanelGrid grid, double aspect, int label_px, int margin_px) {
  const double w = area.width / grid.cols - 2.0 * margin_px;
  const double h = area.height / grid.rows - label_px - 2.0 * margin_px;
  if (w <= 0 || h <= 0 || !(aspect > 0)) return 0;
  return std::min(w / aspect, h);
}

PanelGrid choose_panel_grid(cv::Size area, int n, double aspect, int label_px, int margin_px) {
  n = std::max(1, n);
  PanelGrid best{n, 1};
  double best_scale = -1;
  int best_cells = 0;
  // Columns from many to one: on a tie in scale and empty cells the wider grid stays.
  for (int cols = n; cols >= 1; --cols) {
    const PanelGrid g{cols, (n + cols - 1) / cols};
    const double s = panel_view_scale(area, g, aspect, label_px, margin_px);
    const int cells = g.cols * g.rows;
    const bool better =
        s > best_scale * (1 + 1e-9) || (s >= best_scale * (1 - 1e-9) && cells < best_cells);
    if (better) {
      best = g;
      best_scale = s;
      best_cells = cells;
    }
  }
  return best;
}

std::vector<cv::Rect> panel_rects(cv::Size area, PanelGrid grid, int n, cv::Point origin) {
  const int pw = area.width / grid.cols, ph = area.height / grid.rows;
  std::vector<cv::Rect> out;
  for (int i = 0; i < n; ++i)
    out.emplace_back(origin.x + (i % grid.cols) * pw, origin.y + (i / grid.cols) * ph, pw, ph);
  return out;
}

}  // namespace formsim::ui
