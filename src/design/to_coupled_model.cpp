#include "design/to_coupled_model.h"

#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "physics/fem/fem_model.h"

namespace skinbot::design {
namespace cp = physics::coupling;
namespace fem = physics::fem;

namespace {

void validateOptions(const CoupledModelOptions& o) {
  auto bad = [](const std::string& what) { throwBadInput("simulation model: " + what); };
  if (!(o.rayleigh_alpha_per_s >= 0)) bad("skin damping must be >= 0 1/s");
  if (!(o.friction_mu >= 0)) bad("friction coefficient must be >= 0");
  if (o.youngs_modulus_pa && !(*o.youngs_modulus_pa > 0))
    bad("Young's modulus must be > 0 Pa, got " + std::to_string(*o.youngs_modulus_pa));
  if (!(o.timestep_s > 0)) bad("time step must be > 0 s");
  if (!(o.kp_nm_per_rad > 0)) bad("servo stiffness kp must be > 0 N·m/rad");
  if (!(o.kd_nms_per_rad >= 0)) bad("servo damping kd must be >= 0 N·m·s/rad");
}

/// One neo-Hookean material per skin region: 0 the base skin, k the k-th soft region.
std::vector<fem::NeoHookeanMaterial> skinMaterials(const SkinSpec& skin,
                                                   const CoupledModelOptions& o) {
  fem::NeoHookeanMaterial base;
  base.youngs_modulus_pa = o.youngs_modulus_pa.value_or(skin.youngs_modulus_pa);
  base.poisson_ratio = skin.poisson_ratio;
  base.density_kg_m3 = skin.density_kg_m3;
  std::vector<fem::NeoHookeanMaterial> mats{base};
  for (const auto& reg : skin.soft_regions) {
    fem::NeoHookeanMaterial m = base;
    m.youngs_modulus_pa *= reg.youngs_modulus_factor;
    mats.push_back(m);
  }
  return mats;
}

}  // namespace

cp::CoupledModel toCoupledModel(const DesignedRobot& d, const CoupledModelOptions& o) {
  validateOptions(o);
  const RobotSpec& robot = d.robot;
  const SkinShell& shell = d.shell;
  if (shell.tets.numTets() == 0)
    throwBadInput("simulation model: robot '" + robot.name + "' has no skin shell");

  fem::FemModelOptions fo;
  fo.gravity_W = o.gravity ? Vec3(0, 0, -9.81) : Vec3::Zero();
  fo.rayleigh_alpha_per_s = o.rayleigh_alpha_per_s;
  std::vector<int> mat_of_tet(static_cast<size_t>(shell.tets.numTets()));
  for (int t = 0; t < shell.tets.numTets(); ++t)
    mat_of_tet[static_cast<size_t>(t)] = shell.tet_region[t];

  cp::CoupledModel m;
  m.skeleton = toMultibodyModel(robot);
  m.skeleton.gravity_W = fo.gravity_W;
  m.skin = fem::makeFemModel(shell.tets, skinMaterials(robot.skin, o), mat_of_tet, fo);

  const VecX q0 = restConfiguration(robot);
  std::vector<std::pair<int, int>> vertex_link;
  vertex_link.reserve(d.glue.vertices.size());
  for (const auto& g : d.glue.vertices) vertex_link.push_back({g.skin_vertex, g.link});
  m.glue = cp::glueAtConfiguration(m.skeleton, q0, shell.tets.V, vertex_link);

  m.contact.enabled = o.contact;
  m.contact.friction_mu = o.friction_mu;
  for (int v = 0; v < shell.surface_vertices; ++v)
    if (shell.tets.V(v, 2) < robot.foot_zone_height_m) m.contact.candidates.push_back(v);
  m.servo.kp_nm_per_rad = o.kp_nm_per_rad;
  m.servo.kd_nms_per_rad = o.kd_nms_per_rad;
  m.timestep_s = o.timestep_s;
  cp::validateCoupledModel(m);
  return m;
}

std::vector<cp::ContactGroup> soleContactGroups(const DesignedRobot& d, const VecX& skin_mass_kg) {
  if (skin_mass_kg.size() != d.shell.tets.numVertices())
    throwBadInput("sole contact groups: " + std::to_string(skin_mass_kg.size()) +
                  " vertex masses for a skin of " + std::to_string(d.shell.tets.numVertices()) +
                  " vertices");
  std::vector<cp::ContactGroup> groups;
  groups.reserve(d.soles.size());
  for (const auto& p : d.soles) {
    cp::ContactGroup g;
    g.vertices = p.vertices;  // outer-surface rows are the shell's first vertices
    double total = 0;
    for (int v : p.vertices) total += skin_mass_kg[v];
    for (int v : p.vertices)
      g.weights.push_back(total > 0 ? skin_mass_kg[v] / total : 1.0 / p.vertices.size());
    groups.push_back(std::move(g));
  }
  return groups;
}

}  // namespace skinbot::design
