// PNG files through libpng directly rather than OpenCV's imgcodecs: imgcodecs
// drags ~120 shared libraries (GDCM, HEIF, OpenEXR, ...) into every formsim
// process and costs about 0.13 s at startup, more than a headless paper run.
#include "formsim/io/atomic_file.hpp"
#include "formsim/ui/plot.hpp"

#include <png.h>

#include <string>

namespace formsim::ui {

void write_png(const std::string& path, const cv::Mat& img) {
  auto fail = [&](const std::string& why) {
    throw OutputError("cannot encode " + path + " as PNG: " + why);
  };
  if (img.empty() || img.depth() != CV_8U ||
      (img.channels() != 1 && img.channels() != 3 && img.channels() != 4))
    fail("not an 8-bit image with 1, 3 or 4 channels");
  // libpng's simplified API: no setjmp, errors come back in image.message.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(img.cols);
  image.height = static_cast<png_uint_32>(img.rows);
  image.format = img.channels() == 1   ? PNG_FORMAT_GRAY
                 : img.channels() == 3 ? PNG_FORMAT_BGR  // OpenCV keeps BGR(A)
                                       : PNG_FORMAT_BGRA;
  const auto stride = static_cast<png_int_32>(img.step[0] / img.elemSize1());
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, img.data, stride, nullptr))
    fail(image.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, img.data, stride, nullptr))
    fail(image.message);
  bytes.resize(size);
  write_file_atomic(path, bytes);
}

}  // namespace formsim::ui
