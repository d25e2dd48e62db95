// Condensation of one frame (condense_frame.h): the coupled step's Newton system at the
// predictor (coupled_system.cpp), one factorization and one multi-column solve, then the
// affine maps of the skeleton step, the selected skin positions and the glue forces.
#include "physics/coupling/condense_frame.h"

#include <Eigen/Cholesky>
#include <string>

#include "core/error.h"
#include "core/timer.h"
#include "physics/coupling/coupled_stages.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/mass_matrix.h"

namespace skinbot::physics::coupling {
namespace mb = physics::multibody;
namespace {

/// Throws Error(kBadInput) naming the group or vertex at fault.
void validateInputs(const CoupledModel& m, const CoupledData& d,
                    const std::vector<ContactGroup>& groups, const std::vector<int>& selected) {
  for (size_t k = 0; k < groups.size(); ++k) {
    const ContactGroup& g = groups[k];
    const std::string where = "condenseFrame: contact group " + std::to_string(k);
    if (g.vertices.empty()) throwBadInput(where + " has no vertices");
    if (!g.weights.empty() && g.weights.size() != g.vertices.size())
      throwBadInput(where + " has " + std::to_string(g.weights.size()) + " weights for " +
                    std::to_string(g.vertices.size()) + " vertices");
    for (int v : g.vertices) {
      if (v < 0 || v >= m.skin.numVertices())
        throwBadInput(where + ": vertex " + std::to_string(v) + " out of range");
      if (d.glue_dof[static_cast<size_t>(3 * v)])
        throwBadInput(where + ": vertex " + std::to_string(v) + " is a glue vertex");
    }
  }
  for (int v : selected)
    if (v < 0 || v >= m.skin.numVertices())
      throwBadInput("condenseFrame: selected vertex " + std::to_string(v) + " out of range");
}

/// Columns of the affine maps: [constant | tau (nj) | f (3 #groups)].
struct MapLayout {
  int nc = 0;  ///< contact groups
  int nm = 0;  ///< 1 + nj + 3 nc
};

/// Solves Hff [Y | z | Z] = [B | g_F | E_f] in one call (nv + 1 + 3 #groups columns; E_f
/// spreads each group's force over its vertices with the group's weights).
MatX solveColumns(const stages::StepContext& c, const std::vector<ContactGroup>& groups) {
  CoupledData& d = c.d;
  const int nc = static_cast<int>(groups.size());
  MatX rhs = MatX::Zero(c.nx, c.nv + 1 + 3 * nc);
  rhs.leftCols(c.nv) = d.P;
  rhs.col(c.nv) = d.ws.gF;
  for (int k = 0; k < nc; ++k) {
    const ContactGroup& g = groups[static_cast<size_t>(k)];
    for (size_t i = 0; i < g.vertices.size(); ++i) {
      const double wi =
          g.weights.empty() ? 1.0 / static_cast<double>(g.vertices.size()) : g.weights[i];
      for (int a = 0; a < 3; ++a) rhs(3 * g.vertices[i] + a, c.nv + 1 + 3 * k + a) += wi;
    }
  }
  return d.factor.solve(rhs);
}

/// Skeleton maps DW (nv x nm): dw = Sc^-1 (-g_w + B^T z + E_tau tau - B^T Z f) with the Schur
/// complement Sc = S - B^T Y. B = P is non-zero only on the rows coupled to the skeleton (next
/// to glue or capsule vertices): its products use those rows alone.
MatX skeletonMaps(const stages::StepContext& c, const MatX& sol, const MapLayout& lay) {
  const CoupledData& d = c.d;
  std::vector<int> prow;
  for (int i = 0; i < c.nx; ++i)
    if (d.P.row(i).cwiseAbs().maxCoeff() > 0) prow.push_back(i);
  auto BtTimes = [&](const auto& X) {  // P^T X over the coupled rows
    MatX out = MatX::Zero(c.nv, X.cols());
    for (int i : prow) out.noalias() += d.P.row(i).transpose() * X.row(i);
    return out;
  };
  const auto Y = sol.leftCols(c.nv);
  const auto z = sol.col(c.nv);
  const auto Z = sol.rightCols(3 * lay.nc);
  const MatX Sc = d.S - BtTimes(Y);
  const Eigen::LDLT<MatX> ldlt(Sc);
  MatX Wr = MatX::Zero(c.nv, lay.nm);
  Wr.col(0) = -d.g_w + BtTimes(z);
  for (int j = 0; j < c.nj; ++j) Wr(c.base + j, 1 + j) = 1.0;
  if (lay.nc > 0) Wr.rightCols(3 * lay.nc) = -BtTimes(Z);
  return ldlt.solve(Wr);
}

/// Skin dofs whose rows are needed: the selected vertices and the dofs next to glue dofs (for
/// the glue forces); pos maps a dof to its row in DY (-1: not needed).
std::vector<int> neededRows(const stages::StepContext& c, const std::vector<int>& selected,
                            std::vector<int>& pos) {
  const CoupledData& d = c.d;
  std::vector<char> need(static_cast<size_t>(c.nx), 0);
  for (int v : selected)
    for (int a = 0; a < 3; ++a) need[static_cast<size_t>(3 * v + a)] = 1;
  const std::vector<int>& row_of = d.glue_row_of_dof;
  for (int col = 0; col < d.H.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.H, col); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (row_of[static_cast<size_t>(row)] >= 0 || row_of[static_cast<size_t>(col)] >= 0)
        need[static_cast<size_t>(row)] = need[static_cast<size_t>(col)] = 1;
    }
  pos.assign(static_cast<size_t>(c.nx), -1);
  std::vector<int> rows;
  for (int i = 0; i < c.nx; ++i)
    if (need[static_cast<size_t>(i)]) {
      pos[static_cast<size_t>(i)] = static_cast<int>(rows.size());
      rows.push_back(i);
    }
  return rows;
}

/// Skin maps on the needed rows: free dofs dy = [-z | 0 | Z] - Y DW; glue dofs dy = Jg DW.
MatX skinMaps(const stages::StepContext& c, const MatX& sol, const MatX& DW,
              const std::vector<int>& rows, const MapLayout& lay) {
  const CoupledData& d = c.d;
  const auto Y = sol.leftCols(c.nv);
  const auto z = sol.col(c.nv);
  const auto Z = sol.rightCols(3 * lay.nc);
  MatX DY(static_cast<int>(rows.size()), lay.nm);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int i = rows[r];
    const int g = d.glue_row_of_dof[static_cast<size_t>(i)];
    if (g >= 0) {
      DY.row(static_cast<int>(r)) = d.Jg.row(g) * DW;
    } else {
      DY.row(static_cast<int>(r)) = -Y.row(i) * DW;
      DY(static_cast<int>(r), 0) -= z[i];
      if (lay.nc > 0) DY.row(static_cast<int>(r)).tail(3 * lay.nc) += Z.row(i);
    }
  }
  return DY;
}

/// Glue-force maps: lambda = g_G + (rows G of H) dy, linearized (3 #glue x nm, without g_G).
MatX glueForceMaps(const stages::StepContext& c, const MatX& DY, const std::vector<int>& pos,
                   const MapLayout& lay) {
  const CoupledData& d = c.d;
  const std::vector<int>& row_of = d.glue_row_of_dof;
  MatX L = MatX::Zero(3 * c.ng, lay.nm);
  for (int col = 0; col < d.H.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.H, col); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (row_of[static_cast<size_t>(row)] >= 0)
        L.row(row_of[static_cast<size_t>(row)]) +=
            it.value() * DY.row(pos[static_cast<size_t>(col)]);
      if (row != col && row_of[static_cast<size_t>(col)] >= 0)
        L.row(row_of[static_cast<size_t>(col)]) +=
            it.value() * DY.row(pos[static_cast<size_t>(row)]);
    }
  return L;
}

}  // namespace

CondensedFrame condenseFrame(const CoupledModel& m, CoupledData& d, const std::vector<int>& contact,
                             const std::vector<int>& selected) {
  std::vector<ContactGroup> groups(contact.size());
  for (size_t k = 0; k < contact.size(); ++k) groups[k].vertices = {contact[k]};
  return condenseFrame(m, d, groups, selected);
}

CondensedFrame condenseFrame(const CoupledModel& m, CoupledData& d,
                             const std::vector<ContactGroup>& groups,
                             const std::vector<int>& selected) {
  const double t_start = nowSeconds();
  const stages::StepContext c = stages::makeContext(m, d);
  validateInputs(m, d, groups, selected);
  CondensedFrame cf;
  // ---- linearize at the predictor: every joint torque-driven, tau entering linearly ----
  double t0 = nowSeconds();
  mb::massMatrix(m.skeleton, d.mb, d.q);
  mb::biasForces(m.skeleton, d.mb, d.q, d.v);
  JointSetup js;
  js.drive.assign(static_cast<size_t>(c.nj), JointDrive::kTorque);
  js.torque_nm = VecX::Zero(c.nj);
  js.target_step_rad = VecX::Zero(c.nj);
  stages::setSkinStepTerms(m, d, c.dt);
  const fem::IncrementalPotentialTerms& T = d.fem.terms;
  d.constrained_dof = d.glue_dof;
  if (m.collision.self_collision)
    updateSelfCollisionCandidates(m.collision, d.collision, d.fem.x, T.x_hat);
  const VecX w = c.dt * d.v;
  VecX y = T.x_hat;
  stages::assembleNewtonSystem(c, d.q, js, w, y);
  cf.assembly_s = nowSeconds() - t0;
  t0 = nowSeconds();
  stages::analyzeIfNeeded(d);
  d.factor.factorize(d.Hff);
  d.ws.pcg_ready = false;  // d.factor no longer matches the PCG preconditioner's d.Y, schur
  cf.factorization_s = nowSeconds() - t0;
  // ---- one multi-column solve ----
  t0 = nowSeconds();
  MapLayout lay;
  lay.nc = static_cast<int>(groups.size());
  lay.nm = 1 + c.nj + 3 * lay.nc;
  const MatX sol = solveColumns(c, groups);
  cf.solve_s = nowSeconds() - t0;
  // ---- affine maps ----
  const MatX DW = skeletonMaps(c, sol, lay);
  cf.dq0 = w + DW.col(0);  // tangent step: dq = w + dw (w = dt v, the predictor)
  cf.DQ_tau = DW.middleCols(1, c.nj);
  cf.DQ_f = DW.rightCols(3 * lay.nc);
  std::vector<int> pos;
  const std::vector<int> rows = neededRows(c, selected, pos);
  const MatX DY = skinMaps(c, sol, DW, rows, lay);
  const int ns_sel = static_cast<int>(selected.size());
  MatX Xs(3 * ns_sel, lay.nm);
  for (int k = 0; k < ns_sel; ++k)
    for (int a = 0; a < 3; ++a) {
      const int i = 3 * selected[static_cast<size_t>(k)] + a;
      Xs.row(3 * k + a) = DY.row(pos[static_cast<size_t>(i)]);
      Xs(3 * k + a, 0) += y[i];
    }
  cf.x0 = Xs.col(0);
  cf.X_tau = Xs.middleCols(1, c.nj);
  cf.X_f = Xs.rightCols(3 * lay.nc);
  const MatX L = glueForceMaps(c, DY, pos, lay);
  cf.l0 = d.ws.gG + L.col(0);
  cf.L_tau = L.middleCols(1, c.nj);
  cf.L_f = L.rightCols(3 * lay.nc);
  cf.total_s = nowSeconds() - t_start;
  return cf;
}

}  // namespace skinbot::physics::coupling
