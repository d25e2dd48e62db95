// Cross-check of physics/multibody against MuJoCo 2.2 (an independent engine): mass matrix
// (mj_fullM of qM), bias forces (qfrc_bias) and one Euler step with implicit damping (mj_step),
// on MJCF written by a test-side helper and on the URDF written by io::toUrdf.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "io/urdf_writer.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/data.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/semi_implicit_step.h"
#include "physics/multibody/test_models.h"

using namespace skinbot;
using namespace skinbot::physics::multibody;
using namespace skinbot::multibody_test;

namespace {

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

// Loads XML text (MJCF or URDF) through a temporary file, as a user would load a file.
MjModelPtr loadXml(const std::string& xml, const std::string& tag, const std::string& ext) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("skinbot_mb_" + tag + "_" + std::to_string(::getpid()) + ext);
  {
    std::ofstream f(path);
    f << xml;
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  std::filesystem::remove(path);
  EXPECT_NE(m, nullptr) << "MuJoCo rejected the " << ext << ": " << err << "\n" << xml;
  return MjModelPtr(m);
}

// For each of our dofs, MuJoCo's dof index; for each of our q entries, MuJoCo's qpos index
// (joints matched by name, so MuJoCo may order bodies as it likes).
struct DofMap {
  std::vector<int> dof, qpos;
};

DofMap mapDofs(const Model& model, const mjModel* m) {
  DofMap map;
  map.dof.assign(model.nv(), -1);
  map.qpos.assign(model.nq(), -1);
  if (model.floating_base) {
    const int root = mj_name2id(m, mjOBJ_JOINT, "root");
    EXPECT_GE(root, 0);
    EXPECT_EQ(m->jnt_type[root], mjJNT_FREE);
    for (int i = 0; i < 6; ++i) map.dof[i] = m->jnt_dofadr[root] + i;
    for (int i = 0; i < 7; ++i) map.qpos[i] = m->jnt_qposadr[root] + i;
  }
  for (int j = 0; j < model.numJoints(); ++j) {
    const std::string& name = model.links[j + 1].joint_name;
    const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    EXPECT_GE(id, 0) << "joint " << name << " missing in MuJoCo's model";
    EXPECT_EQ(m->jnt_type[id], mjJNT_HINGE);
    map.dof[model.jointVIndex(j)] = m->jnt_dofadr[id];
    map.qpos[model.jointQIndex(j)] = m->jnt_qposadr[id];
  }
  return map;
}

struct MjResult {
  MatX M;
  VecX h;
};

// MuJoCo's M and qfrc_bias at (q, v), permuted into our dof order.
MjResult mujocoMassAndBias(const mjModel* m, mjData* d, const DofMap& map, const VecX& q,
                           const VecX& v) {
  mj_resetData(m, d);
  for (int i = 0; i < q.size(); ++i) d->qpos[map.qpos[i]] = q(i);
  for (int i = 0; i < v.size(); ++i) d->qvel[map.dof[i]] = v(i);
  mj_forward(m, d);
  std::vector<mjtNum> full(m->nv * m->nv);
  mj_fullM(m, full.data(), d->qM);
  MjResult r{MatX(v.size(), v.size()), VecX(v.size())};
  for (int i = 0; i < v.size(); ++i) {
    r.h(i) = d->qfrc_bias[map.dof[i]];
    for (int j = 0; j < v.size(); ++j) r.M(i, j) = full[map.dof[i] * m->nv + map.dof[j]];
  }
  return r;
}

struct Case {
  const char* name;
  Model model;
};

std::vector<Case> crossCheckModels(std::mt19937& rng) {
  std::vector<Case> cases;
  cases.push_back({"quadruped_floating", makeQuadruped(rng, true)});
  cases.push_back({"quadruped_fixed", makeQuadruped(rng, false)});
  cases.push_back({"chain3_floating", makeChain(rng, 3, true)});
  cases.push_back({"chain3_fixed", makeChain(rng, 3, false)});
  return cases;
}

}  // namespace

// Our M and h against MuJoCo's on the same state: max relative errors over `trials` states.
struct Worst {
  double M = 0, h = 0;
};

Worst compareWithMujoco(const Model& model, const mjModel* mm, std::mt19937& rng, int trials) {
  MjDataPtr md(mj_makeData(mm));
  const DofMap map = mapDofs(model, mm);
  Data d(model);
  Worst w;
  for (int trial = 0; trial < trials; ++trial) {
    const VecX q = randomConfiguration(model, rng);
    const VecX v = randomVector(model.nv(), rng, 3.0);
    const MjResult ref = mujocoMassAndBias(mm, md.get(), map, q, v);
    w.M = std::max(w.M, relErr(massMatrix(model, d, q), ref.M));
    w.h = std::max(w.h, relErr(biasForces(model, d, q, v), ref.h));
  }
  return w;
}

TEST(MultibodyMujoco, MassMatrixAndBiasMatchMjcf) {
  std::mt19937 rng(100);
  for (Case& c : crossCheckModels(rng)) {
    c.model.gravity_W = Vec3(0.7, -0.4, -9.81);  // not axis-aligned, and written to <option>
    MjModelPtr mm = loadXml(toMjcf(c.model), c.name, ".xml");
    ASSERT_TRUE(mm);
    ASSERT_EQ(mm->nv, c.model.nv());
    ASSERT_EQ(mm->nq, c.model.nq());
    const Worst w = compareWithMujoco(c.model, mm.get(), rng, 25);
    std::printf("[mujoco mjcf] %-20s max rel err M %.2e, h %.2e (25 states)\n", c.name, w.M, w.h);
    // Exact inertia frames on both sides: agreement to round-off (the brief asked for 1e-8).
    EXPECT_LE(w.M, 1e-12) << c.name;
    EXPECT_LE(w.h, 1e-12) << c.name;
    // With fullinertia MuJoCo diagonalises the inertias itself; its Jacobi iteration stops at
    // an absolute off-diagonal of 1e-12 kg·m², which bounds the agreement at about 1e-8.
    MjModelPtr mf = loadXml(toMjcf(c.model, 1e-3, MjcfInertia::kFull), c.name, ".xml");
    ASSERT_TRUE(mf);
    const Worst wf = compareWithMujoco(c.model, mf.get(), rng, 25);
    std::printf("[mujoco mjcf fullinertia] %-20s max rel err M %.2e, h %.2e (25 states)\n", c.name,
                wf.M, wf.h);
    EXPECT_LE(wf.M, 1e-7) << c.name;
    EXPECT_LE(wf.h, 1e-7) << c.name;
  }
}

TEST(MultibodyMujoco, UrdfIsAcceptedAndGivesTheSameDynamics) {
  std::mt19937 rng(101);
  for (Case& c : crossCheckModels(rng)) {
    // A URDF carries no gravity: MuJoCo uses (0, 0, -9.81), as does Model by default.
    ASSERT_EQ(c.model.gravity_W, Vec3(0, 0, -9.81));
    const std::string urdf = io::toUrdf(c.model, c.name);
    MjModelPtr mu = loadXml(urdf, c.name, ".urdf");
    ASSERT_TRUE(mu);
    // MuJoCo's URDF import fixes a parentless root to the world: hinges only.
    ASSERT_EQ(mu->njnt, c.model.numJoints()) << c.name;
    ASSERT_EQ(mu->nv, c.model.numJoints()) << c.name;
    // Our model with its root held at the world origin (the fixed-base twin), and the same twin
    // as MJCF with fullinertia, which MuJoCo compiles through the same inertia code as a URDF.
    Model fixed = c.model;
    fixed.floating_base = false;
    MjModelPtr mf = loadXml(toMjcf(fixed, 1e-3, MjcfInertia::kFull), c.name, ".xml");
    ASSERT_TRUE(mf);
    MjDataPtr du(mj_makeData(mu.get())), df(mj_makeData(mf.get()));
    const DofMap map_u = mapDofs(fixed, mu.get());
    const DofMap map_f = mapDofs(fixed, mf.get());
    Data d(c.model);
    Data dfix(fixed);
    double worst_M = 0, worst_h = 0, worst_mj = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const VecX qj = randomConfiguration(fixed, rng);
      const VecX vj = randomVector(fixed.nv(), rng, 3.0);
      const MjResult ref = mujocoMassAndBias(mu.get(), du.get(), map_u, qj, vj);
      const MjResult ref_mjcf = mujocoMassAndBias(mf.get(), df.get(), map_f, qj, vj);
      worst_mj = std::max({worst_mj, relErr(ref.M, ref_mjcf.M), relErr(ref.h, ref_mjcf.h)});
      worst_M = std::max(worst_M, relErr(massMatrix(fixed, dfix, qj), ref.M));
      worst_h = std::max(worst_h, relErr(biasForces(fixed, dfix, qj, vj), ref.h));
      if (c.model.floating_base) {
        // The joint block of the floating model's M and, with the root at rest at identity
        // orientation, its joint rows of h are those of the fixed twin.
        VecX q(c.model.nq()), v = VecX::Zero(c.model.nv());
        q.head<7>() << 0.3, -0.2, 0.5, 1, 0, 0, 0;
        q.tail(fixed.nq()) = qj;
        v.tail(fixed.nv()) = vj;
        const int nj = fixed.nv();
        worst_M =
            std::max(worst_M, relErr(massMatrix(c.model, d, q).bottomRightCorner(nj, nj), ref.M));
        worst_h = std::max(worst_h, relErr(biasForces(c.model, d, q, v).tail(nj), ref.h));
      }
    }
    std::printf(
        "[mujoco urdf] %-20s vs ours: max rel err M %.2e, h %.2e; vs MJCF fullinertia "
        "in MuJoCo %.2e (20 states)\n",
        c.name, worst_M, worst_h, worst_mj);
    // The URDF reads back exactly as the equivalent MJCF ...
    EXPECT_LE(worst_mj, 1e-13) << c.name;
    // ... and matches our dynamics up to MuJoCo's inertia diagonalisation (see above).
    EXPECT_LE(worst_M, 1e-7) << c.name;
    EXPECT_LE(worst_h, 1e-7) << c.name;
  }
}

// One semi-implicit step against mj_step (Euler integrator; MuJoCo integrates joint damping
// implicitly with M + dt D, as DESIGN.md's scheme does), with joint damping, applied generalized
// forces (qfrc_applied) and link wrenches at the COMs (xfrc_applied), then 200 steps.
TEST(MultibodyMujoco, SemiImplicitStepMatchesMujocoEuler) {
  std::mt19937 rng(102);
  for (bool floating : {true, false}) {
    Model model = makeQuadruped(rng, floating);
    for (int k = 1; k < model.numLinks(); ++k) model.links[k].damping_nms = uniform(rng, 0.0, 2.0);
    const double dt = 2e-3;
    MjModelPtr mm = loadXml(toMjcf(model, dt), floating ? "step_floating" : "step_fixed", ".xml");
    ASSERT_TRUE(mm);
    MjDataPtr md(mj_makeData(mm.get()));
    const DofMap map = mapDofs(model, mm.get());
    Data d(model);
    VecX q = randomConfiguration(model, rng);
    VecX v = randomVector(model.nv(), rng, 2.0);
    const VecX tau = randomVector(model.nv(), rng, 1.0);
    std::vector<LinkWrench> w(model.numLinks());
    for (int k = 0; k < model.numLinks(); ++k) {
      w[k].force_W = randomVec(rng, -3, 3);
      w[k].torque_W = randomVec(rng, -0.5, 0.5);
      w[k].p_LP = model.links[k].p_LCom;  // xfrc_applied acts at the body's COM
    }
    mj_resetData(mm.get(), md.get());
    for (int i = 0; i < q.size(); ++i) md->qpos[map.qpos[i]] = q(i);
    for (int i = 0; i < v.size(); ++i) {
      md->qvel[map.dof[i]] = v(i);
      md->qfrc_applied[map.dof[i]] = tau(i);
    }
    for (int k = 0; k < model.numLinks(); ++k) {
      const int b = mj_name2id(mm.get(), mjOBJ_BODY, model.links[k].name.c_str());
      ASSERT_GE(b, 0);
      for (int i = 0; i < 3; ++i) {
        md->xfrc_applied[6 * b + i] = w[k].force_W(i);
        md->xfrc_applied[6 * b + 3 + i] = w[k].torque_W(i);
      }
    }
    double worst_q = 0, worst_v = 0;
    for (int step = 0; step < 200; ++step) {
      mj_step(mm.get(), md.get());
      semiImplicitStep(model, d, q, v, tau, dt, w, q, v);
      VecX qm(q.size()), vm(v.size());
      for (int i = 0; i < q.size(); ++i) qm(i) = md->qpos[map.qpos[i]];
      for (int i = 0; i < v.size(); ++i) vm(i) = md->qvel[map.dof[i]];
      const double eq = (q - qm).cwiseAbs().maxCoeff();
      const double ev = (v - vm).cwiseAbs().maxCoeff() / vm.cwiseAbs().maxCoeff();
      if (step == 0) {
        EXPECT_LE(eq, 1e-12) << "first step, q";
        EXPECT_LE(ev, 1e-12) << "first step, v";
      }
      worst_q = std::max(worst_q, eq);
      worst_v = std::max(worst_v, ev);
    }
    std::printf(
        "[mujoco step] floating=%d: 200 steps of %.0e s, max |dq| %.2e, max rel |dv| %.2e\n",
        floating, dt, worst_q, worst_v);
    EXPECT_LE(worst_q, 1e-10);
    EXPECT_LE(worst_v, 1e-10);
  }
}
