// One MP4 file written through libavcodec/libavformat/libswscale directly:
// BGR frames in, yuv420p H.264 (libx264) or MPEG-4 part 2 out. Synchronous;
// VideoSink runs it on a thread of its own. Private to formsim_ui and its
// MP4 module.
//
// Why not cv::VideoWriter: OpenCV 4.6 encodes H.264 with libx264's default
// "medium" preset and offers no way to choose another (opencv/opencv#24570),
// and it reports no write errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace formsim::ui {

struct Mp4Codec {
  const char* encoder;  // libavcodec encoder name
  const char* fourcc;   // the MP4 sample entry it writes
  const char* preset;   // libx264 preset, or nullptr for a non-x264 encoder
};

// H.264 through libx264; its preset is chosen, with the figures, in mp4_module.cpp.
extern const Mp4Codec kH264;
// libavcodec's own MPEG-4 part 2 encoder: the fallback when libx264 is missing.
extern const Mp4Codec kMpeg4;

class Mp4Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One open MP4 file. The libav implementation lives in a module of its own
// (ui/mp4, libformsim_mp4.so), loaded on the first open_mp4(): libavcodec
// and its ~110 codec libraries cost a formsim process about 0.08 s at
// startup, which a headless run or a test must not pay.
class Mp4Encoder {
 public:
  virtual ~Mp4Encoder() = default;
  // One width x height BGR frame, rows `stride` bytes apart. Throws Mp4Error
  // on an encoder or write error (a full disk shows up here or in finish()).
  virtual void encode(const std::uint8_t* bgr, std::size_t stride) = 0;
  // Drains the encoder, writes the MP4 index ('moov') and closes the file.
  // Throws Mp4Error. Call once; the encoder is spent after it.
  virtual void finish() = 0;
};

// Opens the encoder, then creates PATH and writes the MP4 header. Throws
// Mp4Error saying why (module or encoder missing, encoder hidden, file not
// created). PATH may exist (created) after a throw; the caller removes it.
std::unique_ptr<Mp4Encoder> open_mp4(const std::string& path, int width, int height, double fps,
                                     const Mp4Codec& codec);

// The module's entry point, found by dlsym under this (unmangled) name; it
// returns a new encoder or throws Mp4Error like open_mp4.
using OpenMp4Fn = Mp4Encoder*(const char* path, int width, int height, double fps,
                              const Mp4Codec* codec);
inline constexpr const char* kOpenMp4Symbol = "formsim_open_mp4";

}  // namespace formsim::ui
