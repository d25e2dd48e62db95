#pragma once
// Shared cantilever fixture for static_equilibrium_test.cpp and static_equilibrium_heavy_test.cpp.
#include <cmath>
#include <vector>

#include "mesh/tet_box.h"
#include "physics/fem/fem_data.h"
#include "physics/fem/fem_model.h"
#include "physics/fem/static_equilibrium.h"

namespace skinbot::test {

/// Soft square beam, clamped at x = 0, loaded by its own weight under a small gravity so that
/// the deflection stays in the linear range (w / L ~ 1%).
struct Cantilever {
  double length_m = 0.5;
  double height_m = 0.05;  // square cross-section h by h
  double youngs_modulus_pa = 1.0e5;
  double poisson_ratio = 0.3;
  double density_kg_m3 = 1000.0;
  double gravity_m_s2 = 0.01;

  /// Euler-Bernoulli tip deflection q L^4 / (8 E I), q = rho g A, I = h^4 / 12 (m).
  [[nodiscard]] double eulerBernoulliTip() const {
    const double A = height_m * height_m, I = std::pow(height_m, 4) / 12.0;
    const double q = density_kg_m3 * gravity_m_s2 * A;
    return q * std::pow(length_m, 4) / (8.0 * youngs_modulus_pa * I);
  }

  [[nodiscard]] physics::fem::FemModel model(int m, mesh::CubeSplit split) const {
    const TetMesh mesh =
        mesh::makeTetBox(Vec3(0, -height_m / 2, -height_m / 2),
                         Vec3(length_m, height_m / 2, height_m / 2), 10 * m, m, m, split);
    physics::fem::FemModelOptions o;
    o.gravity_W = Vec3(0, 0, -gravity_m_s2);
    for (int v = 0; v < mesh.numVertices(); ++v) {
      if (mesh.V(v, 0) < 1e-12) o.fixed_vertices.push_back(v);
    }
    physics::fem::NeoHookeanMaterial mat;
    mat.youngs_modulus_pa = youngs_modulus_pa;
    mat.poisson_ratio = poisson_ratio;
    mat.density_kg_m3 = density_kg_m3;
    return physics::fem::makeFemModel(mesh, {mat}, {}, o);
  }

  /// Mean downward displacement of the tip face vertices (m), positive down.
  [[nodiscard]] double tipDeflection(const physics::fem::FemModel& model,
                                     const physics::fem::FemData& data) const {
    double sum = 0.0;
    int n = 0;
    for (int v = 0; v < model.numVertices(); ++v) {
      if (model.rest.V(v, 0) > length_m - 1e-12) {
        sum += model.rest.V(v, 2) - data.x(3 * v + 2);
        ++n;
      }
    }
    return sum / n;
  }

  /// Static tip deflection on the refinement level m (10 m by m by m cells).
  [[nodiscard]] double staticTip(int m, mesh::CubeSplit split) const {
    const physics::fem::FemModel fm = model(m, split);
    physics::fem::FemData data(fm);
    const auto st = physics::fem::solveStatic(fm, data);
    if (!st.converged) return std::nan("");
    return tipDeflection(fm, data);
  }
};

}  // namespace skinbot::test
