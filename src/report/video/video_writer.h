#pragma once
/// MP4 (H.264, yuv420p) video output for reports. Frames go through OpenCV's FFmpeg writer
/// into a temporary file, which the ffmpeg command line then remuxes with "+faststart" (the
/// 'moov' index before the media data, so browsers and PDF viewers can start playing at once)
/// and which is renamed into place only when complete.
#include <filesystem>
#include <memory>
#include <string>

#include "report/image.h"

namespace skinbot::report::video {

class VideoWriter {
 public:
  VideoWriter();
  /// Closes an open video; errors are logged (log::error), not thrown. Call close() to see them.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Starts a video at `path` (extension ".mp4"; parent directories are created).
  ///   width, height  frame size in pixels (>= 1 each); odd sizes are encoded padded to the
  ///                  next even size by repeating the last column/row (never cropped)
  ///   fps            frames per second, in (0, 240]
  /// Encodes H.264 ('avc1'); if that encoder cannot be opened falls back to MPEG-4 part 2
  /// ('mp4v') with a log::warn. Throws Error(kBadInput) for bad arguments or when already
  /// open, Error(kIo) when no encoder can write the file.
  void open(const std::filesystem::path& path, int width, int height, double fps);

  /// Appends one frame. Throws Error(kBadInput) unless frame is exactly width x height (as
  /// given to open), Error(kInternal) when not open.
  void addFrame(const Image& frame);

  /// Finishes the file: flushes the encoder, remuxes with ffmpeg (-c copy -movflags +faststart)
  /// and renames the result over `path`. Without an ffmpeg on PATH the encoder's file is kept
  /// as is (not faststart) with a log::warn. Throws Error(kIo) when ffmpeg fails or no frame
  /// was added (no file is left behind then). No-op when not open.
  void close();

  [[nodiscard]] bool isOpen() const;
  /// Frames added since open().
  [[nodiscard]] int frameCount() const;
  /// "avc1" or "mp4v" once open (empty before).
  [[nodiscard]] std::string fourcc() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::report::video
