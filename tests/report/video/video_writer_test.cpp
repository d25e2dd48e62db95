// Video writer: H.264 / yuv420p MP4 with faststart, odd sizes padded, size checks.
#include "report/video/video_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "report/image.h"
#include "report/video/subprocess.h"
#include "report/video/video_probe.h"

namespace skinbot::report::video {
namespace {
namespace fs = std::filesystem;

/// Gives each test a fresh scratch directory under the system temp dir and removes it after.
class VideoWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("skinbot_video_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path testDir(const std::string& name) {
    const fs::path d = root_ / name;
    fs::create_directories(d);
    return d;
  }
  fs::path root_;
};

/// Sets an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// Types of the top-level MP4 boxes in file order.
std::vector<std::string> topLevelBoxes(const fs::path& path) {
  const std::string bytes = io::readFile(path);
  std::vector<std::string> types;
  size_t pos = 0;
  while (pos + 8 <= bytes.size()) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    std::uint64_t size = (std::uint64_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
    types.emplace_back(bytes.data() + pos + 4, 4);
    if (size == 1 && pos + 16 <= bytes.size()) {  // 64-bit size follows the type
      size = 0;
      for (int i = 0; i < 8; ++i) size = (size << 8) | p[8 + i];
    } else if (size == 0) {
      break;  // box extends to the end of the file
    }
    if (size < 8) break;
    pos += size;
  }
  return types;
}

/// A flat frame with a moving block, so the encoder has real but cheap motion to code.
Image movingFrame(int w, int h, int t) {
  Image img(w, h, 0);
  for (size_t i = 0; i < img.rgb.size(); i += 3) {
    img.rgb[i] = 40;
    img.rgb[i + 1] = 90;
    img.rgb[i + 2] = 140;
  }
  const int size = std::max(4, h / 6), x0 = (8 * t) % std::max(1, w - size), y0 = h / 3;
  for (int y = y0; y < std::min(h, y0 + size); ++y)
    for (int x = x0; x < x0 + size; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = 230, p[1] = 200, p[2] = 60;
    }
  return img;
}

TEST_F(VideoWriterTest, WritesH264Yuv420pWithFaststart) {
  const fs::path out = testDir("h264") / "clip.mp4";
  VideoWriter writer;
  writer.open(out, 1280, 720, 30.0);
  EXPECT_EQ(writer.fourcc(), "avc1");
  for (int t = 0; t < 150; ++t) writer.addFrame(movingFrame(1280, 720, t));
  EXPECT_EQ(writer.frameCount(), 150);
  writer.close();
  EXPECT_FALSE(writer.isOpen());
  ASSERT_TRUE(fs::exists(out));
  // No temporaries are left next to it.
  int files = 0;
  for (const auto& e : fs::directory_iterator(out.parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);

  const VideoInfo info = probeVideo(out);
  EXPECT_EQ(info.codec_name, "h264");
  EXPECT_EQ(info.pix_fmt, "yuv420p");
  EXPECT_EQ(info.width, 1280);
  EXPECT_EQ(info.height, 720);
  EXPECT_EQ(info.nb_frames, 150);
  EXPECT_NEAR(info.duration_s, 5.0, 0.05);
  EXPECT_NEAR(info.fps, 30.0, 1e-6);

  const std::vector<std::string> boxes = topLevelBoxes(out);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << "'moov' must precede 'mdat'";
}

TEST_F(VideoWriterTest, OddSizeIsPaddedToEvenNotCropped) {
  const fs::path dir = testDir("odd");
  const fs::path out = dir / "odd.mp4";
  // Grey frame whose last column is red and last row blue: both must survive encoding.
  Image frame(101, 77, 128);
  for (int y = 0; y < 77; ++y) {
    std::uint8_t* p = frame.at(100, y);
    p[0] = 255, p[1] = 0, p[2] = 0;
  }
  for (int x = 0; x < 100; ++x) {
    std::uint8_t* p = frame.at(x, 76);
    p[0] = 0, p[1] = 0, p[2] = 255;
  }
  VideoWriter writer;
  writer.open(out, 101, 77, 10.0);
  for (int t = 0; t < 10; ++t) writer.addFrame(frame);
  writer.close();
  const VideoInfo info = probeVideo(out);
  EXPECT_EQ(info.width, 102);
  EXPECT_EQ(info.height, 78);
  EXPECT_EQ(info.nb_frames, 10);

  // Decode the first frame with the ffmpeg command line and look at the edges.
  const fs::path png = dir / "frame0.png";
  const ProgramResult r = runProgram({"ffmpeg", "-nostdin", "-y", "-v", "error", "-i", out.string(),
                                      "-frames:v", "1", png.string()});
  ASSERT_TRUE(r.launched);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image decoded = readImage(png);
  ASSERT_EQ(decoded.width, 102);
  ASSERT_EQ(decoded.height, 78);
  const std::uint8_t* red = decoded.at(101, 30);  // padding column repeats the red column
  EXPECT_GT(red[0], 180);
  EXPECT_LT(red[1], 90);
  const std::uint8_t* blue = decoded.at(40, 77);  // padding row repeats the blue row
  EXPECT_GT(blue[2], 180);
  EXPECT_LT(blue[0], 90);
  const std::uint8_t* grey = decoded.at(40, 30);
  EXPECT_NEAR(grey[0], 128, 6);
  EXPECT_NEAR(grey[1], 128, 6);
}

TEST_F(VideoWriterTest, RejectsWrongFrameSizesAndEmptyVideos) {
  const fs::path dir = testDir("errors");
  VideoWriter writer;
  writer.open(dir / "a.mp4", 64, 48, 25.0);
  try {
    writer.addFrame(Image(64, 50));
    FAIL() << "expected an Error for a 64x50 frame";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("expected 64x48"), std::string::npos) << e.what();
  }
  EXPECT_THROW(writer.open(dir / "b.mp4", 64, 48, 25.0), Error);  // already open
  EXPECT_THROW(writer.close(), Error);                            // no frames were added
  EXPECT_FALSE(fs::exists(dir / "a.mp4"));
  EXPECT_TRUE(fs::is_empty(dir));

  VideoWriter other;
  EXPECT_THROW(other.open(dir / "c.avi", 64, 48, 25.0), Error);
  EXPECT_THROW(other.open(dir / "c.mp4", 64, 48, 0.0), Error);
  EXPECT_THROW(other.addFrame(Image(64, 48)), Error);
  EXPECT_THROW(probeVideo(dir / "missing.mp4"), Error);
}

TEST_F(VideoWriterTest, WithoutFfmpegKeepsThePlayableFile) {
  const fs::path out = testDir("no_ffmpeg") / "plain.mp4";
  {
    const ScopedEnv no_path("PATH", "/nonexistent-skinbot-test-dir");  // ffmpeg cannot be found
    VideoWriter writer;
    writer.open(out, 64, 48, 10.0);
    for (int t = 0; t < 10; ++t) writer.addFrame(movingFrame(64, 48, t));
    writer.close();
  }
  ASSERT_TRUE(fs::exists(out));
  int files = 0;
  for (const auto& e : fs::directory_iterator(out.parent_path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  const VideoInfo info = probeVideo(out);
  EXPECT_EQ(info.codec_name, "h264");
  EXPECT_EQ(info.nb_frames, 10);
}

TEST_F(VideoWriterTest, DestructorFinishesTheFile) {
  const fs::path out = testDir("dtor") / "d.mp4";
  {
    VideoWriter writer;
    writer.open(out, 32, 32, 5.0);
    for (int t = 0; t < 5; ++t) writer.addFrame(movingFrame(32, 32, t));
  }
  EXPECT_EQ(probeVideo(out).nb_frames, 5);
}

}  // namespace
}  // namespace skinbot::report::video
