#include "pipeline/skinned_robot.h"

#include <utility>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "design/body_shape.h"
#include "design/folding_regions.h"
#include "mesh/remesh_implicit.h"
#include "physics/fem/fem_model.h"

namespace skinbot::pipeline {
namespace cp = physics::coupling;

SkinnedRobot buildSkinnedRobot(const design::RobotSpec& robot, const SkinnedRobotOptions& opt) {
  if (opt.skin_vertices < 200)
    throwBadInput("simulation.skin_vertices must be >= 200, got " +
                  std::to_string(opt.skin_vertices));
  if (!robot.body.shape)
    throwBadInput("robot '" + robot.name +
                  "' has no implicit body shape: the skin shell is meshed from "
                  "[body] shape (a mesh-only robot needs the design stage's skin)");
  const double t0 = nowSeconds();
  SkinnedRobot out;
  const design::BodyShape shape = design::loadBodyShape(*robot.body.shape, robot);
  mesh::RemeshOptions ro;
  ro.target_vertices = opt.skin_vertices / 2;  // one prism layer: outer + inner surface
  ro.target_edge_length_m = 0.012;
  TriMesh outer = mesh::remeshImplicit(shape.shape, ro);
  if (robot.skin.folding_regions.empty()) {
    out.shell = design::buildSkinShell(outer, shape.shape, robot.skin, robot.foot_zone_height_m);
  } else {
    // Gear-teeth folding regions ([[skin.folding_region]]) are cut before hollowing.
    design::FoldingReport fr;
    outer = design::applyFoldingRegions(outer, robot, robot.skin.folding_regions, &fr);
    out.shell = design::buildSkinShell(outer, design::foldedSkinBody(shape.shape, robot, outer, fr),
                                       robot.skin, robot.foot_zone_height_m);
  }
  out.glue = design::findGlueVertices(out.shell, robot, {});
  // Sole patches (5 per foot) are the optimizer's contact groups; the simulation itself uses
  // every foot-zone vertex, so a skin too coarse for patches still simulates.
  try {
    out.soles = design::findSolePatches(outer, robot);
  } catch (const Error& e) {
    log::warn(std::string("no sole patches: ") + e.what());
  }
  out.outer_faces = out.shell.outer_faces;
  for (int v = 0; v < out.shell.surface_vertices; ++v) out.outer_vertices.push_back(v);

  // Skin FEM model with per-region materials.
  std::vector<physics::fem::NeoHookeanMaterial> mats;
  physics::fem::NeoHookeanMaterial base;
  base.youngs_modulus_pa = opt.youngs_modulus_pa.value_or(robot.skin.youngs_modulus_pa);
  base.poisson_ratio = robot.skin.poisson_ratio;
  base.density_kg_m3 = robot.skin.density_kg_m3;
  mats.push_back(base);
  for (const auto& reg : robot.skin.soft_regions) {
    physics::fem::NeoHookeanMaterial m = base;
    m.youngs_modulus_pa *= reg.youngs_modulus_factor;
    mats.push_back(m);
  }
  std::vector<int> mat_of_tet(static_cast<size_t>(out.shell.tets.numTets()));
  for (int t = 0; t < out.shell.tets.numTets(); ++t)
    mat_of_tet[static_cast<size_t>(t)] = out.shell.tet_region[t];
  physics::fem::FemModelOptions fo;
  fo.gravity_W = opt.gravity ? Vec3(0, 0, -9.81) : Vec3::Zero();
  fo.rayleigh_alpha_per_s = opt.rayleigh_alpha_per_s;

  cp::CoupledModel& m = out.model;
  m.skeleton = design::toMultibodyModel(robot);
  m.skeleton.gravity_W = fo.gravity_W;
  m.skin = physics::fem::makeFemModel(out.shell.tets, mats, mat_of_tet, fo);
  out.q0 = design::restConfiguration(robot);
  std::vector<std::pair<int, int>> vl;
  for (const auto& g : out.glue.vertices) vl.push_back({g.skin_vertex, g.link});
  m.glue = cp::glueAtConfiguration(m.skeleton, out.q0, out.shell.tets.V, vl);
  m.contact.enabled = opt.contact;
  m.contact.friction_mu = opt.friction_mu;
  // Contact candidates: outer vertices in the foot zone (soles and the lower foot sides).
  for (int v = 0; v < out.shell.surface_vertices; ++v)
    if (out.shell.tets.V(v, 2) < robot.foot_zone_height_m) m.contact.candidates.push_back(v);
  m.servo.kp_nm_per_rad = opt.kp_nm_per_rad;
  m.servo.kd_nms_per_rad = opt.kd_nms_per_rad;
  m.timestep_s = opt.timestep_s;
  cp::validateCoupledModel(m);
  out.build_s = nowSeconds() - t0;
  log::info("skin for simulation: " + std::to_string(out.shell.tets.numVertices()) + " vertices, " +
            std::to_string(out.shell.tets.numTets()) + " tets, " + std::to_string(m.glue.size()) +
            " glue vertices, " + std::to_string(m.contact.candidates.size()) +
            " contact candidates (" + std::to_string(out.build_s) + " s)");
  return out;
}

}  // namespace skinbot::pipeline
