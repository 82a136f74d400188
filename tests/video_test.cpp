// Videos from `forage render --video`: decoded here with libavformat and
// libavcodec (frame count, size, every packet decodable), the first frame is
// the still of the same moment, and bad options are refused. Also the
// still's layout at any width.
#include <sys/wait.h>
#include <unistd.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "sim/arena_picture.hpp"
#include "sim/strategy.hpp"

namespace forage::sim {
namespace {

namespace fs = std::filesystem;

const std::string kShort = " --set duration=600 --seed 4";

struct Output {
  int status = -1;
  std::string text;
};

Output forage(const std::string& arguments) {
  const fs::path log = fs::temp_directory_path() / ("forage_video_test_" + std::to_string(::getpid()) + ".log");
  const int raw = std::system((std::string(FORAGE_BINARY) + " " + arguments + " > " + log.string() + " 2>&1").c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_whole_file(log.string())};
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("forage_video_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

struct Decoded {
  int frames = 0;
  int width = 0, height = 0;
  int errors = 0;
  std::vector<std::uint8_t> first;  // the first frame as BGR0
};

// Decodes every frame of a video file with libavformat/libavcodec.
Decoded decode(const std::string& path) {
  Decoded decoded;
  AVFormatContext* input = nullptr;
  if (avformat_open_input(&input, path.c_str(), nullptr, nullptr) < 0) return {0, 0, 0, 1, {}};
  std::unique_ptr<AVFormatContext*, void (*)(AVFormatContext**)> close_input(&input, avformat_close_input);
  if (avformat_find_stream_info(input, nullptr) < 0) return {0, 0, 0, 1, {}};
  const int stream = av_find_best_stream(input, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (stream < 0) return {0, 0, 0, 1, {}};
  const AVCodec* codec = avcodec_find_decoder(input->streams[stream]->codecpar->codec_id);
  AVCodecContext* decoder = avcodec_alloc_context3(codec);
  std::unique_ptr<AVCodecContext*, void (*)(AVCodecContext**)> free_decoder(&decoder, avcodec_free_context);
  avcodec_parameters_to_context(decoder, input->streams[stream]->codecpar);
  if (avcodec_open2(decoder, codec, nullptr) < 0) return {0, 0, 0, 1, {}};
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(decoder, frame) == 0) {
      if (decoded.frames == 0) {
        decoded.width = frame->width, decoded.height = frame->height;
        decoded.first.assign(std::size_t(frame->width) * std::size_t(frame->height) * 4, 0);
        SwsContext* scaler = sws_getContext(frame->width, frame->height, AVPixelFormat(frame->format), frame->width,
                                            frame->height, AV_PIX_FMT_BGR0, SWS_BILINEAR, nullptr, nullptr, nullptr);
        uint8_t* target[1] = {decoded.first.data()};
        const int stride[1] = {frame->width * 4};
        sws_scale(scaler, frame->data, frame->linesize, 0, frame->height, target, stride);
        sws_freeContext(scaler);
      }
      ++decoded.frames;
    }
  };
  while (av_read_frame(input, packet) >= 0) {
    if (packet->stream_index == stream && avcodec_send_packet(decoder, packet) < 0) ++decoded.errors;
    av_packet_unref(packet);
    receive();
  }
  avcodec_send_packet(decoder, nullptr);
  receive();
  av_frame_free(&frame);
  av_packet_free(&packet);
  return decoded;
}

// Mean absolute difference per channel between a decoded frame and a PNG.
double difference_from_png(const Decoded& video, const std::string& png) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> still(
      cairo_image_surface_create_from_png(png.c_str()), cairo_surface_destroy);
  EXPECT_EQ(cairo_image_surface_get_width(still.get()), video.width);
  EXPECT_EQ(cairo_image_surface_get_height(still.get()), video.height);
  if (cairo_image_surface_get_width(still.get()) != video.width) return 1e9;
  const unsigned char* data = cairo_image_surface_get_data(still.get());
  const int stride = cairo_image_surface_get_stride(still.get());
  double total = 0;
  for (int y = 0; y < video.height; ++y)
    for (int x = 0; x < video.width; ++x)
      for (int c = 0; c < 3; ++c)
        total += std::abs(int(data[y * stride + 4 * x + c]) - int(video.first[std::size_t(y * video.width + x) * 4 + c]));
  return total / (3.0 * video.width * video.height);
}

PictureSize size_for(int pixels, RobotColouring colouring = RobotColouring::state) {
  return picture_size({pixels, "", colouring});
}

TEST(Video, Mp4GifWebmDecodeWithTheirFrameCountAndSize) {
  const fs::path dir = scratch();
  for (const std::string extension : {"mp4", "gif", "webm"}) {
    SCOPED_TRACE(extension);
    const fs::path video = dir / ("run." + extension);
    fs::remove(video);
    const auto out = forage("render CPFA_c -d clustered" + kShort + " --pixels 320 --fps 10 --speed 60 --from 60 --to 300 --video " +
                            video.string());
    ASSERT_EQ(out.status, 0) << out.text;
    const Decoded decoded = decode(video.string());
    EXPECT_EQ(decoded.errors, 0);
    EXPECT_EQ(decoded.frames, (300 - 60) * 10 / 60 + 1);  // a frame every 6 simulated seconds, both ends included
    EXPECT_EQ(decoded.width, size_for(320).width);
    EXPECT_EQ(decoded.height, size_for(320).height);
    EXPECT_FALSE(fs::exists(video.string() + ".tmp-" + std::to_string(::getpid())));
  }
}

// Issue 33, cut 10: an MP4's index (the moov box) came after its frames (mdat),
// so a browser had to load the whole file before playing it.
TEST(Video, AnMp4HasItsIndexBeforeItsFrames) {
  const fs::path video = scratch() / "streamed.mp4";
  fs::remove(video);
  const auto out = forage("render CPFA_c -d clustered" + kShort + " --pixels 200 --fps 5 --speed 60 --to 120 --video " +
                          video.string());
  ASSERT_EQ(out.status, 0) << out.text;
  // The top-level boxes in order: each is a 32-bit big-endian size, then its 4-letter type.
  std::ifstream file(video, std::ios::binary);
  std::vector<std::string> boxes;
  for (unsigned char header[8]; file.read(reinterpret_cast<char*>(header), 8);) {
    const std::uint64_t size = (std::uint64_t{header[0]} << 24) | (header[1] << 16) | (header[2] << 8) | header[3];
    boxes.emplace_back(reinterpret_cast<char*>(header + 4), 4);
    if (size < 8) break;  // 0 (to the end) or 1 (a 64-bit size): not written by this muxer for a short video
    file.seekg(static_cast<std::streamoff>(size - 8), std::ios::cur);
  }
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov"), mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin());
}

// Issue 33, cut 10: the GIF's fixed 3-3-2 palette turned the arena's grey
// borders olive; greys stay grey.
TEST(Video, AGifKeepsTheStillsGreysGrey) {
  const fs::path dir = scratch();
  const std::string common = "render CPFA_c -d clustered" + kShort + " --pixels 320";
  ASSERT_EQ(forage(common + " --from 120 --to 120 --video " + (dir / "one.gif").string()).status, 0);
  ASSERT_EQ(forage(common + " --at 120 --out " + (dir / "at120.png").string()).status, 0);
  const Decoded decoded = decode((dir / "one.gif").string());
  ASSERT_EQ(decoded.frames, 1);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> still(
      cairo_image_surface_create_from_png((dir / "at120.png").string().c_str()), cairo_surface_destroy);
  ASSERT_EQ(cairo_image_surface_get_width(still.get()), decoded.width);
  const unsigned char* data = cairo_image_surface_get_data(still.get());
  const int stride = cairo_image_surface_get_stride(still.get());
  int greys = 0, kept = 0;
  for (int y = 0; y < decoded.height; ++y)
    for (int x = 0; x < decoded.width; ++x) {
      const unsigned char* p = data + y * stride + 4 * x;
      if (p[0] != p[1] || p[1] != p[2] || p[0] < 20 || p[0] > 235) continue;  // a grey, not black or white
      ++greys;
      const std::uint8_t* q = &decoded.first[std::size_t(y * decoded.width + x) * 4];
      const int low = std::min({q[0], q[1], q[2]}), high = std::max({q[0], q[1], q[2]});
      if (high - low <= 4 && std::abs(q[0] - p[0]) <= 12) ++kept;
    }
  ASSERT_GT(greys, 100) << "the still has no grey to test";
  EXPECT_GE(kept, greys * 99 / 100) << kept << " of " << greys << " grey pixels stayed grey";
}

// The first frame is the still at --from: same drawing code (the mp4 is lossy).
TEST(Video, FramesAreTheStillsDrawing) {
  const fs::path dir = scratch();
  const std::string common = "render adma -d clustered" + kShort + " --pixels 400";
  ASSERT_EQ(forage(common + " --fps 5 --speed 100 --from 300 --to 320 --video " + (dir / "still.mp4").string()).status, 0);
  ASSERT_EQ(forage(common + " --at 300 --out " + (dir / "at300.png").string()).status, 0);
  ASSERT_EQ(forage(common + " --at 30 --out " + (dir / "at30.png").string()).status, 0);
  const Decoded decoded = decode((dir / "still.mp4").string());
  ASSERT_GT(decoded.frames, 0);
  const double same = difference_from_png(decoded, (dir / "at300.png").string());
  const double other = difference_from_png(decoded, (dir / "at30.png").string());
  EXPECT_LT(same, 3.0);
  EXPECT_GT(other, same * 1.5) << "a different moment must look different";
}

TEST(Video, BadOptionsAreRefusedAndNothingIsWritten) {
  const fs::path dir = scratch();
  const fs::path avi = dir / "run.avi", mp4 = dir / "refused.mp4";
  fs::remove(avi);
  fs::remove(mp4);
  auto out = forage("render CPFA_u -d uniform" + kShort + " --video " + avi.string());
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find(".mp4, .webm or .gif"), std::string::npos) << out.text;
  out = forage("render CPFA_u -d uniform" + kShort + " --from 300 --to 100 --video " + mp4.string());
  EXPECT_EQ(out.status, 2) << out.text;
  out = forage("render CPFA_u -d uniform" + kShort + " --to 700 --video " + mp4.string());
  EXPECT_EQ(out.status, 2) << out.text;
  out = forage("render CPFA_u -d uniform" + kShort + " --video " + mp4.string() + " --out " + (dir / "x.png").string());
  EXPECT_EQ(out.status, 2) << out.text;
  out = forage("render CPFA_u -d uniform" + kShort + " --colour strategy --out " + (dir / "x.png").string());
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_FALSE(fs::exists(avi));
  EXPECT_FALSE(fs::exists(mp4));
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

struct Image {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface{nullptr, cairo_surface_destroy};
  int width() const { return cairo_image_surface_get_width(surface.get()); }
  int height() const { return cairo_image_surface_get_height(surface.get()); }
  std::uint32_t at(int x, int y) const {
    const auto* row = cairo_image_surface_get_data(surface.get()) + y * cairo_image_surface_get_stride(surface.get());
    return reinterpret_cast<const std::uint32_t*>(row)[x] & 0xffffff;
  }
  // Pixels that are not white in the rectangle.
  int inked(int x0, int y0, int x1, int y1) const {
    int count = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) count += at(x, y) != 0xffffff;
    return count;
  }
};

Image load_png(const std::string& path) {
  Image image;
  image.surface.reset(cairo_image_surface_create_from_png(path.c_str()));
  return image;
}

// The legend (every element, the nest included) fits at any width: nothing
// touches the right or bottom edge, and narrower images get more legend rows.
TEST(Still, LegendFitsAnyWidth) {
  const fs::path dir = scratch();
  int previous_rows_height = 1 << 30;
  for (const int pixels : {200, 333, 600, 1000, 1600}) {
    SCOPED_TRACE(pixels);
    const std::string png = (dir / ("still" + std::to_string(pixels) + ".png")).string();
    const auto out = forage("render adma -d clustered" + kShort + " --at 400 --pixels " + std::to_string(pixels) + " --out " + png);
    ASSERT_EQ(out.status, 0) << out.text;
    const Image image = load_png(png);
    ASSERT_EQ(image.width(), size_for(pixels, RobotColouring::strategy).width);
    ASSERT_EQ(image.height(), size_for(pixels, RobotColouring::strategy).height);
    const int edge = std::max(2, pixels / 200);
    EXPECT_EQ(image.inked(image.width() - edge, 0, image.width(), image.height()), 0) << "something runs off the right edge";
    EXPECT_EQ(image.inked(0, image.height() - edge, image.width(), image.height()), 0) << "something runs off the bottom";
    const int band = image.height() - image.width();  // title and legend
    EXPECT_GT(image.inked(0, image.height() - band / 2, image.width(), image.height()), 0) << "no legend drawn";
    EXPECT_LE(band * 1000 / pixels, previous_rows_height) << "the legend takes relatively more room when narrow";
    previous_rows_height = band * 1000 / pixels;
  }
}

TEST(Still, AdmaStrategyColouringDiffersFromState) {
  const fs::path dir = scratch();
  const std::string common = "render adma -d clustered" + kShort + " --at 400 --pixels 400 --out ";
  ASSERT_EQ(forage(common + (dir / "strategy.png").string() + " --colour strategy").status, 0);
  ASSERT_EQ(forage(common + (dir / "state.png").string() + " --colour state").status, 0);
  const Image strategy = load_png((dir / "strategy.png").string()), state = load_png((dir / "state.png").string());
  int differing = 0;
  const int height = std::min(strategy.height(), state.height());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < strategy.width(); ++x) differing += strategy.at(x, y) != state.at(x, y);
  EXPECT_GT(differing, 100);
}

}  // namespace
}  // namespace forage::sim
