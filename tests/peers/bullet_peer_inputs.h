#pragma once
/// Bullet-free pieces of the Bullet peer: input validation, the material mapping to Bullet's
/// stable neo-Hookean, its energy density, and the explicit step bound. Kept apart so they can be
/// tested without Bullet and so bullet_peer.cpp holds only the Bullet world.
#include <utility>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"
#include "peers/bullet_peer.h"
#include "physics/multibody/model.h"

namespace skinbot::peers {

/// Throws skinbot::Error (kBadInput) naming the offending option, link, vertex or tet if the
/// BulletPeer constructor's inputs break its preconditions (bullet_peer.h).
void validateBulletPeerInputs(const physics::multibody::Model& model, const VecX& q0,
                              const TetMesh& skin, const std::vector<std::pair<int, int>>& glue,
                              const BulletPeerOptions& options);

/// Parameters of Bullet's stable neo-Hookean energy (Smith et al. 2018), Pa.
struct BulletSnhParameters {
  double mu = 0;
  double lambda = 0;
};

/// Parameters that make Bullet's stable neo-Hookean linearize to Young's modulus E (Pa) and
/// Poisson ratio nu: mu = 4/3 mu_L, lambda = lambda_L + 5/6 mu_L from the Lamé parameters.
///   E > 0, nu in (-1, 0.5).
BulletSnhParameters bulletSnhParameters(double youngs_modulus_pa, double poisson_ratio);

/// Bullet's stable neo-Hookean energy density (J/m³) at deformation gradient F, minus its value
/// at F = I (Bullet's own density is not zero at rest):
///   mu/2 (|F|² - 3) + lambda/2 (J - 1 - 3 mu / (4 lambda))² - mu/2 log(|F|² + 1) - rest value.
double bulletSnhEnergyDensity(const BulletSnhParameters& p, const Mat3& F);

/// Largest time step (s) at which Bullet's explicit elastic update of this skin stays stable,
/// with a factor of two to spare: cfl * h_min / c_p, h_min the smallest tet altitude of the rest
/// mesh (m), c_p = sqrt((lambda_L + 2 mu_L) / rho) the pressure-wave speed (m/s), cfl = 0.4.
/// Preconditions: positively oriented tets (validateBulletPeerInputs).
double bulletExplicitStableStep(const TetMesh& skin, const BulletPeerOptions& options);

}  // namespace skinbot::peers
