#include "physics/coupling/coupled_data.h"

#include <string>

#include "core/error.h"

namespace skinbot::physics::coupling {
namespace {

/// Sizes every per-step buffer of coupledStep (see CoupledStepWorkspace).
void sizeStepWorkspace(const CoupledModel& model, int num_candidates, CoupledStepWorkspace& ws) {
  const int nq = model.skeleton.nq(), nv = model.skeleton.nv(), nx = model.skin.numDofs(),
            ng = static_cast<int>(model.glue.size()), nj = model.skeleton.numJoints();
  ws.q_start = VecX::Zero(nq);
  ws.v_start = VecX::Zero(nv);
  ws.x_start = VecX::Zero(nx);
  ws.xd_start = VecX::Zero(nx);
  ws.base_force = VecX::Zero(nx);
  ws.joints.drive.assign(static_cast<size_t>(nj), JointDrive::kTorque);
  ws.joints.torque_nm = VecX::Zero(nj);
  ws.joints.target_step_rad = VecX::Zero(nj);
  ws.slide_dir.assign(static_cast<size_t>(num_candidates), Vec2::Zero());
  ws.Hs = MatX::Zero(nv, nv);
  ws.PG = MatX::Zero(3 * ng, nv);
  ws.gG = VecX::Zero(3 * ng);
  ws.gF = VecX::Zero(nx);
  ws.skel_r = VecX::Zero(nv);
  ws.skel_Mr = VecX::Zero(nv);
  ws.q_trial = VecX::Zero(nq);
  ws.Sc = MatX::Zero(nv, nv);
  ws.schur_rhs = VecX::Zero(nv);
  ws.schur = Eigen::LDLT<MatX>(nv);
  ws.dyg = VecX::Zero(3 * ng);
  ws.nv_tmp = VecX::Zero(nv);
  ws.factor_constrained.assign(static_cast<size_t>(nx), 0);
  for (VecX* v : {&ws.cg_rw, &ws.cg_zw, &ws.cg_pw, &ws.cg_qw, &ws.cg_sw}) *v = VecX::Zero(nv);
  for (VecX* v : {&ws.cg_ry, &ws.cg_zy, &ws.cg_py, &ws.cg_qy, &ws.cg_t}) *v = VecX::Zero(nx);
  ws.q_next = VecX::Zero(nq);
  ws.v_next = VecX::Zero(nv);
  ws.xd_next = VecX::Zero(nx);
  ws.glue_exact = VecX::Zero(3 * ng);
}

}  // namespace

CoupledData::CoupledData(const CoupledModel& model, const VecX& q0)
    : q(q0), v(VecX::Zero(model.skeleton.nv())), mb(model.skeleton), fem(model.skin) {
  validateCoupledModel(model);
  if (q0.size() != model.skeleton.nq())
    throwBadInput("CoupledData: q0 has " + std::to_string(q0.size()) + " entries, expected " +
                  std::to_string(model.skeleton.nq()));
  const int nv = model.skeleton.nv(), nx = model.skin.numDofs(),
            ng = static_cast<int>(model.glue.size());
  tau = VecX::Zero(nv);
  glue_force = VecX::Zero(3 * ng);
  if (model.contact.candidates.empty()) {
    candidates.resize(static_cast<size_t>(model.skin.numVertices()));
    for (int i = 0; i < model.skin.numVertices(); ++i) candidates[static_cast<size_t>(i)] = i;
  } else {
    candidates = model.contact.candidates;
  }
  contact_mode.assign(candidates.size(), ContactMode::kFree);
  contact_force.assign(candidates.size(), Vec3::Zero());
  contact_anchor.assign(candidates.size(), Vec2::Zero());
  glue_dof.assign(static_cast<size_t>(nx), 0);
  glue_row_of_dof.assign(static_cast<size_t>(nx), -1);
  for (int i = 0; i < ng; ++i)
    for (int c = 0; c < 3; ++c) {
      const size_t dof = static_cast<size_t>(3 * model.glue[static_cast<size_t>(i)].vertex + c);
      glue_dof[dof] = 1;
      glue_row_of_dof[dof] = 3 * i + c;
    }
  constrained_dof = glue_dof;
  {
    std::vector<char> glue_vertex(static_cast<size_t>(model.skin.numVertices()), 0);
    for (const GlueVertex& g : model.glue) glue_vertex[static_cast<size_t>(g.vertex)] = 1;
    collision = makeSkinCollisionData(model.collision, model.skeleton, model.skin.numVertices(),
                                      glue_vertex);
  }
  Jg = MatX::Zero(3 * ng, nv);
  phi0 = VecX::Zero(3 * ng);
  H = model.skin.elastic.hessianPattern().pattern();
  Hff = H;
  grad = VecX::Zero(nx);
  y = y_trial = dy = z = VecX::Zero(nx);
  w = w_trial = dw = g_w = VecX::Zero(nv);
  P = MatX::Zero(nx, nv);
  Y = MatX::Zero(nx, nv);
  S = MatX::Zero(nv, nv);
  sizeStepWorkspace(model, static_cast<int>(candidates.size()), ws);
}

}  // namespace skinbot::physics::coupling
