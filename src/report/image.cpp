#include "report/image.h"

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/input_limits.h"

namespace skinbot::report {

void writePng(const std::filesystem::path& path, const Image& image) {
  if (image.empty()) throwInternal("writePng: empty image for '" + path.string() + "'");
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6}))
    throwIo("cannot encode PNG for '" + path.string() + "'");
  io::writeFileAtomic(path,
                      std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

namespace {

unsigned be16(const std::string& b, size_t at) {
  return (static_cast<unsigned char>(b[at]) << 8) | static_cast<unsigned char>(b[at + 1]);
}
std::uint64_t be32(const std::string& b, size_t at) {
  return (static_cast<std::uint64_t>(be16(b, at)) << 16) | be16(b, at + 2);
}

/// Width and height from a PNG's IHDR or a JPEG's first SOF segment, read before the decoder
/// sees the file: libpng and libjpeg allocate the whole raster from the header, so a 300-byte
/// file declaring 100000 x 100000 pixels would take 30 GB. Anything else is refused.
std::pair<std::uint64_t, std::uint64_t> declaredSize(const std::string& b,
                                                     const std::string& name) {
  static const char kPng[] = "\x89PNG\r\n\x1a\n";
  if (b.size() >= 8 && b.compare(0, 8, kPng, 8) == 0) {
    if (b.size() < 24 || b.compare(12, 4, "IHDR") != 0)
      throwIo("cannot read image '" + name + "': PNG without an IHDR header chunk");
    return {be32(b, 16), be32(b, 20)};
  }
  if (b.size() >= 3 && static_cast<unsigned char>(b[0]) == 0xFF &&
      static_cast<unsigned char>(b[1]) == 0xD8) {
    size_t at = 2;
    while (at + 4 <= b.size()) {
      if (static_cast<unsigned char>(b[at]) != 0xFF) break;
      const unsigned m = static_cast<unsigned char>(b[at + 1]);
      if (m == 0xFF) {  // fill byte
        ++at;
        continue;
      }
      if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) {  // markers without a length
        at += 2;
        continue;
      }
      const unsigned len = be16(b, at + 2);
      const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
      if (sof && at + 9 <= b.size()) return {be16(b, at + 7), be16(b, at + 5)};
      if (len < 2) break;
      at += 2 + len;
    }
    throwIo("cannot read image '" + name + "': JPEG without a frame header (SOF) giving its size");
  }
  throwIo("cannot read image '" + name + "': not a PNG or JPEG file");
}

}  // namespace

Image readImage(const std::filesystem::path& path) {
  const std::string bytes = io::readFileWithin(path, io::kMaxInputBytes);
  const auto [w, h] = declaredSize(bytes, path.string());
  if (w == 0 || h == 0)
    throwIo("cannot read image '" + path.string() + "': its header declares " + std::to_string(w) +
            " x " + std::to_string(h) + " pixels");
  io::checkLimit(io::kMaxImagePixels, w * h, "image '" + path.string() + "'");
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  cv::Mat m;
  try {
    m = cv::imdecode(raw, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throwIo("cannot read image '" + path.string() + "': " + e.what());
  }
  if (m.empty()) throwIo("cannot read image '" + path.string() + "' (missing or not an image)");
  cv::Mat rgb;
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  Image img(rgb.cols, rgb.rows);
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(img.at(0, y), rgb.ptr<uchar>(y), static_cast<size_t>(rgb.cols) * 3);
  return img;
}

}  // namespace skinbot::report
