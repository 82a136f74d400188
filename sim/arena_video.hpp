#pragma once
// Videos of a run: frames drawn by the picture code (sim/arena_picture.hpp)
// and encoded with Debian's FFmpeg libraries (libavcodec, libavformat,
// libswscale) in-process: H.264 in .mp4, VP8 in .webm, or an animated .gif.
#include <cstdint>
#include <string>

#include "sim/arena_picture.hpp"
#include "sim/world.hpp"

namespace forage::sim {

struct VideoOptions {
  int fps = 30;
  double speed = 60.0;  // simulated seconds per video second
  double from = 0.0;    // simulated seconds
  double to = -1.0;     // simulated seconds; < 0: the scenario's end
};

struct VideoSummary {
  std::int64_t frames = 0;
  int width = 0, height = 0;
  double last_time = 0.0;  // simulated seconds of the last frame
};

// The container and codec for a file name: "mp4", "webm" or "gif"; empty for
// anything else.
std::string video_format_for(const std::string& path);

// Runs `world` (which must not have passed options.from) through
// [from, to], drawing a frame every speed / fps simulated seconds, and writes
// the video atomically. Throws std::runtime_error naming the path on failure.
VideoSummary write_arena_video(World& world, const std::string& path, const PictureOptions& picture,
                               const VideoOptions& options);

}  // namespace forage::sim
