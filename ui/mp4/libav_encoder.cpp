// The MP4 module (libformsim_mp4.so): Mp4Encoder through libavcodec,
// libavformat and libswscale. formsim_ui loads it with dlopen on the first
// video (mp4_module.cpp), so only video runs pay for libav's libraries.
#include "mp4_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

#include <cstdlib>
#include <mutex>
#include <string_view>

namespace formsim::ui {

namespace {

std::string av_text(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

Mp4Error error(const std::string& what, int code) {
  std::string msg = what;
  msg.append(": ").append(av_text(code));
  return Mp4Error(msg);
}

// libav* log to stderr by default (x264 prints its statistics on close);
// formsim reports failures itself, in one line.
void quiet_libav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_QUIET); });
}

// Whether the environment variable FORMSIM_VIDEO_HIDE_ENCODERS (a comma-
// separated list of libavcodec encoder names) lists `encoder`. A hidden
// encoder is reported missing, so tests can play a libavcodec built without
// libx264 (or without any usable encoder).
bool encoder_hidden(const char* encoder) {
  const char* env = std::getenv("FORMSIM_VIDEO_HIDE_ENCODERS");
  if (!env) return false;
  std::string_view list(env);
  const std::string_view name(encoder);
  while (!list.empty()) {
    const auto comma = list.find(',');
    if (list.substr(0, comma) == name) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

class LibavEncoder final : public Mp4Encoder {
 public:
  LibavEncoder(const std::string& path, int width, int height, double fps, const Mp4Codec& codec);
  ~LibavEncoder() override;
  LibavEncoder(const LibavEncoder&) = delete;
  LibavEncoder& operator=(const LibavEncoder&) = delete;
  void encode(const std::uint8_t* bgr, std::size_t stride) override;
  void finish() override;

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

LibavEncoder::LibavEncoder(const std::string& path, int width, int height, double fps,
                           const Mp4Codec& codec)
    : path_(path), codec_(codec), width_(width), height_(height) {
  quiet_libav();
  try {
    open(fps);
  } catch (...) {
    release();
    throw;
  }
}

LibavEncoder::~LibavEncoder() { release(); }

void LibavEncoder::open(double fps) {
  std::string name = codec_.encoder;
  if (encoder_hidden(codec_.encoder))
    throw Mp4Error(name.append(" is hidden by FORMSIM_VIDEO_HIDE_ENCODERS"));
  const AVCodec* encoder = avcodec_find_encoder_by_name(codec_.encoder);
  if (!encoder) throw Mp4Error(name.append(" is not in this libavcodec"));

  int rc = avformat_alloc_output_context2(&format_, nullptr, "mp4", path_.c_str());
  if (rc < 0 || !format_) throw error("cannot set up the MP4 muxer", rc);
  stream_ = avformat_new_stream(format_, nullptr);
  context_ = avcodec_alloc_context3(encoder);
  frame_ = av_frame_alloc();
  packet_ = av_packet_alloc();
  if (!stream_ || !context_ || !frame_ || !packet_) throw Mp4Error("out of memory");

  // 30 -> 30/1, 29.97 -> 30000/1001: frame k has pts k in 1/fps units.
  const AVRational rate = av_d2q(fps, 1 << 16);
  context_->width = width_;
  context_->height = height_;
  context_->pix_fmt = AV_PIX_FMT_YUV420P;
  context_->time_base = av_inv_q(rate);
  context_->framerate = rate;
  // Converted with BT.709 below and tagged so: players read untagged HD video
  // as BT.709, and a BT.601 conversion would shift every colour slightly.
  context_->color_range = AVCOL_RANGE_MPEG;
  context_->colorspace = AVCOL_SPC_BT709;
  context_->color_primaries = AVCOL_PRI_BT709;
  context_->color_trc = AVCOL_TRC_BT709;
  context_->thread_count = 0;  // the encoder picks (x264: 1.5 frame threads per core)
  if (format_->oformat->flags & AVFMT_GLOBALHEADER) context_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* options = nullptr;
  if (codec_.preset) {
    av_dict_set(&options, "preset", codec_.preset, 0);
    av_dict_set(&options, "crf", "23", 0);  // x264's default quality, as OpenCV uses
  } else {
    context_->flags |= AV_CODEC_FLAG_QSCALE;  // constant quality, no bitrate guess
    context_->global_quality = FF_QP2LAMBDA * 4;
  }
  rc = avcodec_open2(context_, encoder, &options);
  av_dict_free(&options);
  if (rc < 0) throw error(name.append(" would not open"), rc);

  rc = avcodec_parameters_from_context(stream_->codecpar, context_);
  if (rc < 0) throw error("cannot set up the MP4 stream", rc);
  stream_->time_base = context_->time_base;
  stream_->avg_frame_rate = rate;

  frame_->format = AV_PIX_FMT_YUV420P;
  frame_->width = width_;
  frame_->height = height_;
  rc = av_frame_get_buffer(frame_, 0);
  if (rc < 0) throw error("cannot allocate a video frame", rc);
  to_yuv_ = sws_getContext(width_, height_, AV_PIX_FMT_BGR24, width_, height_, AV_PIX_FMT_YUV420P,
                           SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!to_yuv_) throw Mp4Error("cannot set up the BGR to YUV conversion");
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  // Source: full-range RGB; destination: limited ("MPEG") range, as tagged.
  if (sws_setColorspaceDetails(to_yuv_, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0)
    throw Mp4Error("cannot set up the BT.709 conversion");

  rc = avio_open(&format_->pb, path_.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) throw error("cannot create " + path_, rc);
  rc = avformat_write_header(format_, nullptr);
  if (rc < 0) throw error("cannot write the MP4 header", rc);
}

void LibavEncoder::encode(const std::uint8_t* bgr, std::size_t stride) {
  // The encoder may still hold the previous frame's buffer (x264 copies its
  // input, other encoders need not): get one it does not share.
  int rc = av_frame_make_writable(frame_);
  if (rc < 0) throw error("cannot allocate a video frame", rc);
  const std::uint8_t* const src[1] = {bgr};
  const int src_stride[1] = {static_cast<int>(stride)};
  sws_scale(to_yuv_, src, src_stride, 0, height_, frame_->data, frame_->linesize);
  frame_->pts = next_pts_++;
  rc = avcodec_send_frame(context_, frame_);
  if (rc < 0) throw error("encoding failed", rc);
  drain();
}

void LibavEncoder::drain() {
  for (;;) {
    int rc = avcodec_receive_packet(context_, packet_);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
    if (rc < 0) throw error("encoding failed", rc);
    // Every frame lasts 1/fps; the muxer takes the last sample's duration
    // from its packet, so the file plays n / fps seconds.
    if (packet_->duration <= 0) packet_->duration = 1;
    av_packet_rescale_ts(packet_, context_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    rc = av_interleaved_write_frame(format_, packet_);  // takes the packet's data
    if (rc < 0) throw error("write failed", rc);
    if (format_->pb->error < 0) throw error("write failed", format_->pb->error);
  }
}

void LibavEncoder::finish() {
  int rc = avcodec_send_frame(context_, nullptr);  // end of stream: flush delayed frames
  if (rc < 0) throw error("encoding failed", rc);
  drain();
  rc = av_write_trailer(format_);
  if (rc < 0) throw error("write failed", rc);
  if (format_->pb->error < 0) throw error("write failed", format_->pb->error);
  rc = avio_closep(&format_->pb);
  if (rc < 0) throw error("write failed", rc);
}

void LibavEncoder::release() noexcept {
  if (format_ && format_->pb) avio_closep(&format_->pb);
  avformat_free_context(format_);  // frees stream_ too
  format_ = nullptr;
  stream_ = nullptr;
  avcodec_free_context(&context_);
  av_frame_free(&frame_);
  av_packet_free(&packet_);
  sws_freeContext(to_yuv_);
  to_yuv_ = nullptr;
}

}  // namespace

}  // namespace formsim::ui

extern "C" __attribute__((visibility("default"))) formsim::ui::Mp4Encoder* formsim_open_mp4(
    const char* path, int width, int height, double fps, const formsim::ui::Mp4Codec* codec) {
  return new formsim::ui::LibavEncoder(path, width, height, fps, *codec);
}
