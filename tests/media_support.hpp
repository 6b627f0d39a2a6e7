// Reading back what formsim wrote, without OpenCV's imgcodecs or videoio
// (their ~200 libraries would cost every test process a quarter second at
// startup): PNGs through libpng, videos through ffprobe, an independent
// decoder of the MP4 files formsim writes.
#pragma once

#include "test_support.hpp"

#include <png.h>
#include <opencv2/core.hpp>

#include <cstdio>
#include <sstream>
#include <string>

namespace formsim::test {

// A BGR image, or an empty Mat when the file is not a readable PNG.
inline cv::Mat read_png(const fs::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
  image.format = PNG_FORMAT_BGR;
  cv::Mat img(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC3);
  if (!png_image_finish_read(&image, nullptr, img.data, static_cast<png_int_32>(img.step[0]),
                             nullptr)) {
    png_image_free(&image);
    return {};
  }
  return img;
}

struct VideoFacts {
  std::string codec;  // as FFmpeg names it: "h264", "mpeg4"
  int width = 0, height = 0;
  double fps = 0;
  int frames = 0;  // decoded
  bool operator==(const VideoFacts& o) const {
    return codec == o.codec && width == o.width && height == o.height &&
           std::abs(fps - o.fps) < 1e-6 && frames == o.frames;
  }
  friend std::ostream& operator<<(std::ostream& os, const VideoFacts& v) {
    return os << v.codec << " " << v.width << "x" << v.height << " " << v.fps << " fps, "
              << v.frames << " frames";
  }
};

// ffprobe decodes every frame (-count_frames); empty facts when it cannot.
inline VideoFacts read_video(const fs::path& path) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,r_frame_rate,nb_read_frames -of "
      "default=noprint_wrappers=1 " +
      quote(path.string()) + " 2>/dev/null";
  VideoFacts v;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return v;
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  ::pclose(p);
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "codec_name")
      v.codec = value;
    else if (key == "width")
      v.width = std::stoi(value);
    else if (key == "height")
      v.height = std::stoi(value);
    else if (key == "nb_read_frames")
      v.frames = std::stoi(value);
    else if (key == "r_frame_rate") {
      const auto slash = value.find('/');
      const double num = std::stod(value.substr(0, slash));
      const double den = slash == std::string::npos ? 1.0 : std::stod(value.substr(slash + 1));
      v.fps = den > 0 ? num / den : 0;
    }
  }
  return v;
}

}  // namespace formsim::test
