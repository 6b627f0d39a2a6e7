// What a video carries to be read without its maker: a legend naming the
// overlays, in their colours, and a title band above the scene.
#pragma once

#include "formsim/ui/theme.hpp"

#include <opencv2/core.hpp>

#include <bitset>
#include <cstddef>
#include <string>

namespace formsim::ui {

// The overlays a legend names, in the legend's order.
enum class LegendItem {
  FreeRegion,
  SweptRegion,
  ChosenHeading,
  GoalHeading,
  SensedPoints,
  PredictedMotion,
  Route,
  Contact,
};
inline constexpr std::size_t kLegendItems = 8;
using LegendItems = std::bitset<kLegendItems>;

inline void add(LegendItems& items, LegendItem item) { items.set(static_cast<std::size_t>(item)); }
inline bool has(const LegendItems& items, LegendItem item) {
  return items.test(static_cast<std::size_t>(item));
}
const char* legend_label(LegendItem item);

// `unit`: pixels per pixel of a 720-pixel-high image, as the theme's widths.
cv::Size legend_size(const LegendItems& items, double font_scale, double unit);
// The legend box with its top-left corner at `at`; nothing when `items` is empty.
void draw_legend(cv::Mat& img, cv::Point at, const LegendItems& items, const Theme& theme,
                 double unit);

// The band a title takes at the top of the image (0 for no title).
int title_band_height(const std::string& title, double font_scale, double unit);
// The title centred in the band across the top of `img`.
void draw_title(cv::Mat& img, const std::string& title, const Theme& theme, double unit);

}  // namespace formsim::ui
