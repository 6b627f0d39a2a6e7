// Simulating, rendering and encoding 1280x720 frames of the paper run
// (Simulation + VideoRecorder), against drawing alone and encoding the same
// pre-drawn frames alone (VideoSink). The encoder runs threads of its own:
// these use wall-clock time.
#include "bench_common.hpp"

#include "formsim/sim/simulation.hpp"
#include "formsim/ui/renderer.hpp"
#include "formsim/ui/theme.hpp"
#include "formsim/ui/video.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

namespace formsim::bench {
namespace {

const cv::Size kSize(1280, 720);

// 300 frames spread over the whole paper run (dt 0.01: every 20th step).
constexpr double kFramesPerSimSecond = 5;
const std::vector<Frame>& paper_frames() {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> out;
    Simulation sim(paper());
    const int steps = static_cast<int>(std::lround(1 / (kFramesPerSimSecond * paper().time.dt)));
    out.push_back(sim.frame());
    while (!sim.finished() && out.size() < 300) {
      for (int k = 0; k < steps && !sim.finished(); ++k) sim.step();
      out.push_back(sim.frame());
    }
    while (out.size() < 300) out.push_back(out.back());
    return out;
  }();
  return frames;
}

const ui::Theme& theme() {
  static const ui::Theme t = ui::load_default_theme();
  return t;
}

// The first n frames drawn once, for the encode-only runs.
const std::vector<cv::Mat>& drawn_frames(std::size_t n) {
  static std::vector<cv::Mat> images;
  if (images.size() < n) {
    images.clear();
    ui::Renderer r(paper(), kSize, theme());
    for (std::size_t i = 0; i < n; ++i) {
      cv::Mat img;
      r.draw(paper_frames()[i], img);
      images.push_back(img);
    }
  }
  return images;
}

// CPU time of the whole process (every thread: the encoder's too), since
// construction. Wall-clock figures follow what else the machine runs; this
// one says what a frame costs (contention still inflates it somewhat), and
// bounds an idle 2-core machine at about 2000 / (this) frames per second.
class ProcessCpu {
 public:
  ProcessCpu() : start_(now()) {}
  benchmark::Counter ms_per(double frames) const {
    return benchmark::Counter(frames > 0 ? (now() - start_) * 1e3 / frames : 0);
  }

 private:
  static double now() {
    timespec t{};
    ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double start_;
};

std::string temp_video(const char* tag) {
  return (std::filesystem::temp_directory_path() /
          ("formsim-bench-" + std::to_string(::getpid()) + "-" + tag + ".mp4"))
      .string();
}

void BM_Draw(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& frames = paper_frames();
  cv::Mat img;
  const ProcessCpu cpu;
  for (auto _ : state) {
    ui::Renderer r(paper(), kSize, theme());
    for (std::size_t i = 0; i < n; ++i) r.draw(frames[i], img);
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["cpu_ms_per_frame"] = cpu.ms_per(static_cast<double>(n * state.iterations()));
  state.counters["frames_per_s"] = rate(static_cast<double>(n * state.iterations()));
}
BENCHMARK(BM_Draw)
    ->ArgName("frames")
    ->Arg(30)
    ->Arg(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// End to end, as `formsim run --video` does it: the paper scene simulated
// with a VideoRecorder (every step accumulated, every video frame drawn and
// encoded). At 5 frames per simulated second these are the frames above.
void BM_SimDrawEncode(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const std::string path = temp_video("sim-draw-encode");
  std::string encoder;
  int written = 0;
  const ProcessCpu cpu;
  for (auto _ : state) {
    Simulation sim(paper());
    ui::VideoRecorder rec(sim, path, kSize, theme(), kFramesPerSimSecond);
    sim.add_observer(&rec);
    while (!sim.finished() && rec.sink().frames_written() < n) sim.step();
    rec.finish();
    encoder = rec.sink().encoder();
    written += rec.sink().frames_written();
  }
  std::filesystem::remove(path);
  state.SetLabel(encoder);
  // The run may end before n frames: the figures count the frames written.
  state.counters["frames"] = static_cast<double>(written) / static_cast<double>(state.iterations());
  state.counters["cpu_ms_per_frame"] = cpu.ms_per(written);
  state.counters["frames_per_s"] = rate(written);
}
BENCHMARK(BM_SimDrawEncode)
    ->ArgName("frames")
    ->Arg(30)
    ->Arg(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Encoding the same frames, drawn beforehand.
void BM_Encode(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& images = drawn_frames(n);
  const std::string path = temp_video("encode");
  std::string encoder;
  const ProcessCpu cpu;
  for (auto _ : state) {
    ui::VideoSink sink(path, kSize, kFramesPerSimSecond);
    encoder = sink.encoder();
    for (std::size_t i = 0; i < n; ++i) sink.write(images[i]);
    sink.finish();
  }
  std::filesystem::remove(path);
  state.SetLabel(encoder);
  state.counters["cpu_ms_per_frame"] = cpu.ms_per(static_cast<double>(n * state.iterations()));
  state.counters["frames_per_s"] = rate(static_cast<double>(n * state.iterations()));
}
BENCHMARK(BM_Encode)
    ->ArgName("frames")
    ->Arg(30)
    ->Arg(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What OpenCV's other MP4 codec (mp4v, MPEG-4 part 2) costs on the same frames.
void BM_EncodeOpenCvMp4v(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& images = drawn_frames(n);
  const std::string path = temp_video("mp4v");
  for (auto _ : state) {
    cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30, kSize);
    if (!w.isOpened()) {
      state.SkipWithError("mp4v writer unavailable");
      break;
    }
    for (std::size_t i = 0; i < n; ++i) w.write(images[i]);
    w.release();
  }
  std::filesystem::remove(path);
  state.counters["frames_per_s"] = rate(static_cast<double>(n * state.iterations()));
}
BENCHMARK(BM_EncodeOpenCvMp4v)
    ->ArgName("frames")
    ->Arg(30)
    ->Arg(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A peer figure, measured here: OpenCV's own H.264 writer (avc1:
// libx264 at OpenCV's preset) at 1280x720 with trivial drawing, one disk
// moving over a blank frame. It puts the end-to-end figure in proportion to
// this machine: the reference machine gave about 225 frames/s.
void BM_EncodeOpenCvH264Trivial(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const std::string path = temp_video("opencv-h264");
  cv::Mat img(kSize, CV_8UC3);
  for (auto _ : state) {
    cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), 30, kSize);
    if (!w.isOpened()) {
      state.SkipWithError("OpenCV's avc1 writer unavailable");
      break;
    }
    for (int i = 0; i < n; ++i) {
      img.setTo(cv::Scalar(255, 255, 255));
      cv::circle(img, cv::Point(100 + 3 * i, 360), 20, cv::Scalar(0, 0, 255), cv::FILLED);
      w.write(img);
    }
    w.release();
  }
  std::filesystem::remove(path);
  state.counters["frames_per_s"] = rate(static_cast<double>(n * state.iterations()));
}
BENCHMARK(BM_EncodeOpenCvH264Trivial)
    ->ArgName("frames")
    ->Arg(30)
    ->Arg(300)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Evidence for the encoder options OpenCV 4.6 cannot pass: the same frames
// piped to the ffmpeg program's libx264 at preset medium (OpenCV's, which it
// hard-codes with crf 23), veryfast and ultrafast. Skipped without ffmpeg.
void BM_EncodeFfmpegX264(benchmark::State& state) {
  static const char* presets[] = {"medium", "veryfast", "ultrafast"};
  const char* preset = presets[state.range(1)];
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& images = drawn_frames(n);
  const std::string path = temp_video(preset);
  const std::string cmd =
      "ffmpeg -nostdin -hide_banner -loglevel error -y -f rawvideo -pix_fmt bgr24 -s 1280x720 "
      "-r 30 -i - -c:v libx264 -preset " +
      std::string(preset) + " -crf 23 -pix_fmt yuv420p -movflags +faststart '" + path + "'";
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    state.SkipWithError("ffmpeg program not found");
    return;
  }
  for (auto _ : state) {
    FILE* pipe = ::popen(cmd.c_str(), "w");
    if (!pipe) {
      state.SkipWithError("popen failed");
      break;
    }
    for (std::size_t i = 0; i < n; ++i)
      std::fwrite(images[i].data, 1, images[i].total() * images[i].elemSize(), pipe);
    if (::pclose(pipe) != 0) {
      state.SkipWithError("ffmpeg failed");
      break;
    }
  }
  std::filesystem::remove(path);
  state.SetLabel(preset);
  state.counters["frames_per_s"] = rate(static_cast<double>(n * state.iterations()));
}
BENCHMARK(BM_EncodeFfmpegX264)
    ->ArgNames({"frames", "preset"})
    ->ArgsProduct({{30, 300}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace formsim::bench

BENCHMARK_MAIN();
