#include "pipeline/skin_collisions.h"

#include <algorithm>
#include <vector>

#include "core/error.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::pipeline {
namespace cp = physics::coupling;

SkinCollisions parseSkinCollisions(const std::string& name, const std::string& what) {
  if (name == "none") return SkinCollisions::kNone;
  if (name == "bracing") return SkinCollisions::kBracing;
  if (name == "all") return SkinCollisions::kAll;
  if (name == "self") return SkinCollisions::kSelf;
  throwBadInput(what + ": expected one of none, bracing, all, self; got '" + name + "'");
}

void addSkinCollisions(SkinnedRobot& sr, const design::RobotSpec& robot, SkinCollisions mode) {
  if (mode == SkinCollisions::kNone) return;
  cp::SkinCollisionSettings& c = sr.model.collision;
  if (mode == SkinCollisions::kBracing || mode == SkinCollisions::kAll) {
    physics::multibody::Data mbd(sr.model.skeleton);
    physics::multibody::forwardKinematics(sr.model.skeleton, mbd, sr.q0);
    for (size_t i = 0; i < robot.links.size(); ++i) {
      const design::SkeletonLink& l = robot.links[i];
      if (!(l.length_m > 0) || !(l.width_m > 0)) continue;
      cp::CapsuleCollider cap;
      cap.link = static_cast<int>(i);
      cap.p0_L = mbd.R_WL[i].transpose() * (l.startW() - mbd.p_WL[i]);
      cap.p1_L = mbd.R_WL[i].transpose() * (l.endW() - mbd.p_WL[i]);
      cap.radius_m = 0.5 * l.width_m;
      c.capsules.push_back(cap);
    }
    const int n = sr.design.shell.surface_vertices;
    std::vector<char> glued(static_cast<size_t>(sr.model.skin.numVertices()), 0);
    for (const auto& g : sr.model.glue) glued[static_cast<size_t>(g.vertex)] = 1;
    for (int v = sr.design.shell.layers * n; v < (sr.design.shell.layers + 1) * n; ++v)
      if (!glued[static_cast<size_t>(v)]) c.capsule_vertices.push_back(v);
    // The printed width can exceed the room under the skin: shrink each capsule so that no
    // free inner vertex starts inside it (a penalty that starts deep does not converge).
    for (auto& cap : c.capsules) {
      const Vec3 a = mbd.p_WL[cap.link] + mbd.R_WL[cap.link] * cap.p0_L;
      const Vec3 b = mbd.p_WL[cap.link] + mbd.R_WL[cap.link] * cap.p1_L;
      double dmin = 1e9;
      for (int v : c.capsule_vertices) {
        const Vec3 p = sr.design.shell.tets.V.row(v).transpose();
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        dmin = std::min(dmin, (p - (a + t * (b - a))).norm());
      }
      cap.radius_m = std::max(1e-3, std::min(cap.radius_m, 0.8 * dmin - c.capsule_margin_m));
    }
  }
  if (mode == SkinCollisions::kAll || mode == SkinCollisions::kSelf) {
    c.self_collision = true;
    c.self_faces = sr.design.shell.outer_faces;
  }
}

}  // namespace skinbot::pipeline
