// The editor's model: its construction, saving, the camera and the pacing.
// The edits themselves are in editor_model_edits.cpp.
#include "formsim/ui/editor_model.hpp"

#include "formsim/scene/scene_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

namespace formsim::ui {

namespace {

constexpr std::array<double, 6> kSpeeds{0.25, 0.5, 1, 2, 4, 8};
constexpr double kMinScale = 0.05, kMaxScale = 400;  // pixels per scene unit

}  // namespace

EditorModel::EditorModel(Scene scene, std::string path, cv::Size image)
    : scene_(std::move(scene)), path_(std::move(path)), image_(image) {
  fit_view();
}

// ------------------------------------------------------------------ files

void EditorModel::save() {
  try {
    save_scene_file(scene_, path_);
  } catch (const std::exception& e) {
    status_ = "save failed: ";
    status_ += e.what();
    throw;
  }
  dirty_ = false;
  status_ = "saved ";
  status_ += path_;
}

std::string EditorModel::autosave_path() const {
  namespace fs = std::filesystem;
  const fs::path p(path_);
  fs::path stem = p.stem();
  if (p.extension() != ".yaml" && p.extension() != ".yml") stem = p.filename();
  std::string name = stem.string();
  name += ".autosave.yaml";
  return (p.parent_path() / name).string();
}

std::string EditorModel::autosave() {
  const std::string target = autosave_path();
  save_scene_file(scene_, target);
  status_ = "unsaved edits saved to ";
  status_ += target;
  return target;
}

// ----------------------------------------------------------------- camera

void EditorModel::set_camera(const Vec2& center, double scale) {
  scale_ = std::clamp(scale, kMinScale, kMaxScale);
  center_ = center;
  const double hw = 0.5 * image_.width / scale_, hh = 0.5 * image_.height / scale_;
  camera_ = Camera(
      WorldRect{center_.x() - hw, center_.y() - hh, center_.x() + hw, center_.y() + hh}, image_, 0);
}

void EditorModel::fit_view() {
  const WorldRect r = scene_view_rect(scene_);
  // Leave room for the status line at the bottom: fit into the image less a
  // 32-pixel band top and bottom, centred.
  const Camera fit(r, cv::Size(image_.width, std::max(1, image_.height - 64)), 16);
  set_camera(Vec2(0.5 * (r.xmin + r.xmax), 0.5 * (r.ymin + r.ymax)), fit.scale());
}

void EditorModel::pan_pixels(double dx, double dy) {
  set_camera(Vec2(center_.x() - dx / scale_, center_.y() + dy / scale_), scale_);
}

void EditorModel::zoom_at(const cv::Point2d& pixel, double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) return;
  const Vec2 w = camera_.to_world(pixel);
  const double s = std::clamp(scale_ * factor, kMinScale, kMaxScale);
  set_camera(Vec2(w + (center_ - w) * (scale_ / s)), s);
}

// ---------------------------------------------------------------- pacing

void EditorModel::faster() {
  for (double s : kSpeeds)
    if (s > speed_ + 1e-9) {
      speed_ = s;
      break;
    }
  step_debt_ = 0;
}

void EditorModel::slower() {
  for (auto it = kSpeeds.rbegin(); it != kSpeeds.rend(); ++it)
    if (*it < speed_ - 1e-9) {
      speed_ = *it;
      break;
    }
  step_debt_ = 0;
}

int EditorModel::steps_for(double wall_dt, int max_steps) {
  const double dt = scene_.time.dt;
  if (!(dt > 0) || !(wall_dt > 0)) return 0;
  step_debt_ += std::min(wall_dt, 0.25) * speed_ / dt;
  const double whole = std::floor(step_debt_ + 1e-9);
  if (whole > max_steps) {
    step_debt_ = 0;
    return max_steps;
  }
  step_debt_ = std::max(0.0, step_debt_ - whole);
  return static_cast<int>(whole);
}

}  // namespace formsim::ui
