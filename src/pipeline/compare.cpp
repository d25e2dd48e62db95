// The comparison report: several runs' curves on shared axes, their figures with differences,
// the stress at the extreme poses side by side (PDF) and their videos side by side (MP4).
#include "pipeline/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/units.h"
#include "design/robot_spec.h"
#include "io/atomic_file.h"
#include "pipeline/commands.h"
#include "pipeline/robot_summary.h"
#include "report/format_quantity.h"
#include "report/image.h"
#include "report/pdf/pdf_writer.h"
#include "report/plot/line_plot.h"
#include "report/video/compose.h"
#include "report/video/panel_label.h"
#include "report/video/subprocess.h"
#include "report/video/video_probe.h"
#include "report/video/video_writer.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {


/// A CSV with a header row; non-numeric cells read as NaN (text cells kept in `text`).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> cols;
  std::vector<std::vector<std::string>> text;
  [[nodiscard]] int index(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
  [[nodiscard]] size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
};

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::optional<Csv> readCsv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  Csv c;
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  c.header = splitComma(line);
  c.cols.assign(c.header.size(), {});
  c.text.assign(c.header.size(), {});
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = splitComma(line);
    for (size_t i = 0; i < c.header.size(); ++i) {
      const std::string v = i < cells.size() ? cells[i] : "";
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      c.cols[i].push_back(!v.empty() && end && *end == '\0' ? d : std::nan(""));
      c.text[i].push_back(v);
    }
  }
  return c;
}

/// What one run left behind.
struct RunData {
  ComparedRun run;
  json summary;
  std::optional<Csv> frames, snaps, targets;
  std::vector<report::Image> video;
  double fps = 0;
};

/// Decodes every frame of an MP4 with ffmpeg (RGB24). Empty when it cannot be read.
std::vector<report::Image> readVideo(const fs::path& file, double* fps) {
  std::vector<report::Image> frames;
  if (!fs::exists(file)) return frames;
  report::video::VideoInfo info;
  try {
    info = report::video::probeVideo(file);
  } catch (const Error& e) {
    log::warn("comparison: cannot read '" + file.string() + "': " + e.what());
    return frames;
  }
  const auto r = report::video::runProgram({"ffmpeg", "-v", "error", "-i", file.string(), "-f",
                                            "rawvideo", "-pix_fmt", "rgb24", "pipe:1"});
  if (!r.launched || r.exit_code != 0) {
    log::warn("comparison: ffmpeg could not decode '" + file.string() + "': " + r.err);
    return frames;
  }
  const size_t bytes = static_cast<size_t>(info.width) * info.height * 3;
  for (size_t off = 0; bytes > 0 && off + bytes <= r.out.size(); off += bytes) {
    report::Image img(info.width, info.height);
    std::copy(r.out.begin() + static_cast<long>(off),
              r.out.begin() + static_cast<long>(off + bytes), img.rgb.begin());
    frames.push_back(std::move(img));
  }
  *fps = info.fps;
  return frames;
}

/// The joint whose target moves most from its first value (targets.csv), else none.
std::string keyJoint(const std::vector<RunData>& runs) {
  std::string best;
  double best_range = -1;
  for (const RunData& r : runs) {
    if (!r.targets) continue;
    for (size_t i = 0; i < r.targets->header.size(); ++i) {
      const std::string& h = r.targets->header[i];
      const std::string suffix = "_target_rad";
      if (h.size() <= suffix.size() || h.compare(h.size() - suffix.size(), suffix.size(), suffix))
        continue;
      double range = 0;
      for (double v : r.targets->cols[i])
        range = std::max(range, std::abs(v - r.targets->cols[i][0]));
      if (range > best_range) {
        best_range = range;
        best = h.substr(0, h.size() - suffix.size());
      }
    }
    if (!best.empty()) return best;
  }
  return best;
}

/// A finite series from two CSV columns (rows with NaN left out), y scaled.
report::Series series(const Csv& c, int xi, int yi, double scale, const std::string& name) {
  report::Series s;
  s.name = name;
  for (size_t k = 0; k < c.rows(); ++k)
    if (std::isfinite(c.cols[xi][k]) && std::isfinite(c.cols[yi][k])) {
      s.x.push_back(c.cols[xi][k]);
      s.y.push_back(c.cols[yi][k] * scale);
    }
  return s;
}

/// The frame with a white band above it carrying the run's label and the time.
report::Image labelled(const report::Image& frame, const std::string& label, double t_s) {
  const int band =
      2 * static_cast<int>(std::ceil(1.4 * report::video::panelTextHeight(frame.height)));
  report::Image out(frame.width, frame.height + band);
  std::copy(frame.rgb.begin(), frame.rgb.end(), out.rgb.begin() + 3L * frame.width * band);
  report::video::labelPanel(&out, label, t_s);
  return out;
}

void writeComparisonVideo(const std::vector<RunData>& runs, const fs::path& file) {
  int w = 0, h = 0;
  double fps = 0;
  size_t n = 0;
  for (const RunData& r : runs)
    if (!r.video.empty()) {
      w = std::max(w, r.video[0].width);
      h = std::max(h, r.video[0].height);
      if (fps <= 0) fps = r.fps;
      n = std::max(n, r.video.size());
    }
  if (n == 0) return;
  if (fps <= 0) fps = 25;
  const int columns = runs.size() == 4 ? 2 : static_cast<int>(std::min<size_t>(runs.size(), 3));
  report::video::VideoWriter writer;
  bool opened = false;
  // The time of frame f: the snapshot's own time (snapshots.csv) of the first run that has
  // that frame, else f / fps.
  auto frameTime = [&](size_t f) {
    for (const RunData& r : runs)
      if (r.snaps && f < r.snaps->rows() && r.snaps->index("time_s") >= 0)
        return r.snaps->cols[r.snaps->index("time_s")][f];
    return static_cast<double>(f) / fps;
  };
  Progress progress("comparison.mp4: frames", static_cast<int>(n));
  for (size_t f = 0; f < n; ++f, progress.step()) {
    const double t = frameTime(f);
    std::vector<report::Image> panels;
    for (const RunData& r : runs) {
      if (r.video.empty()) {
        panels.push_back(
            labelled(report::Image(w, h, 235), r.run.name + ": no video (" + r.run.error + ")", t));
        continue;
      }
      const bool held = f >= r.video.size();
      std::string label = r.run.name;
      if (r.summary.contains("youngs_modulus_pa") && r.summary["youngs_modulus_pa"].is_number())
        label +=
            ", E = " + report::formatQuantity(r.summary["youngs_modulus_pa"].get<double>(), "Pa");
      if (held)
        label += " (stopped: " + (r.run.error.empty() ? "no more frames" : r.run.error) + ")";
      panels.push_back(labelled(r.video[std::min(f, r.video.size() - 1)], label, t));
    }
    report::Image frame = report::video::composeGrid(panels, columns, 8);
    if (frame.width % 2 || frame.height % 2) {  // yuv420p wants even sizes
      report::Image even(frame.width + frame.width % 2, frame.height + frame.height % 2);
      for (int y = 0; y < frame.height; ++y)
        std::copy(frame.at(0, y), frame.at(0, y) + 3 * frame.width, even.at(0, y));
      frame = std::move(even);
    }
    if (!opened) {
      writer.open(file, frame.width, frame.height, fps);
      opened = true;
    }
    writer.addFrame(frame);
  }
  writer.close();
}

double columnMax(const Csv& c, int i) {
  double m = -1e300;
  for (double v : c.cols[i])
    if (std::isfinite(v)) m = std::max(m, v);
  return m;
}
double columnMin(const Csv& c, int i) {
  double m = 1e300;
  for (double v : c.cols[i])
    if (std::isfinite(v)) m = std::min(m, v);
  return m;
}

}  // namespace

std::vector<ComparedRun> runsFromDirectories(const std::vector<std::string>& dirs) {
  std::vector<ComparedRun> out;
  for (const std::string& d : dirs) {
    const fs::path p(d);
    if (!fs::is_directory(p)) throwBadInput("run directory '" + d + "' does not exist");
    ComparedRun r;
    r.dir = p;
    r.name = fs::absolute(p).lexically_normal().filename().string();
    if (r.name.empty())
      r.name = fs::absolute(p).lexically_normal().parent_path().filename().string();
    if (fs::exists(p / "error.txt")) {
      r.error = io::readFile(p / "error.txt");
      while (!r.error.empty() && (r.error.back() == '\n' || r.error.back() == '\r'))
        r.error.pop_back();
    } else if (!fs::exists(p / "summary.json")) {
      r.error = "no summary.json in '" + d + "'";
    } else {
      const json s = json::parse(io::readFile(p / "summary.json"), nullptr, false);
      if (s.is_discarded())
        r.error = "summary.json in '" + d + "' is not valid JSON";
      else if (s.contains("failure") && s["failure"].is_string())
        r.error = s["failure"];
    }
    out.push_back(std::move(r));
  }
  return out;
}

void writeComparison(const std::vector<ComparedRun>& runs_in, const fs::path& out,
                     const std::string& title, const std::string& description) {
  if (runs_in.empty()) throwBadInput("comparison: no runs to compare");
  std::vector<RunData> runs;
  for (const ComparedRun& r : runs_in) {
    RunData d;
    d.run = r;
    if (fs::exists(r.dir / "summary.json")) {
      d.summary = json::parse(io::readFile(r.dir / "summary.json"), nullptr, false);
      if (d.summary.is_discarded()) d.summary = json::object();
    }
    d.frames = readCsv(r.dir / "frames.csv");
    d.snaps = readCsv(r.dir / "snapshots.csv");
    d.targets = readCsv(r.dir / "targets.csv");
    if (!d.targets) d.targets = d.snaps;  // older runs: the targets at the snapshots
    d.video = readVideo(r.dir / "video" / "simulation.mp4", &d.fps);
    runs.push_back(std::move(d));
  }
  std::error_code ec;
  fs::create_directories(out / "comparison", ec);
  if (ec) throwIo("cannot create '" + (out / "comparison").string() + "': " + ec.message());

  const std::string joint = keyJoint(runs);
  report::LinePlot angle, torque, stress;
  angle.title = "Reached angle of " + (joint.empty() ? std::string("the key joint") : joint);
  angle.x_label = "time (s)";
  angle.y_label = "joint angle (°)";
  torque.title = "Motor torque at " + (joint.empty() ? std::string("the key joint") : joint);
  torque.x_label = "time (s)";
  torque.y_label = "torque (N·m)";
  stress.title = "Peak von Mises stress of the outer skin";
  stress.x_label = "time (s)";
  stress.y_label = "stress (kPa)";
  bool target_drawn = false;
  double limit = 0;
  json rows = json::array(), failed = json::array(), poses_max = json::array(),
       poses_min = json::array();
  const RunData* ref = nullptr;
  json ref_row;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunData& r = runs[i];
    const report::Rgb colour = report::paletteColour(i);
    json row = {{"name", r.run.name}};
    row["status"] = r.run.error.empty()
                        ? (r.run.expect == "infeasible" ? "ran (expected infeasible)" : "ran")
                        : (r.run.expect == "infeasible" ? "failed as expected" : "failed");
    if (!r.run.error.empty()) failed.push_back({{"name", r.run.name}, {"error", r.run.error}});
    const json& s = r.summary;
    for (const char* k :
         {"youngs_modulus_pa", "skin_vertices", "torque_limit_nm", "steps_with_saturated_torque",
          "step_time_ms_median", "skin_stress_p99_pa", "steps_newton_not_converged"})
      row[k] = s.contains(k) ? s[k] : json(nullptr);
    if (s.contains("steps") && s.contains("steps_requested"))
      row["steps"] = std::to_string(s["steps"].get<int>()) + " / " +
                     std::to_string(s["steps_requested"].get<int>());
    if (s.contains("torque_limit_nm")) limit = s["torque_limit_nm"].get<double>();
    if (r.frames && !joint.empty()) {
      const int ti = r.frames->index("time_s"), ai = r.frames->index(joint + "_rad"),
                qi = r.frames->index(joint + "_torque_nm");
      if (ti >= 0 && ai >= 0 && r.frames->rows() > 0) {
        report::Series a = series(*r.frames, ti, ai, kRadToDeg, r.run.name);
        a.colour = colour;
        angle.series.push_back(a);
        row["reached_max_deg"] = columnMax(*r.frames, ai) * kRadToDeg;
        row["reached_min_deg"] = columnMin(*r.frames, ai) * kRadToDeg;
      }
      if (ti >= 0 && qi >= 0 && r.frames->rows() > 0) {
        report::Series q = series(*r.frames, ti, qi, 1.0, r.run.name);
        q.colour = colour;
        torque.series.push_back(q);
        row["torque_peak_nm"] = std::max(columnMax(*r.frames, qi), -columnMin(*r.frames, qi));
      }
    }
    if (r.targets && r.targets->rows() > 0) {
      const int ti = r.targets->index("time_s"), gi = r.targets->index(joint + "_target_rad");
      if (ti >= 0 && gi >= 0) {
        row["target_max_deg"] = columnMax(*r.targets, gi) * kRadToDeg;
        row["target_min_deg"] = columnMin(*r.targets, gi) * kRadToDeg;
        if (!target_drawn) {
          report::Series g = series(*r.targets, ti, gi, kRadToDeg, "target");
          g.colour = report::Rgb{0, 0, 0};
          g.dashed = true;
          angle.series.push_back(g);
          target_drawn = true;
        }
      }
    }
    if (r.snaps && r.snaps->rows() > 0) {
      const int ti = r.snaps->index("time_s"), si = r.snaps->index("stress_max_pa"),
                ni = r.snaps->index("stress_peak_near");
      if (ti >= 0 && si >= 0) {
        report::Series p = series(*r.snaps, ti, si, 1e-3, r.run.name);
        p.colour = colour;
        stress.series.push_back(p);
        size_t at = 0;
        for (size_t k = 0; k < r.snaps->rows(); ++k)
          if (r.snaps->cols[si][k] > r.snaps->cols[si][at]) at = k;
        row["stress_peak_pa"] = r.snaps->cols[si][at];
        row["stress_peak_t_s"] = r.snaps->cols[ti][at];
        row["stress_peak_near"] = ni >= 0 ? r.snaps->text[ni][at] : "-";
      }
      // The skin stress at the extreme poses: the video frames nearest to the times where the
      // reached angle of the key joint is highest and lowest (frames.csv).
      const int fa = r.frames ? r.frames->index(joint + "_rad") : -1;
      const int ft = r.frames ? r.frames->index("time_s") : -1;
      if (ti >= 0 && fa >= 0 && ft >= 0 && r.frames->rows() > 0 && !r.video.empty()) {
        size_t smax = 0, smin = 0;
        for (size_t k = 0; k < r.frames->rows(); ++k) {
          if (r.frames->cols[fa][k] > r.frames->cols[fa][smax]) smax = k;
          if (r.frames->cols[fa][k] < r.frames->cols[fa][smin]) smin = k;
        }
        for (auto [step, tag, list] :
             {std::tuple{smax, "max", &poses_max}, std::tuple{smin, "min", &poses_min}}) {
          const double t = r.frames->cols[ft][step];
          size_t k = 0;
          for (size_t j = 0; j < r.snaps->rows(); ++j)
            if (std::abs(r.snaps->cols[ti][j] - t) < std::abs(r.snaps->cols[ti][k] - t)) k = j;
          const size_t f = std::min(k, r.video.size() - 1);
          const std::string rel = "comparison/" + r.run.name + "_" + tag + ".png";
          report::writePng(out / rel, r.video[f]);
          char cap[200];
          std::snprintf(cap, sizeof cap, "%s at t = %.2f s (reached %.1f°)", r.run.name.c_str(),
                        r.snaps->cols[ti][k], r.frames->cols[fa][step] * kRadToDeg);
          list->push_back({{"path", rel}, {"caption", cap}});
        }
      }
    }
    if (row.contains("reached_max_deg") && row.contains("target_max_deg")) {
      row["short_max_deg"] =
          row["target_max_deg"].get<double>() - row["reached_max_deg"].get<double>();
      row["short_min_deg"] =
          row["reached_min_deg"].get<double>() - row["target_min_deg"].get<double>();
    }
    if (!ref && r.run.error.empty() && row.contains("reached_max_deg")) {
      ref = &r;
      ref_row = row;
    }
    rows.push_back(row);
  }
  // Differences to the reference run (the first that did not fail).
  for (json& row : rows) {
    if (!ref) break;
    row["reference"] = ref->run.name;
    for (const char* k : {"reached_max_deg", "reached_min_deg", "torque_peak_nm", "stress_peak_pa"})
      if (row.contains(k) && ref_row.contains(k) && row[k].is_number() && ref_row[k].is_number())
        row[std::string("d_") + k] = row[k].get<double>() - ref_row[k].get<double>();
  }
  if (limit > 0) {
    torque.hlines.push_back({limit, "+limit " + std::to_string(limit).substr(0, 4) + " N·m"});
    torque.hlines.push_back({-limit, "−limit"});
  }

  std::map<std::string, report::LinePlot> plots;
  json plot_list = json::array();
  auto add = [&](const char* name, const report::LinePlot& p, const char* caption) {
    if (p.series.empty()) return;
    plots[name] = p;
    plot_list.push_back({{"name", name}, {"caption", caption}});
  };
  add("angle", angle, "Reached joint angle of every run against the target (dashed), shared axes.");
  add("torque", torque, "Motor torque of every run with the motor's torque limits (dashed red).");
  add("stress", stress, "Peak von Mises stress of the outer skin at each video frame.");

  json data;
  data["title"] = title;
  data["description"] = description;
  data["date"] = reportDate();
  data["joint"] = joint.empty() ? "(none)" : joint;
  data["rows"] = rows;
  data["failed"] = failed;
  data["plots"] = plot_list;
  data["poses_max"] = poses_max;
  data["poses_min"] = poses_min;
  data["reference"] = ref ? ref->run.name : "";
  const double w = runs.size() <= 2 ? 0.48 : runs.size() == 3 ? 0.32 : 0.24;
  for (json* l : {&poses_max, &poses_min})
    for (json& e : *l) e["width"] = w;
  data["poses_max"] = poses_max;
  data["poses_min"] = poses_min;
  data["has_video"] =
      std::any_of(runs.begin(), runs.end(), [](const RunData& r) { return !r.video.empty(); });
  if (data["has_video"].get<bool>()) writeComparisonVideo(runs, out / "comparison.mp4");
  const fs::path tpl = design::dataDir() / "report_templates" / "comparison_report.mustache";
  report::PdfOptions po;
  po.title = title + " — comparison";
  report::writeReportPdf(tpl, data, plots, out, out / "comparison.pdf", po);
  io::writeFileAtomic(out / "comparison.json",
                      json({{"joint", joint}, {"runs", rows}}).dump(2) + "\n");
}

int compareCommand(const CompareArgs& args) {
  if (args.run_dirs.size() < 1) throwBadInput("compare: give at least one run directory");
  const auto runs = runsFromDirectories(args.run_dirs);
  const fs::path out =
      args.out_dir.empty() ? fs::path("runs") / "comparison" : fs::path(args.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throwIo("cannot create '" + out.string() + "': " + ec.message());
  std::string names;
  for (const auto& r : runs) names += (names.empty() ? "" : " vs ") + r.name;
  writeComparison(runs, out, names, "Runs compared: " + names + ".");
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  return 0;
}

}  // namespace skinbot::pipeline
