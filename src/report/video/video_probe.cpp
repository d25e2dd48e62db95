#include "report/video/video_probe.h"

#include <cstdlib>
#include <map>
#include <sstream>

#include "core/error.h"
#include "report/video/subprocess.h"

namespace skinbot::report::video {

VideoInfo probeVideo(const std::filesystem::path& path) {
  const ProgramResult r =
      runProgram({"ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                  "stream=codec_name,pix_fmt,width,height,nb_frames,avg_frame_rate,duration:"
                  "format=duration",
                  "-of", "flat", path.string()});
  if (!r.launched) throwIo("probeVideo('" + path.string() + "'): ffprobe not found on PATH");
  if (r.exit_code != 0)
    throwIo("probeVideo('" + path.string() + "'): ffprobe failed (exit code " +
            std::to_string(r.exit_code) + "): " + r.err);
  // Lines look like: streams.stream.0.codec_name="h264" or format.duration="5.000000".
  std::map<std::string, std::string> kv;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string value = line.substr(eq + 1);
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
      value = value.substr(1, value.size() - 2);
    kv[line.substr(0, eq)] = value;
  }
  const std::string s = "streams.stream.0.";
  if (!kv.count(s + "codec_name"))
    throwIo("probeVideo('" + path.string() + "'): no video stream found");
  const auto num = [&](const std::string& key, double fallback) {
    auto it = kv.find(key);
    if (it == kv.end() || it->second == "N/A" || it->second.empty()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    return end == it->second.c_str() ? fallback : v;
  };
  VideoInfo info;
  info.codec_name = kv[s + "codec_name"];
  info.pix_fmt = kv[s + "pix_fmt"];
  info.width = static_cast<int>(num(s + "width", 0));
  info.height = static_cast<int>(num(s + "height", 0));
  info.nb_frames = static_cast<long>(num(s + "nb_frames", -1));
  info.duration_s = num(s + "duration", num("format.duration", 0.0));
  const std::string rate = kv[s + "avg_frame_rate"];  // "30/1"
  const size_t slash = rate.find('/');
  if (slash != std::string::npos) {
    const double a = std::atof(rate.substr(0, slash).c_str());
    const double b = std::atof(rate.substr(slash + 1).c_str());
    if (b > 0) info.fps = a / b;
  }
  return info;
}

}  // namespace skinbot::report::video
