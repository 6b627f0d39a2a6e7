// Finds and loads the MP4 module (libformsim_mp4.so, ui/mp4) on the first
// video, and opens encoders through it. The module stays loaded for the
// life of the process: its code backs every encoder it made.
#include "mp4_encoder.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

namespace formsim::ui {

// x264 preset, measured on the 300 paper frames at 1280x720, CRF 23 (the
// ffmpeg program, one thread, on a loaded 2-core machine; SSIM against the
// drawn frames in yuv420p):
//   medium (OpenCV's)  334 kB  SSIM 0.9979
//   veryfast           295 kB  SSIM 0.9965  22 ms CPU per frame
//   superfast          847 kB  SSIM 0.9982  12 ms
//   ultrafast         1586 kB  SSIM 0.9984   8 ms
// Flat-shaded drawings look the same in all of them; ultrafast costs a
// third of veryfast and its files stay small (the 60 s paper video at 30
// frames/s: 5.9 MB, against 1.0 MB).
const Mp4Codec kH264{"libx264", "avc1", "ultrafast"};
const Mp4Codec kMpeg4{"mpeg4", "mp4v", nullptr};

namespace {

constexpr const char* kModuleName = "libformsim_mp4.so";

// Where the module may be: $FORMSIM_MP4_MODULE alone when it is set, or else
// beside the running program (an installed formsim), then where this build put it.
std::vector<std::string> module_candidates() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("FORMSIM_MP4_MODULE"); env && *env) return {env};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((exe.parent_path() / kModuleName).string());
#ifdef FORMSIM_MP4_MODULE_PATH
  out.emplace_back(FORMSIM_MP4_MODULE_PATH);
#endif
  return out;
}

struct Module {
  OpenMp4Fn* open = nullptr;
  std::string error;  // why it could not be loaded
};

const Module& module() {
  static Module m;
  static std::once_flag once;
  std::call_once(once, [] {
    std::string tried;
    for (const std::string& path : module_candidates()) {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) {
        tried.append(tried.empty() ? "" : ", ").append(path);
        continue;
      }
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        m.error = std::string("cannot load the MP4 module: ") + dlerror();
        return;
      }
      m.open = reinterpret_cast<OpenMp4Fn*>(dlsym(handle, kOpenMp4Symbol));
      if (!m.open) m.error = "the MP4 module " + path + " has no " + kOpenMp4Symbol;
      return;
    }
    m.error = std::string("the MP4 module ") + kModuleName + " is missing (looked for " + tried +
              "; set FORMSIM_MP4_MODULE to its path)";
  });
  return m;
}

}  // namespace

std::unique_ptr<Mp4Encoder> open_mp4(const std::string& path, int width, int height, double fps,
                                     const Mp4Codec& codec) {
  const Module& m = module();
  if (!m.open) throw Mp4Error(m.error);
  return std::unique_ptr<Mp4Encoder>(m.open(path.c_str(), width, height, fps, &codec));
}

}  // namespace formsim::ui
