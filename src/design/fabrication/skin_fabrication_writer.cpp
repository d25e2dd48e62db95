#include "design/fabrication/skin_fabrication_writer.h"

#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "mesh/signed_volume.h"

namespace skinbot::design::fabrication {
namespace {

nlohmann::json vec(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json cylinder(const MoldCylinder& c) {
  return {{"start_m", vec(c.p_start_W)}, {"end_m", vec(c.p_end_W)}, {"radius_m", c.radius_m}};
}

}  // namespace

void writeSkinFabrication(const std::filesystem::path& dir, const std::vector<SkinPiece>& pieces,
                          const std::vector<SkinMold>& molds) {
  if (!molds.empty() && molds.size() != pieces.size())
    throwBadInput("writeSkinFabrication: " + std::to_string(molds.size()) + " molds for " +
                  std::to_string(pieces.size()) + " pieces (give none or one per piece)");
  nlohmann::json manifest;
  manifest["units"] = "m";
  manifest["pieces"] = nlohmann::json::array();
  double total_volume = 0, total_mass = 0;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const SkinPiece& p = pieces[i];
    const std::string skin_file = "skin_" + p.name + ".stl";
    io::writeMesh(dir / skin_file, p.surface);
    nlohmann::json j = {{"name", p.name},
                        {"kind", p.kind},
                        {"file", skin_file},
                        {"tets", p.tets.size()},
                        {"volume_m3", p.volume_m3},
                        {"mass_kg", p.mass_kg},
                        {"min_thickness_m", p.min_thickness_m},
                        {"seams", p.seam_loops.size()},
                        {"seam_neighbours", p.seam_neighbours}};
    total_volume += p.volume_m3;
    total_mass += p.mass_kg;
    if (!molds.empty()) {
      const SkinMold& m = molds[i];
      if (m.piece != p.name)
        throwBadInput("writeSkinFabrication: mold " + std::to_string(i) + " is for '" + m.piece +
                      "', piece " + std::to_string(i) + " is '" + p.name + "'");
      const std::string base = "mold_" + p.name;
      io::writeMesh(dir / (base + "_half_a.stl"), m.half_a);
      io::writeMesh(dir / (base + "_half_b.stl"), m.half_b);
      io::writeMesh(dir / (base + "_core.stl"), m.core);
      nlohmann::json keys = nlohmann::json::array();
      for (const Vec3& k : m.key_centres_W) keys.push_back(vec(k));
      nlohmann::json vents = nlohmann::json::array();
      for (const MoldCylinder& v : m.vents) vents.push_back(cylinder(v));
      j["mold"] = {{"files", {base + "_half_a.stl", base + "_half_b.stl", base + "_core.stl"}},
                   {"block_min_m", vec(m.block_min_W)},
                   {"block_max_m", vec(m.block_max_W)},
                   {"block_volume_m3", m.block_volume_m3},
                   {"parting_axis", std::string(1, "xyz"[m.parting_axis])},
                   {"parting_offset_m", m.parting_offset_m},
                   {"half_a_volume_m3", mesh::signedVolume(m.half_a)},
                   {"half_b_volume_m3", mesh::signedVolume(m.half_b)},
                   {"core_volume_m3", mesh::signedVolume(m.core)},
                   {"outer_solid_volume_m3", mesh::signedVolume(m.outer_solid)},
                   {"keys_m", keys},
                   {"key_radius_m", m.key_radius_m},
                   {"sprue", cylinder(m.sprue)},
                   {"vents", vents},
                   {"handle", cylinder(m.handle)},
                   {"build_s", m.build_s}};
    }
    manifest["pieces"].push_back(j);
  }
  manifest["total_volume_m3"] = total_volume;
  manifest["total_mass_kg"] = total_mass;
  io::writeFileAtomic(dir / "skin_fabrication.json", manifest.dump(2) + "\n");
}

}  // namespace skinbot::design::fabrication
