#include "motion/servo_compensation.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace skinbot::motion {

std::vector<VecX> compensateServoDroop(const std::vector<VecX>& angles,
                                       const std::vector<VecX>& torques, const VecX& limits,
                                       double kp, double kd, double dt) {
  if (!(kp > 0)) throwBadInput("servo compensation: kp must be > 0 N·m/rad");
  if (!(kd >= 0)) throwBadInput("servo compensation: kd must be >= 0 N·m·s/rad");
  if (!(dt > 0)) throwBadInput("servo compensation: the frame step must be > 0 s");
  if (angles.size() != torques.size())
    throwBadInput("servo compensation: " + std::to_string(angles.size()) + " angle frames and " +
                  std::to_string(torques.size()) + " torque frames");
  const int n = static_cast<int>(limits.size());
  const int N = static_cast<int>(angles.size());
  for (int i = 0; i < N; ++i)
    if (angles[i].size() != n || torques[i].size() != n)
      throwBadInput("servo compensation: frame " + std::to_string(i) + " has " +
                    std::to_string(angles[i].size()) + " angles and " +
                    std::to_string(torques[i].size()) + " torques for " + std::to_string(n) +
                    " joints");
  std::vector<VecX> out = angles;
  for (int i = 0; i < N; ++i) {
    const int a = std::max(0, i - 1), b = std::min(N - 1, i + 1);
    const VecX rate = b > a ? VecX((angles[b] - angles[a]) / ((b - a) * dt)) : VecX::Zero(n);
    for (int j = 0; j < n; ++j) {
      if (limits(j) <= 0) continue;
      const double tau = std::clamp(torques[i](j), -limits(j), limits(j));
      out[i](j) += (tau + kd * rate(j)) / kp;
    }
  }
  return out;
}

}  // namespace skinbot::motion
