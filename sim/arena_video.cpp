#include "sim/arena_video.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

namespace forage::sim {

namespace {

std::string av_error(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct CodecChoice {
  const char* muxer;
  AVCodecID codec;
  AVPixelFormat pixels;
};

CodecChoice codec_for(const std::string& format) {
  if (format == "mp4") return {"mp4", AV_CODEC_ID_H264, AV_PIX_FMT_YUV420P};
  if (format == "webm") return {"webm", AV_CODEC_ID_VP8, AV_PIX_FMT_YUV420P};
  return {"gif", AV_CODEC_ID_GIF, AV_PIX_FMT_PAL8};
}

// A GIF's 256 colours: the 6 x 6 x 6 cube (levels 0, 51, ..., 255) and a ramp
// of 40 greys. The fixed 3-3-2 palette (RGB8) has 4 blue levels to 8 red and
// green ones, so the arena's grey borders came out olive; here a grey pixel
// takes the nearest grey of the ramp and every other the nearest of the cube.
constexpr int kGifGreys = 40;
std::uint32_t gif_palette_colour(int index) {
  const auto argb = [](std::uint32_t r, std::uint32_t g, std::uint32_t b) { return 0xff000000u | r << 16 | g << 8 | b; };
  if (index < 216) return argb(51u * (index / 36), 51u * (index / 6 % 6), 51u * (index % 6));
  const auto grey = static_cast<std::uint32_t>(std::lround((index - 216) * 255.0 / (kGifGreys - 1)));
  return argb(grey, grey, grey);
}
std::uint8_t gif_palette_index(int blue, int green, int red) {
  const int low = std::min({red, green, blue}), high = std::max({red, green, blue});
  if (high - low <= 12)  // grey (cairo's antialiasing leaves a few levels between channels)
    return static_cast<std::uint8_t>(216 + std::lround((red + green + blue) / 3.0 * (kGifGreys - 1) / 255.0));
  const auto level = [](int channel) { return static_cast<int>(std::lround(channel / 51.0)); };
  return static_cast<std::uint8_t>(36 * level(red) + 6 * level(green) + level(blue));
}

// One open encoder writing to a temporary file, renamed over the target when
// finished (a failed or interrupted video never leaves a half-written file).
class Encoder {
 public:
  Encoder(const std::string& path, const std::string& format, int width, int height, int fps)
      : path_(path), temporary_(fmt::format("{}.tmp-{}", path, ::getpid())) {
    try {
      open(format, width, height, fps);
    } catch (...) {
      release();
      throw;
    }
  }

  ~Encoder() { release(); }
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  void add(const unsigned char* pixels, int stride) {
    check(av_frame_make_writable(frame_), "cannot write a frame");
    if (encoder_->pix_fmt == AV_PIX_FMT_PAL8) {
      add_to_palette_frame(pixels, stride);
    } else {
      const uint8_t* source[1] = {pixels};
      const int source_stride[1] = {stride};
      sws_scale(scaler_, source, source_stride, 0, encoder_->height, frame_->data, frame_->linesize);
    }
    frame_->pts = next_pts_++;
    check(avcodec_send_frame(encoder_, frame_), "cannot encode a frame");
    drain();
  }

  // cairo's B, G, R, x bytes to indices of the GIF palette.
  void add_to_palette_frame(const unsigned char* pixels, int stride) {
    auto* palette = reinterpret_cast<std::uint32_t*>(frame_->data[1]);
    for (int index = 0; index < 256; ++index) palette[index] = gif_palette_colour(index);
    for (int y = 0; y < encoder_->height; ++y) {
      const unsigned char* row = pixels + static_cast<std::ptrdiff_t>(y) * stride;
      std::uint8_t* out = frame_->data[0] + static_cast<std::ptrdiff_t>(y) * frame_->linesize[0];
      for (int x = 0; x < encoder_->width; ++x) out[x] = gif_palette_index(row[4 * x], row[4 * x + 1], row[4 * x + 2]);
    }
  }

  void finish() {
    check(avcodec_send_frame(encoder_, nullptr), "cannot flush the encoder");
    drain();
    check(av_write_trailer(muxer_), "cannot finish the file");
    check(avio_closep(&muxer_->pb), "cannot close the file");
    std::filesystem::rename(temporary_, path_);
    finished_ = true;
  }

 private:
  void open(const std::string& format, int width, int height, int fps) {
    av_log_set_level(AV_LOG_ERROR);  // the encoders' statistics are not for the user
    const CodecChoice choice = codec_for(format);
    check(avformat_alloc_output_context2(&muxer_, nullptr, choice.muxer, temporary_.c_str()), "cannot set up the muxer");
    const AVCodec* codec = avcodec_find_encoder(choice.codec);
    if (!codec) fail(fmt::format("this FFmpeg has no {} encoder", avcodec_get_name(choice.codec)));
    stream_ = avformat_new_stream(muxer_, nullptr);
    encoder_ = avcodec_alloc_context3(codec);
    if (!stream_ || !encoder_) fail("out of memory");
    encoder_->width = width;
    encoder_->height = height;
    encoder_->time_base = AVRational{1, fps};
    encoder_->framerate = AVRational{fps, 1};
    encoder_->pix_fmt = choice.pixels;
    encoder_->gop_size = 2 * fps;
    encoder_->thread_count = 0;  // as many as the codec likes
    if (choice.codec == AV_CODEC_ID_H264) {
      av_opt_set(encoder_->priv_data, "preset", "veryfast", 0);
      av_opt_set(encoder_->priv_data, "crf", "23", 0);
      encoder_->max_b_frames = 0;  // every frame decodes in order (players and frame counts agree)
    } else if (choice.codec == AV_CODEC_ID_VP8) {
      encoder_->bit_rate = 2'000'000;
      av_opt_set(encoder_->priv_data, "deadline", "realtime", 0);
      av_opt_set(encoder_->priv_data, "cpu-used", "8", 0);
    }
    if (muxer_->oformat->flags & AVFMT_GLOBALHEADER) encoder_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(encoder_, codec, nullptr), "cannot open the encoder");
    check(avcodec_parameters_from_context(stream_->codecpar, encoder_), "cannot describe the stream");
    stream_->time_base = encoder_->time_base;
    check(avio_open(&muxer_->pb, temporary_.c_str(), AVIO_FLAG_WRITE), "cannot create the file");
    // An MP4's index (moov) goes before the frames, so a browser plays it while it loads.
    AVDictionary* muxer_options = nullptr;
    if (choice.codec == AV_CODEC_ID_H264) av_dict_set(&muxer_options, "movflags", "+faststart", 0);
    const int written = avformat_write_header(muxer_, &muxer_options);
    av_dict_free(&muxer_options);
    check(written, "cannot write the header");
    frame_ = av_frame_alloc();
    packet_ = av_packet_alloc();
    if (!frame_ || !packet_) fail("out of memory");
    frame_->format = encoder_->pix_fmt;
    frame_->width = width;
    frame_->height = height;
    check(av_frame_get_buffer(frame_, 0), "cannot allocate a frame");
    if (encoder_->pix_fmt == AV_PIX_FMT_PAL8) return;  // add_to_palette_frame converts
    // cairo's RGB24 is 32-bit native-endian xRGB: B, G, R, x in memory here.
    scaler_ = sws_getContext(width, height, AV_PIX_FMT_BGR0, width, height, encoder_->pix_fmt, SWS_BILINEAR, nullptr,
                             nullptr, nullptr);
    if (!scaler_) fail("cannot set up the colour conversion");
  }

  void release() {
    sws_freeContext(scaler_);
    scaler_ = nullptr;
    av_packet_free(&packet_);
    av_frame_free(&frame_);
    avcodec_free_context(&encoder_);
    if (muxer_ && muxer_->pb) avio_closep(&muxer_->pb);
    avformat_free_context(muxer_);
    muxer_ = nullptr;
    std::error_code ignored;
    if (!finished_) std::filesystem::remove(temporary_, ignored);
  }

  void drain() {
    while (true) {
      const int status = avcodec_receive_packet(encoder_, packet_);
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
      check(status, "cannot encode a frame");
      packet_->duration = 1;  // one frame; without it mp4 cuts the last frame off its edit list
      av_packet_rescale_ts(packet_, encoder_->time_base, stream_->time_base);
      packet_->stream_index = stream_->index;
      check(av_interleaved_write_frame(muxer_, packet_), "cannot write a frame");
    }
  }
  void check(int status, const char* what) const {
    if (status < 0) fail(fmt::format("{} ({})", what, av_error(status)));
  }
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path_ + ": " + what); }

  std::string path_, temporary_;
  AVFormatContext* muxer_ = nullptr;
  AVStream* stream_ = nullptr;
  AVCodecContext* encoder_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  SwsContext* scaler_ = nullptr;
  std::int64_t next_pts_ = 0;
  bool finished_ = false;
};

}  // namespace

std::string video_format_for(const std::string& path) {
  const std::string extension = std::filesystem::path(path).extension().string();
  for (const char* format : {"mp4", "webm", "gif"})
    if (extension == std::string(".") + format) return format;
  return "";
}

VideoSummary write_arena_video(World& world, const std::string& path, const PictureOptions& picture,
                               const VideoOptions& options) {
  const std::string format = video_format_for(path);
  if (format.empty()) throw std::runtime_error(path + ": a video must end in .mp4, .webm or .gif");
  const PictureSize size = picture_size(picture);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()), cairo_destroy);
  Encoder encoder(path, format, size.width, size.height, options.fps);

  const double to = options.to < 0 ? world.scenario().duration : options.to;
  const int tps = world.scenario().ticks_per_second;
  VideoSummary summary{0, size.width, size.height, 0.0};
  // Frame k shows simulated time from + k * speed / fps (to the tick).
  for (std::int64_t k = 0;; ++k) {
    const double time = options.from + static_cast<double>(k) * options.speed / options.fps;
    if (time > to + 1e-9) break;
    world.run_until(std::llround(time * tps));
    draw_arena_picture(context.get(), world, picture);
    cairo_surface_flush(surface.get());
    encoder.add(cairo_image_surface_get_data(surface.get()), cairo_image_surface_get_stride(surface.get()));
    ++summary.frames;
    summary.last_time = world.time();
  }
  encoder.finish();
  return summary;
}

}  // namespace forage::sim
