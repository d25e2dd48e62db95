// The beetle's robot file (without its mesh) and its printed link parts, built once per test
// process and shared by the link-part and URDF-geometry tests.
#pragma once

#include <chrono>
#include <cstdio>
#include <vector>

#include "design/parts/link_part.h"
#include "design/robot_spec.h"

namespace skinbot::test {

inline const design::RobotSpec& beetleSpec() {
  static const design::RobotSpec r =
      design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml", false);
  return r;
}

inline const std::vector<design::LinkPart>& beetleParts() {
  static const std::vector<design::LinkPart> parts = [] {
    const auto t0 = std::chrono::steady_clock::now();
    auto p = design::buildLinkParts(beetleSpec());
    std::printf("beetle link parts: %zu built in %.2f s\n", p.size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return p;
  }();
  return parts;
}

}  // namespace skinbot::test
