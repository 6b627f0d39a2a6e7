#include "formsim/ui/video.hpp"

#include "formsim/io/atomic_file.hpp"

#include <opencv2/core/utils/logger.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <stdexcept>

namespace formsim::ui {

namespace {

// OpenCV logs every failed encoder probe; silence it while probing.
class QuietOpenCv {
 public:
  QuietOpenCv() : saved_(cv::utils::logging::getLogLevel()) {
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  }
  ~QuietOpenCv() { cv::utils::logging::setLogLevel(saved_); }
  QuietOpenCv(const QuietOpenCv&) = delete;
  QuietOpenCv& operator=(const QuietOpenCv&) = delete;

 private:
  cv::utils::logging::LogLevel saved_;
};

}  // namespace

VideoSink::VideoSink(std::string target, cv::Size size, double fps)
    : target_(std::move(target)), size_(size), fps_(fps) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2)
    throw std::invalid_argument("video size must be positive and even, got " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  if (!(fps > 0)) throw std::invalid_argument("video fps must be positive");
  temp_ = temp_path_for(target_);
  QuietOpenCv quiet;
  for (const char* code : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(code[0], code[1], code[2], code[3]);
    try {
      if (writer_.open(temp_, cv::CAP_FFMPEG, fourcc, fps_, size_, true) && writer_.isOpened()) {
        fourcc_ = code;
        return;
      }
    } catch (const cv::Exception&) {
    }
    writer_.release();
    discard_temp_file(temp_);
  }
  throw OutputError("cannot open video writer for " + target_ + " (tried avc1, mp4v)");
}

VideoSink::~VideoSink() {
  if (!done_) {
    writer_.release();
    discard_temp_file(temp_);
  }
}

void VideoSink::write(const cv::Mat& bgr) {
  if (done_) throw std::logic_error("VideoSink::write after finish()");
  if (bgr.size() != size_ || bgr.type() != CV_8UC3)
    throw std::invalid_argument("VideoSink::write: frame must be " + std::to_string(size_.width) +
                                "x" + std::to_string(size_.height) + " BGR");
  writer_.write(bgr);
  ++frames_;
}

namespace {

// An MP4 is a sequence of boxes (32-bit big-endian size, 4-character type).
// A whole one has a 'moov' box and boxes that end exactly at the end of file;
// a write cut short by a full disk has neither.
bool complete_mp4(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
  std::uint64_t at = 0;
  bool moov = false;
  while (at + 8 <= size) {
    unsigned char h[16];
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(h), 8)) return false;
    std::uint64_t box = (std::uint64_t{h[0]} << 24) | (std::uint64_t{h[1]} << 16) |
                        (std::uint64_t{h[2]} << 8) | h[3];
    if (box == 1) {  // 64-bit size follows the type
      if (!in.read(reinterpret_cast<char*>(h + 8), 8)) return false;
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    }
    if (box < 8) return false;  // 0 ("to end of file") is never written by a finished muxer
    moov = moov || std::string(reinterpret_cast<char*>(h + 4), 4) == "moov";
    at += box;
  }
  return moov && at == size;
}

}  // namespace

void VideoSink::finish() {
  if (done_) return;
  done_ = true;
  writer_.release();
  // cv::VideoWriter reports no write errors (a full disk included): check the
  // finished file is a whole MP4 before the rename.
  if (!complete_mp4(temp_)) {
    discard_temp_file(temp_);
    std::string msg = "cannot write ";
    msg.append(target_).append(": the video came out incomplete (is the disk full?)");
    throw OutputError(msg);
  }
  commit_temp_file(temp_, target_);
}

VideoRecorder::VideoRecorder(const Simulation& sim, const std::string& target, cv::Size size,
                             const Theme& theme, double fps)
    : renderer_(sim.scene(), size, theme), sink_(target, size, fps) {
  renderer_.set_planner_name(sim.planner_name());
  emit(sim.frame());
}

void VideoRecorder::after_step(const Simulation&, const Frame& frame) {
  renderer_.accumulate(frame);
  emit(frame);
}

void VideoRecorder::emit(const Frame& frame) {
  // Frame k belongs to the first step with time >= k / fps; a step longer
  // than a video frame repeats the image so the video keeps real time.
  const double fps = sink_.fps();
  bool drawn = false;
  while (frame.time + 1e-9 >= static_cast<double>(next_frame_) / fps) {
    if (!drawn) {
      renderer_.draw(frame, image_);
      drawn = true;
    }
    sink_.write(image_);
    ++next_frame_;
  }
}

}  // namespace formsim::ui
