// MP4 output: a cv::VideoWriter on a temporary file beside the target,
// committed atomically by finish(), discarded otherwise.
#pragma once

#include "formsim/sim/simulation.hpp"
#include "formsim/ui/renderer.hpp"

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <memory>
#include <string>

namespace formsim::ui {

class VideoSink {
 public:
  // Opens TARGET's temporary twin, trying fourcc 'avc1' (H.264) then 'mp4v'.
  // Throws OutputError "cannot open video writer for TARGET (tried avc1, mp4v)".
  // Width and height must be even (H.264 4:2:0); throws std::invalid_argument.
  VideoSink(std::string target, cv::Size size, double fps = 30);
  ~VideoSink();  // without finish(): closes and removes the temporary file
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  void write(const cv::Mat& bgr);  // must be size() x CV_8UC3
  // Closes the writer and renames the temporary file over the target.
  // Throws OutputError. Further writes are errors.
  void finish();

  int frames_written() const { return frames_; }
  const std::string& fourcc() const { return fourcc_; }
  const std::string& target() const { return target_; }
  const std::string& temp_path() const { return temp_; }
  cv::Size size() const { return size_; }
  double fps() const { return fps_; }

 private:
  std::string target_;
  std::string temp_;
  std::string fourcc_;
  cv::Size size_;
  double fps_;
  cv::VideoWriter writer_;
  int frames_ = 0;
  bool done_ = false;
};

// Attach to a Simulation to record a video: frame k is drawn at the first
// step whose time >= k / fps (frame 0 is the initial state, drawn at
// construction), so a run of T simulated seconds gives about T * fps frames.
class VideoRecorder : public StepObserver {
 public:
  VideoRecorder(const Simulation& sim, const std::string& target, cv::Size size,
                const Theme& theme, double fps = 30);
  void after_step(const Simulation& sim, const Frame& frame) override;
  void finish() { sink_.finish(); }

  Renderer& renderer() { return renderer_; }
  const VideoSink& sink() const { return sink_; }

 private:
  void emit(const Frame& frame);
  Renderer renderer_;
  VideoSink sink_;
  cv::Mat image_;
  long next_frame_ = 0;
};

}  // namespace formsim::ui
