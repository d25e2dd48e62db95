#include "io/msh_writer.h"

#include <cstdio>
#include <map>

#include "core/error.h"
#include "io/atomic_file.h"

namespace skinbot::io {
namespace {

void appendf(std::string& s, const char* format, double a, double b, double c) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  s += buf;
}

std::string regionName(const MshOptions& o, int r) {
  if (r < static_cast<int>(o.region_names.size()) && !o.region_names[r].empty())
    return o.region_names[r];
  return "region_" + std::to_string(r);
}

}  // namespace

std::string tetMeshToMsh(const TetMesh& mesh, const VecXi& region, const MshOptions& options) {
  const int nv = mesh.numVertices(), nt = mesh.numTets();
  if (nt == 0) throwBadInput("MSH output: the tet mesh has no tetrahedra");
  if (region.size() != 0 && region.size() != nt)
    throwBadInput("MSH output: " + std::to_string(region.size()) + " region ids for " +
                  std::to_string(nt) + " tetrahedra");
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k)
      if (mesh.T(t, k) < 0 || mesh.T(t, k) >= nv)
        throwBadInput("MSH output: tetrahedron " + std::to_string(t) + " refers to vertex " +
                      std::to_string(mesh.T(t, k)) + " of " + std::to_string(nv));
  auto regionOf = [&](int t) { return region.size() ? region[t] : 0; };
  std::map<int, std::vector<int>> tets;  // region -> tets, ascending region
  for (int t = 0; t < nt; ++t) {
    if (regionOf(t) < 0)
      throwBadInput("MSH output: tetrahedron " + std::to_string(t) + " has region id " +
                    std::to_string(regionOf(t)) + " (must be >= 0)");
    tets[regionOf(t)].push_back(t);
  }
  const Vec3 lo = mesh.V.colwise().minCoeff().transpose(),
             hi = mesh.V.colwise().maxCoeff().transpose();
  std::string s;
  s.reserve(static_cast<size_t>(nv) * 60 + static_cast<size_t>(nt) * 40 + 1024);
  const bool v41 = options.version == MshVersion::k41;
  s += v41 ? "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n" : "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  s += "$PhysicalNames\n" + std::to_string(tets.size()) + "\n";
  for (const auto& [r, list] : tets)
    s += "3 " + std::to_string(r + 1) + " \"" + regionName(options, r) + "\"\n";
  s += "$EndPhysicalNames\n";
  if (v41) {
    s += "$Entities\n0 0 0 " + std::to_string(tets.size()) + "\n";
    for (const auto& [r, list] : tets) {
      s += std::to_string(r + 1) + " ";
      appendf(s, "%.17g %.17g %.17g ", lo.x(), lo.y(), lo.z());
      appendf(s, "%.17g %.17g %.17g", hi.x(), hi.y(), hi.z());
      s += " 1 " + std::to_string(r + 1) + " 0\n";
    }
    s += "$EndEntities\n";
    const int first_entity = tets.begin()->first + 1;
    s += "$Nodes\n1 " + std::to_string(nv) + " 1 " + std::to_string(nv) + "\n";
    s += "3 " + std::to_string(first_entity) + " 0 " + std::to_string(nv) + "\n";
    for (int v = 0; v < nv; ++v) s += std::to_string(v + 1) + "\n";
    for (int v = 0; v < nv; ++v)
      appendf(s, "%.17g %.17g %.17g\n", mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
    s += "$EndNodes\n";
    s += "$Elements\n" + std::to_string(tets.size()) + " " + std::to_string(nt) + " 1 " +
         std::to_string(nt) + "\n";
    for (const auto& [r, list] : tets) {
      s += "3 " + std::to_string(r + 1) + " 4 " + std::to_string(list.size()) + "\n";
      for (int t : list)
        s += std::to_string(t + 1) + " " + std::to_string(mesh.T(t, 0) + 1) + " " +
             std::to_string(mesh.T(t, 1) + 1) + " " + std::to_string(mesh.T(t, 2) + 1) + " " +
             std::to_string(mesh.T(t, 3) + 1) + "\n";
    }
    s += "$EndElements\n";
  } else {
    s += "$Nodes\n" + std::to_string(nv) + "\n";
    for (int v = 0; v < nv; ++v) {
      s += std::to_string(v + 1) + " ";
      appendf(s, "%.17g %.17g %.17g\n", mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
    }
    s += "$EndNodes\n$Elements\n" + std::to_string(nt) + "\n";
    for (int t = 0; t < nt; ++t) {
      const std::string tag = std::to_string(regionOf(t) + 1);
      s += std::to_string(t + 1) + " 4 2 " + tag + " " + tag + " " +
           std::to_string(mesh.T(t, 0) + 1) + " " + std::to_string(mesh.T(t, 1) + 1) + " " +
           std::to_string(mesh.T(t, 2) + 1) + " " + std::to_string(mesh.T(t, 3) + 1) + "\n";
    }
    s += "$EndElements\n";
  }
  return s;
}

void writeMsh(const std::filesystem::path& path, const TetMesh& mesh, const VecXi& region,
              const MshOptions& options) {
  writeFileAtomic(path, tetMeshToMsh(mesh, region, options));
}

}  // namespace skinbot::io
