#include "formsim/ui/video.hpp"

#include "formsim/io/atomic_file.hpp"

#include "encode_thread.hpp"
#include "mp4_encoder.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace formsim::ui {

VideoSink::VideoSink(std::string target, cv::Size size, double fps)
    : target_(std::move(target)), size_(size), fps_(fps) {
  if (size.width <= 0 || size.height <= 0 || size.width % 2 || size.height % 2)
    throw std::invalid_argument("video size must be positive and even, got " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  if (!(fps > 0)) throw std::invalid_argument("video fps must be positive");
  temp_ = temp_path_for(target_);
  std::unique_ptr<Mp4Encoder> encoder;
  const Mp4Codec* used = nullptr;
  std::string h264_missing, last_error;
  for (const Mp4Codec* codec : {&kH264, &kMpeg4}) {
    try {
      encoder = open_mp4(temp_, size_.width, size_.height, fps_, *codec);
      used = codec;
      break;
    } catch (const Mp4Error& e) {
      discard_temp_file(temp_);
      if (codec == &kH264) h264_missing = e.what();
      last_error = e.what();
      // The reason names the hidden temporary file; the user knows the target.
      for (auto at = last_error.find(temp_); at != std::string::npos; at = last_error.find(temp_))
        last_error.replace(at, temp_.size(), target_);
    }
  }
  if (!encoder) {
    std::string msg = "cannot open video writer for ";
    msg.append(target_).append(" (tried avc1, mp4v): ").append(last_error);
    throw OutputError(msg);
  }
  fourcc_ = used->fourcc;
  encoder_ = used->encoder;
  if (used->preset) encoder_.append(" ").append(used->preset);
  if (used != &kH264)
    std::cerr << "formsim: note: " << h264_missing << "; writing " << target_
              << " as MPEG-4 part 2 (mp4v) instead of H.264\n";
  try {
    pipe_ = std::make_unique<EncodeThread>(std::move(encoder), size_);
  } catch (...) {
    discard_temp_file(temp_);
    throw;
  }
}

VideoSink::~VideoSink() {
  if (!done_) {
    pipe_.reset();  // stops the encoder thread and closes the file
    discard_temp_file(temp_);
  }
}

void VideoSink::write(const cv::Mat& bgr) {
  if (done_) throw std::logic_error("VideoSink::write after finish()");
  if (bgr.size() != size_ || bgr.type() != CV_8UC3)
    throw std::invalid_argument("VideoSink::write: frame must be " + std::to_string(size_.width) +
                                "x" + std::to_string(size_.height) + " BGR");
  pipe_->push(bgr);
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
  auto fail = [this](const std::string& why) {
    pipe_.reset();
    discard_temp_file(temp_);
    std::string msg = "cannot write ";
    msg.append(target_).append(": ").append(why);
    return OutputError(msg);
  };
  try {
    pipe_->finish();
  } catch (const Mp4Error& e) {
    throw fail(e.what());
  }
  pipe_.reset();
  // libavformat reports write errors, but a short write it missed must not
  // become the target either: check the file is a whole MP4 before the rename.
  if (!complete_mp4(temp_)) {
    discard_temp_file(temp_);
    std::string msg = "cannot write ";
    msg.append(target_).append(": the video came out incomplete (is the disk full?)");
    throw OutputError(msg);
  }
  commit_temp_file(temp_, target_);
}

VideoRecorder::VideoRecorder(const Simulation& sim, const std::string& target, cv::Size size,
                             const Theme& theme, double fps, const RenderOptions& options)
    : renderer_(sim.scene(), size, theme), sink_(target, size, fps) {
  renderer_.set_options(options);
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
