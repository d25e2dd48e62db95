#pragma once
/// Reading a video's stream parameters with ffprobe (used by tests and report checks).
#include <filesystem>
#include <string>

namespace skinbot::report::video {

/// First video stream of a file, as ffprobe reports it.
struct VideoInfo {
  std::string codec_name;   ///< e.g. "h264", "mpeg4"
  std::string pix_fmt;      ///< e.g. "yuv420p"
  int width = 0;            ///< pixels
  int height = 0;           ///< pixels
  long nb_frames = -1;      ///< frame count from the container; -1 when not recorded
  double duration_s = 0.0;  ///< stream duration (s), else the container's
  double fps = 0.0;         ///< average frame rate (frames/s); 0 when unknown
};

/// Runs `ffprobe` on `path`. Throws Error(kIo) naming the path when ffprobe is missing, fails,
/// or the file has no video stream.
VideoInfo probeVideo(const std::filesystem::path& path);

}  // namespace skinbot::report::video
