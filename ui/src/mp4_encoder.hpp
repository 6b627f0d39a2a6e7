// One MP4 file written through libavcodec/libavformat/libswscale directly:
// BGR frames in, yuv420p H.264 (libx264) or MPEG-4 part 2 out. Synchronous;
// VideoSink runs it on a thread of its own. Private to formsim_ui.
//
// Why not cv::VideoWriter: OpenCV 4.6 encodes H.264 with libx264's default
// "medium" preset and offers no way to choose another (opencv/opencv#24570),
// and it reports no write errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

struct AVCodecContext;
struct AVFormatContext;
struct AVFrame;
struct AVPacket;
struct AVStream;
struct SwsContext;

namespace formsim::ui {

struct Mp4Codec {
  const char* encoder;  // libavcodec encoder name
  const char* fourcc;   // the MP4 sample entry it writes
  const char* preset;   // libx264 preset, or nullptr for a non-x264 encoder
};

// H.264 through libx264; its preset is chosen, with the figures, in mp4_encoder.cpp.
extern const Mp4Codec kH264;
// libavcodec's own MPEG-4 part 2 encoder: the fallback when libx264 is missing.
extern const Mp4Codec kMpeg4;

class Mp4Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Mp4Encoder {
 public:
  // Opens the encoder, then creates PATH and writes the MP4 header.
  // Throws Mp4Error saying why (encoder missing or hidden, file not created).
  // PATH may exist (created) after a throw; the caller removes it.
  Mp4Encoder(const std::string& path, int width, int height, double fps, const Mp4Codec& codec);
  ~Mp4Encoder();
  Mp4Encoder(const Mp4Encoder&) = delete;
  Mp4Encoder& operator=(const Mp4Encoder&) = delete;

  // One width x height BGR frame, rows `stride` bytes apart. Throws Mp4Error
  // on an encoder or write error (a full disk shows up here or in finish()).
  void encode(const std::uint8_t* bgr, std::size_t stride);
  // Drains the encoder, writes the MP4 index ('moov') and closes the file.
  // Throws Mp4Error. Call once; the encoder is spent after it.
  void finish();

  const Mp4Codec& codec() const { return codec_; }

 private:
  void open(double fps);
  void drain();
  void release() noexcept;

  std::string path_;
  Mp4Codec codec_;
  int width_, height_;
  AVFormatContext* format_ = nullptr;
  AVCodecContext* context_ = nullptr;
  AVStream* stream_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  SwsContext* to_yuv_ = nullptr;
  std::int64_t next_pts_ = 0;
};

// Whether the environment variable FORMSIM_VIDEO_HIDE_ENCODERS (a comma-
// separated list of libavcodec encoder names) lists `encoder`. A hidden
// encoder is reported missing, so tests can play a libavcodec built without
// libx264 (or without any usable encoder).
bool encoder_hidden(const char* encoder);

}  // namespace formsim::ui
