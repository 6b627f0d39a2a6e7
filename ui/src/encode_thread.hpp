// Runs an Mp4Encoder on a thread of its own behind a queue of a few frames,
// so the caller draws frame N+1 while frame N is converted and encoded and
// a video costs about max(draw, encode) per frame rather than their sum.
// One producer thread; private to formsim_ui.
#pragma once

#include "mp4_encoder.hpp"

#include <opencv2/core.hpp>

#include <array>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace formsim::ui {

class EncodeThread {
 public:
  EncodeThread(std::unique_ptr<Mp4Encoder> encoder, cv::Size size);
  ~EncodeThread();  // drops the queued frames and stops; the file is left unfinished
  EncodeThread(const EncodeThread&) = delete;
  EncodeThread& operator=(const EncodeThread&) = delete;

  // Copies a size x CV_8UC3 frame into a free slot, waiting while all slots
  // are queued. After an encoder error frames are dropped (finish() throws).
  void push(const cv::Mat& bgr);
  // Encodes the queued frames and finishes the file. Throws Mp4Error with the
  // first error of any frame.
  void finish();

 private:
  void run();

  // Three slots: one being encoded, one ready, one being filled; more only
  // buffer a burst, and the encoder is the slower side anyway.
  static constexpr int kSlots = 3;
  std::unique_ptr<Mp4Encoder> encoder_;
  std::array<cv::Mat, kSlots> slots_;
  int head_ = 0;   // next slot to encode
  int count_ = 0;  // slots queued, from head_
  bool closing_ = false;
  bool abort_ = false;
  std::optional<std::string> error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace formsim::ui
