// Timings of the rigid skeleton dynamics on a 13-link floating quadruped (18 dofs): mass matrix
// + bias forces, forward dynamics and one semi-implicit step, skinbot vs MuJoCo 2.2 on the same
// model (MJCF from the test fixture) and state.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "physics/multibody/bias_forces.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_dynamics.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/semi_implicit_step.h"
#include "physics/multibody/test_models.h"

#ifdef SKINBOT_BENCH_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

using namespace skinbot;
using namespace skinbot::physics::multibody;
using namespace skinbot::multibody_test;

namespace {

struct Fixture {
  Model model;
  VecX q, v, tau;
};

Fixture quadruped() {
  std::mt19937 rng(7);
  Fixture f{makeQuadruped(rng, true), VecX(), VecX(), VecX()};
  for (int k = 1; k < f.model.numLinks(); ++k) f.model.links[k].damping_nms = 0.05;
  f.q = randomConfiguration(f.model, rng);
  f.v = randomVector(f.model.nv(), rng, 1.0);
  f.tau = randomVector(f.model.nv(), rng, 1.0);
  return f;
}

void BM_MassMatrixBias_quadruped_skinbot(benchmark::State& state) {
  const Fixture f = quadruped();
  Data d(f.model);
  for (auto _ : state) {
    forwardKinematics(f.model, d, f.q, f.v);
    computeMassMatrix(f.model, d);
    computeBiasForces(f.model, d);
    benchmark::DoNotOptimize(d.M.data());
    benchmark::DoNotOptimize(d.h.data());
  }
}
BENCHMARK(BM_MassMatrixBias_quadruped_skinbot);

void BM_ForwardDynamics_quadruped_skinbot(benchmark::State& state) {
  const Fixture f = quadruped();
  Data d(f.model);
  for (auto _ : state)
    benchmark::DoNotOptimize(forwardDynamics(f.model, d, f.q, f.v, f.tau).data());
}
BENCHMARK(BM_ForwardDynamics_quadruped_skinbot);

void BM_SemiImplicitStep_quadruped_skinbot(benchmark::State& state) {
  const Fixture f = quadruped();
  Data d(f.model);
  VecX q = f.q, v = f.v;
  for (auto _ : state) {
    semiImplicitStep(f.model, d, f.q, f.v, f.tau, 1e-3, {}, q, v);
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_SemiImplicitStep_quadruped_skinbot);

#ifdef SKINBOT_BENCH_HAVE_MUJOCO

struct MjFixture {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<mjtNum> fullM;
  MjFixture() {
    const Fixture f = quadruped();
    const auto path = std::filesystem::temp_directory_path() /
                      ("skinbot_bench_mb_" + std::to_string(::getpid()) + ".xml");
    std::ofstream(path) << toMjcf(f.model, 1e-3);
    char err[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
    std::filesystem::remove(path);
    if (!m) throw std::runtime_error(std::string("MuJoCo: ") + err);
    d = mj_makeData(m);
    // The fixture's MJCF is written depth-first; map our q/v by joint name.
    const int root = mj_name2id(m, mjOBJ_JOINT, "root");
    for (int i = 0; i < 7; ++i) d->qpos[m->jnt_qposadr[root] + i] = f.q(i);
    for (int i = 0; i < 6; ++i) d->qvel[m->jnt_dofadr[root] + i] = f.v(i);
    for (int j = 0; j < f.model.numJoints(); ++j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, f.model.links[j + 1].joint_name.c_str());
      d->qpos[m->jnt_qposadr[id]] = f.q(f.model.jointQIndex(j));
      d->qvel[m->jnt_dofadr[id]] = f.v(f.model.jointVIndex(j));
      d->qfrc_applied[m->jnt_dofadr[id]] = f.tau(f.model.jointVIndex(j));
    }
    fullM.resize(m->nv * m->nv);
  }
  ~MjFixture() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
};

// The same quantities as the skinbot benchmark: kinematics, CRB mass matrix expanded to dense
// (mj_fullM), velocities and RNEA bias forces (qfrc_bias), without collision or constraints.
void BM_MassMatrixBias_quadruped_mujoco(benchmark::State& state) {
  MjFixture f;
  for (auto _ : state) {
    mj_kinematics(f.m, f.d);
    mj_comPos(f.m, f.d);
    mj_crb(f.m, f.d);
    mj_fullM(f.m, f.fullM.data(), f.d->qM);
    mj_comVel(f.m, f.d);
    mj_rne(f.m, f.d, 0, f.d->qfrc_bias);
    benchmark::DoNotOptimize(f.fullM.data());
    benchmark::DoNotOptimize(f.d->qfrc_bias);
  }
}
BENCHMARK(BM_MassMatrixBias_quadruped_mujoco);

// mj_forward (all stages, contacts disabled) for comparison with forwardDynamics.
void BM_Forward_quadruped_mujoco(benchmark::State& state) {
  MjFixture f;
  for (auto _ : state) {
    mj_forward(f.m, f.d);
    benchmark::DoNotOptimize(f.d->qacc);
  }
}
BENCHMARK(BM_Forward_quadruped_mujoco);

// mj_step with the Euler integrator (implicit damping), the scheme of semiImplicitStep. The
// state is reset each iteration so every step starts from the same state.
void BM_Step_quadruped_mujoco(benchmark::State& state) {
  MjFixture f;
  std::vector<mjtNum> qpos(f.d->qpos, f.d->qpos + f.m->nq), qvel(f.d->qvel, f.d->qvel + f.m->nv);
  for (auto _ : state) {
    std::copy(qpos.begin(), qpos.end(), f.d->qpos);
    std::copy(qvel.begin(), qvel.end(), f.d->qvel);
    mj_step(f.m, f.d);
    benchmark::DoNotOptimize(f.d->qpos);
  }
}
BENCHMARK(BM_Step_quadruped_mujoco);

#endif

}  // namespace

BENCHMARK_MAIN();
