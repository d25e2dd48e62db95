#pragma once
/// How far the skeleton's parts stay inside the skin's inner surface.
#include <string>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

/// A closed part of the skeleton (a printed link with its motor bay, a servo body, a
/// bracing unit) in the world frame at rest (m).
struct NamedPart {
  std::string name;  ///< e.g. "front_left_foot" or "front_left_knee servo"
  std::string link;  ///< the link it belongs to
  TriMesh mesh;
};

/// Per part and overall: the smallest distance from the part's surface to the skin's
/// inner surface, positive when the part is inside the hollow.
struct ClearanceReport {
  struct PartClearance {
    std::string name, link;
    double min_clearance_m = 0;  ///< > 0: inside the hollow, < 0: pokes into or through the skin
    Vec3 p_W = Vec3::Zero();     ///< where (m, world, rest): the part's point closest to the skin
    int samples = 0;
  };
  std::vector<PartClearance> parts;  ///< in the order given
  double min_clearance_m = 0;        ///< minimum over parts
  int worst_part = -1;               ///< index into parts
  double required_m = 0;             ///< the configured clearance
  [[nodiscard]] bool ok() const { return min_clearance_m >= required_m; }
};

/// Points on the surface of `mesh` no farther apart than about `spacing_m` (> 0): every
/// vertex plus a barycentric grid on each triangle. Returns #P by 3. Deterministic.
MatX3 sampleSurface(const TriMesh& mesh, double spacing_m);

/// Clearance of every part against `hollow`, the closed surface bounding the skin's
/// hollow (the shell's inner surface, oriented outward of the hollow, m, world).
/// Surfaces are sampled at `spacing_m` (> 0). `required_m` (>= 0) is recorded for ok().
/// Throws Error(kBadInput) if `hollow` is not closed or a part is empty.
ClearanceReport skeletonClearance(const TriMesh& hollow, const std::vector<NamedPart>& parts,
                                  double required_m, double spacing_m = 0.002);

}  // namespace skinbot::design
