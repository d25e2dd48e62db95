#include "report/video/video_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "core/error.h"
#include "core/log.h"
#include "io/atomic_file.h"
#include "report/video/subprocess.h"

namespace skinbot::report::video {
namespace fs = std::filesystem;

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  fs::path path;                      // final output
  fs::path encoded;                   // what OpenCV writes
  int width = 0, height = 0;          // frame size accepted by addFrame
  int enc_width = 0, enc_height = 0;  // even size actually encoded
  int frames = 0;
  std::string fourcc;
  bool open = false;
  cv::Mat bgr, padded;

  void discard() {
    if (writer.isOpened()) writer.release();
    std::error_code ec;
    if (!encoded.empty()) fs::remove(encoded, ec);
    open = false;
  }
};

VideoWriter::VideoWriter() : impl_(std::make_unique<Impl>()) {}

VideoWriter::~VideoWriter() {
  if (!impl_->open) return;
  try {
    close();
  } catch (const std::exception& e) {
    log::error(std::string("VideoWriter: closing '") + impl_->path.string() +
               "' failed: " + e.what());
    impl_->discard();
  }
}

void VideoWriter::open(const fs::path& path, int width, int height, double fps) {
  Impl& d = *impl_;
  if (d.open)
    throwBadInput("VideoWriter::open('" + path.string() + "'): still writing '" + d.path.string() +
                  "' (call close() first)");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".mp4")
    throwBadInput("VideoWriter::open: '" + path.string() + "' must have the extension .mp4");
  if (width < 1 || height < 1)
    throwBadInput("VideoWriter::open('" + path.string() + "'): frame size must be >= 1x1, got " +
                  std::to_string(width) + "x" + std::to_string(height));
  if (!(fps > 0.0 && fps <= 240.0))
    throwBadInput("VideoWriter::open('" + path.string() + "'): fps must be in (0, 240], got " +
                  std::to_string(fps));
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec)
    throwIo("VideoWriter: cannot create directory '" + path.parent_path().string() +
            "': " + ec.message());

  d.path = path;
  d.encoded = path;
  d.encoded.replace_filename(path.stem().string() + ".enc-" + std::to_string(::getpid()) + ".mp4");
  d.width = width;
  d.height = height;
  d.enc_width = width + (width & 1);
  d.enc_height = height + (height & 1);
  d.frames = 0;
  const cv::Size size(d.enc_width, d.enc_height);
  if (d.writer.open(d.encoded.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                    fps, size, true)) {
    d.fourcc = "avc1";
  } else {
    log::warn("VideoWriter: the H.264 ('avc1') encoder is unavailable for '" + path.string() +
              "'; falling back to MPEG-4 part 2 ('mp4v')");
    if (!d.writer.open(d.encoded.string(), cv::CAP_FFMPEG,
                       cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, size, true)) {
      fs::remove(d.encoded, ec);
      throwIo("VideoWriter: cannot open a video encoder ('avc1' or 'mp4v') writing '" +
              d.encoded.string() + "'");
    }
    d.fourcc = "mp4v";
  }
  d.open = true;
}

void VideoWriter::addFrame(const Image& frame) {
  Impl& d = *impl_;
  if (!d.open) throwInternal("VideoWriter::addFrame called without an open video");
  if (frame.width != d.width || frame.height != d.height ||
      frame.rgb.size() != static_cast<size_t>(frame.width) * frame.height * 3)
    throwBadInput("VideoWriter::addFrame('" + d.path.string() + "'): frame " +
                  std::to_string(d.frames) + " is " + std::to_string(frame.width) + "x" +
                  std::to_string(frame.height) + ", expected " + std::to_string(d.width) + "x" +
                  std::to_string(d.height));
  const cv::Mat rgb(frame.height, frame.width, CV_8UC3,
                    const_cast<std::uint8_t*>(frame.rgb.data()));
  cv::cvtColor(rgb, d.bgr, cv::COLOR_RGB2BGR);
  if (d.enc_width != d.width || d.enc_height != d.height) {
    // Pad odd sizes to even by repeating the last column/row (the encoder would crop them).
    cv::copyMakeBorder(d.bgr, d.padded, 0, d.enc_height - d.height, 0, d.enc_width - d.width,
                       cv::BORDER_REPLICATE);
    d.writer.write(d.padded);
  } else {
    d.writer.write(d.bgr);
  }
  ++d.frames;
}

void VideoWriter::close() {
  Impl& d = *impl_;
  if (!d.open) return;
  d.writer.release();
  d.open = false;
  std::error_code ec;
  if (d.frames == 0) {
    fs::remove(d.encoded, ec);
    throwIo("VideoWriter: no frames were added to '" + d.path.string() + "'");
  }
  if (!fs::exists(d.encoded))
    throwIo("VideoWriter: the encoder wrote no file for '" + d.path.string() + "'");
  bool have_ffmpeg = true;
  try {
    io::writeViaTempFile(d.path, [&](const fs::path& tmp) {
      const ProgramResult r =
          runProgram({"ffmpeg", "-nostdin", "-y", "-v", "error", "-i", d.encoded.string(), "-c",
                      "copy", "-movflags", "+faststart", tmp.string()});
      if (!r.launched) {
        have_ffmpeg = false;
        // Keep the encoder's file: it plays, it just is not faststart.
        fs::rename(d.encoded, tmp);
        return;
      }
      if (r.exit_code != 0)
        throwIo("VideoWriter: ffmpeg could not remux '" + d.encoded.string() + "' for '" +
                d.path.string() + "' (exit code " + std::to_string(r.exit_code) + "): " + r.err);
    });
  } catch (...) {
    fs::remove(d.encoded, ec);
    throw;
  }
  fs::remove(d.encoded, ec);
  if (!have_ffmpeg)
    log::warn("VideoWriter: ffmpeg not found on PATH; '" + d.path.string() +
              "' is not remuxed for fast start (its index comes after the frames)");
}

bool VideoWriter::isOpen() const { return impl_->open; }
int VideoWriter::frameCount() const { return impl_->frames; }
std::string VideoWriter::fourcc() const { return impl_->fourcc; }

}  // namespace skinbot::report::video
