#include "design/parts/fabrication_parts.h"

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace skinbot::design {
namespace {

std::filesystem::path fileFor(const std::filesystem::path& dir, const std::string& name,
                              const char* suffix) {
  if (name.empty() || name.find_first_of("/\\:") != std::string::npos || name == "." ||
      name == "..")
    throwBadInput("writeFabricationParts: link name '" + name + "' is not a plain file name");
  return dir / (name + suffix + ".stl");
}

}  // namespace

std::vector<std::filesystem::path> writeFabricationParts(const std::filesystem::path& dir,
                                                         const std::vector<LinkPart>& parts,
                                                         const std::vector<BracingUnit>& bracings,
                                                         PartFrame frame) {
  std::vector<std::filesystem::path> out;
  const bool world = frame == PartFrame::kWorldRest;
  for (const LinkPart& p : parts) {
    const std::filesystem::path f = fileFor(dir, p.link_name, "");
    io::writeFileAtomic(
        f, io::meshToBinaryStl(world ? p.mesh_W : p.mesh_L, "skinbot printed link " + p.link_name));
    out.push_back(f);
  }
  for (const BracingUnit& b : bracings) {
    if (b.mesh_W.numFaces() == 0) continue;
    const std::filesystem::path f = fileFor(dir, b.link_name, "_bracing");
    io::writeFileAtomic(
        f, io::meshToBinaryStl(world ? b.mesh_W : b.mesh_L, "skinbot bracing unit " + b.link_name));
    out.push_back(f);
  }
  return out;
}

}  // namespace skinbot::design
