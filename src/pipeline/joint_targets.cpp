#include "pipeline/joint_targets.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/error.h"
#include "io/input_limits.h"

namespace skinbot::pipeline {

VecX JointTargets::at(double time) const {
  if (t.size() == 1 || time <= t.front()) return values.front();
  if (time >= t.back()) return values.back();
  const size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  const double a = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - a) * values[k - 1] + a * values[k];
}

namespace {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  return cells;
}

/// Column c (>= 1) of the header -> joint index, in the robot's joint order.
std::vector<int> jointColumns(const std::vector<std::string>& cols,
                              const design::RobotSpec& robot, const std::string& file) {
  std::map<std::string, int> joint_index;
  int j = 0;
  for (const auto& l : robot.links)
    if (l.parent >= 0) joint_index[l.joint_name] = j++;
  std::vector<int> joint_of_col(cols.size(), -1);
  for (size_t c = 1; c < cols.size(); ++c) {
    auto it = joint_index.find(cols[c]);
    if (it == joint_index.end())
      throwBadInput(file + ": column '" + cols[c] + "' is not a joint of robot '" + robot.name +
                    "'");
    joint_of_col[c] = it->second;
  }
  return joint_of_col;
}

}  // namespace

JointTargets readJointTargets(const std::filesystem::path& path, const design::RobotSpec& robot) {
  const std::string file = path.string();
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) io::checkLimit(io::kMaxInputBytes, size, "targets file '" + file + "'");
  std::ifstream in(path);
  if (!in) throwBadInput("targets file '" + file + "' cannot be read");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> cols = splitCsvLine(line);
  if (cols.empty() || cols[0] != "time_s") throwBadInput(file + ": line 1 must start with 'time_s'");
  const std::vector<int> joint_of_col = jointColumns(cols, robot, file);
  int nj = 0;
  for (const auto& l : robot.links) nj += l.parent >= 0;
  JointTargets tt;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsvLine(line);
    if (cells.size() != cols.size())
      throwBadInput(file + " line " + std::to_string(row) + ": expected " +
                    std::to_string(cols.size()) + " values, got " + std::to_string(cells.size()));
    VecX v = VecX::Zero(nj);
    double time = 0;
    for (size_t c = 0; c < cols.size(); ++c) {
      char* end = nullptr;
      const double x = std::strtod(cells[c].c_str(), &end);
      if (end == cells[c].c_str() || !std::isfinite(x))
        throwBadInput(file + " line " + std::to_string(row) + ", column '" + cols[c] +
                      "': not a number");
      if (c == 0)
        time = x;
      else
        v[joint_of_col[c]] = x;
    }
    if (!tt.t.empty() && time <= tt.t.back())
      throwBadInput(file + " line " + std::to_string(row) + ": time_s must increase");
    tt.t.push_back(time);
    tt.values.push_back(v);
  }
  if (tt.t.empty()) throwBadInput(file + ": no rows");
  return tt;
}

}  // namespace skinbot::pipeline
