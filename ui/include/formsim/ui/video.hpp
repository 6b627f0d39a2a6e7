// MP4 output: H.264 through libavcodec/libavformat on a temporary file beside
// the target, committed atomically by finish(), discarded otherwise. Frames
// are encoded on a thread of the sink's own, so the caller draws frame N+1
// while frame N is encoded.
#pragma once

#include "formsim/sim/simulation.hpp"
#include "formsim/ui/renderer.hpp"

#include <opencv2/core.hpp>

#include <memory>
#include <string>

namespace formsim::ui {

class EncodeThread;  // private to formsim_ui (ui/src/encode_thread.hpp)

class VideoSink {
 public:
  // Opens TARGET's temporary twin with libx264 ('avc1', yuv420p); without
  // libx264, with MPEG-4 part 2 ('mp4v'), saying so in one line on stderr.
  // Throws OutputError "cannot open video writer for TARGET (tried avc1, mp4v)".
  // Width and height must be even (H.264 4:2:0); throws std::invalid_argument.
  // FORMSIM_VIDEO_HIDE_ENCODERS=libx264,mpeg4 (any subset) makes those
  // encoders count as missing, for tests.
  VideoSink(std::string target, cv::Size size, double fps = 30);
  ~VideoSink();  // without finish(): closes and removes the temporary file
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  // Queues a copy of the frame (size() x CV_8UC3) for the encoder thread;
  // waits only while the encoder is a few frames behind. An encoder or disk
  // error is not thrown here but by finish().
  void write(const cv::Mat& bgr);
  // Encodes what is queued, finishes the MP4, checks it is whole and renames
  // it over the target. Throws OutputError (one line naming the target).
  // Further writes are errors.
  void finish();

  int frames_written() const { return frames_; }
  const std::string& fourcc() const { return fourcc_; }    // "avc1" or "mp4v"
  const std::string& encoder() const { return encoder_; }  // e.g. "libx264 ultrafast"
  const std::string& target() const { return target_; }
  const std::string& temp_path() const { return temp_; }
  cv::Size size() const { return size_; }
  double fps() const { return fps_; }

 private:
  std::string target_;
  std::string temp_;
  std::string fourcc_;
  std::string encoder_;
  cv::Size size_;
  double fps_;
  std::unique_ptr<EncodeThread> pipe_;  // the encoder, its thread and frame queue
  int frames_ = 0;
  bool done_ = false;
};

// Attach to a Simulation to record a video: frame k is drawn at the first
// step whose time >= k / fps (frame 0 is the initial state, drawn at
// construction), so a run of T simulated seconds gives about T * fps frames.
class VideoRecorder : public StepObserver {
 public:
  VideoRecorder(const Simulation& sim, const std::string& target, cv::Size size, const Theme& theme,
                double fps = 30, const RenderOptions& options = {});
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
