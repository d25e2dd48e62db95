#include "design/sole_patches.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace skinbot::design {

std::vector<int> footLinks(const RobotSpec& robot) {
  std::vector<char> has_child(robot.links.size(), 0);
  for (const SkeletonLink& l : robot.links)
    if (l.parent >= 0) has_child[static_cast<size_t>(l.parent)] = 1;
  std::vector<int> feet;
  for (size_t l = 0; l < robot.links.size(); ++l)
    if (robot.links[l].kind == "leg" && !has_child[l]) feet.push_back(static_cast<int>(l));
  return feet;
}

std::vector<SolePatch> findSolePatches(const TriMesh& outer, const RobotSpec& robot,
                                       const SolePatchOptions& opt) {
  if (!(opt.sole_height_m > 0) || !(opt.max_foot_distance_m > 0) ||
      !(opt.centre_radius_fraction > 0))
    throwBadInput(
        "findSolePatches: sole_height_m, max_foot_distance_m and centre_radius_fraction must be > "
        "0");
  const std::vector<int> feet = footLinks(robot);
  if (feet.empty())
    throwBadInput("findSolePatches: robot '" + robot.name +
                  "' has no feet (leg links without children)");

  std::vector<std::vector<int>> sole(feet.size());
  for (int v = 0; v < outer.numVertices(); ++v) {
    if (outer.V(v, 2) >= opt.sole_height_m) continue;
    double best = std::numeric_limits<double>::infinity();
    size_t arg = 0;
    for (size_t k = 0; k < feet.size(); ++k) {
      const Vec3 tip = robot.links[static_cast<size_t>(feet[k])].endW();
      const double d = std::hypot(outer.V(v, 0) - tip.x(), outer.V(v, 1) - tip.y());
      if (d < best) best = d, arg = k;
    }
    if (best <= opt.max_foot_distance_m) sole[arg].push_back(v);
  }

  std::vector<double> vertex_area(static_cast<size_t>(outer.numVertices()), 0.0);
  for (int f = 0; f < outer.numFaces(); ++f) {
    const Vec3 a = outer.V.row(outer.F(f, 0)), b = outer.V.row(outer.F(f, 1)),
               c = outer.V.row(outer.F(f, 2));
    for (int k = 0; k < 3; ++k)
      vertex_area[static_cast<size_t>(outer.F(f, k))] += (b - a).cross(c - a).norm() / 6.0;
  }
  std::vector<SolePatch> out;
  for (size_t k = 0; k < feet.size(); ++k) {
    const SkeletonLink& foot = robot.links[static_cast<size_t>(feet[k])];
    const std::vector<int>& s = sole[k];
    if (s.empty())
      throwBadInput("findSolePatches: foot '" + foot.name + "' of robot '" + robot.name +
                    "' has no outer vertex below " + std::to_string(opt.sole_height_m) +
                    " m within " + std::to_string(opt.max_foot_distance_m) +
                    " m of its tip (no flat sole?)");
    Vec3 c = Vec3::Zero();
    for (int v : s) c += outer.V.row(v).transpose();
    c /= static_cast<double>(s.size());
    double rms = 0;
    for (int v : s) rms += std::pow(outer.V(v, 0) - c.x(), 2) + std::pow(outer.V(v, 1) - c.y(), 2);
    rms = std::sqrt(rms / static_cast<double>(s.size()));
    const double r_centre = opt.centre_radius_fraction * rms;
    std::vector<SolePatch> patches(5);
    for (int p = 0; p < 5; ++p) {
      patches[static_cast<size_t>(p)].foot_link = feet[k];
      patches[static_cast<size_t>(p)].leg = foot.leg;
      patches[static_cast<size_t>(p)].patch = p;
    }
    for (int v : s) {  // ascending, so every patch's list is ascending
      const double dx = outer.V(v, 0) - c.x(), dy = outer.V(v, 1) - c.y();
      int p = 0;
      if (std::hypot(dx, dy) > r_centre) p = dx >= 0 ? (dy >= 0 ? 1 : 4) : (dy >= 0 ? 2 : 3);
      patches[static_cast<size_t>(p)].vertices.push_back(v);
    }
    for (SolePatch& p : patches) {
      if (p.vertices.empty())
        throwBadInput("findSolePatches: patch " + std::to_string(p.patch) + " of foot '" +
                      foot.name + "' of robot '" + robot.name + "' is empty (" +
                      std::to_string(s.size()) + " sole vertices; a finer mesh is needed)");
      for (int v : p.vertices) {
        p.p_WC += outer.V.row(v).transpose();
        p.area_m2 += vertex_area[static_cast<size_t>(v)];
      }
      p.p_WC /= static_cast<double>(p.vertices.size());
      out.push_back(std::move(p));
    }
  }
  return out;
}

}  // namespace skinbot::design
