// skinbot's coupled step, side by side with bench_bullet_peer.cpp on the same meshes:
//   BM_CoupledStep_leg_skinbot/E         = BM_CoupledStep_leg_bullet/E (sleeve, 2016 nodes)
//   BM_CoupledStep_beetleSize_skinbot/E  = BM_CoupledStep_beetleSize_bullet/E (13776 nodes)
//   BM_CoupledStep_beetle_skinbot/V/C    the beetle's own skin shell with V vertices, standing;
//                                        C: 0 none, 1 capsules, 2 capsules + self, 3 self
//   BM_Condensation_beetle_skinbot/V/P   condensed frame, P: 0 per-vertex, 1 per-patch forces
// Counters: per-step breakdown (assembly, factorization, solves, skeleton; ms), Newton
// iterations, contact rounds, glue violation (m), penetration (m). Run on an idle machine:
//   OPENBLAS_NUM_THREADS=2 build/tests/bench/bench_coupled --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>

#include "design/robot_spec.h"
#include "peers/peer_meshes.h"
#include "physics/coupling/coupled_step.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"
#include "pipeline/skin_collisions.h"
#include "pipeline/skinned_robot.h"

namespace {
using namespace skinbot;
namespace cp = skinbot::physics::coupling;

/// Same fixed-base leg as bench_bullet_peer.cpp: hip at z = 0.38 m, thigh and shin 0.2 m.
physics::multibody::Model standingLeg() { return peers::fixedTwoLinkLeg(0.38); }

void report(benchmark::State& state, const std::vector<cp::CoupledStepReport>& reps) {
  double a = 0, f = 0, s = 0, k = 0, it = 0, rounds = 0, glue = 0, pen = 0;
  for (const auto& r : reps) {
    a += r.assembly_s, f += r.factorization_s, s += r.solve_s, k += r.skeleton_s;
    it += r.newton_iterations, rounds += r.contact_rounds;
    glue = std::max(glue, r.glue_violation_max_m), pen = std::max(pen, r.penetration_max_m);
  }
  const double n = std::max<double>(1.0, static_cast<double>(reps.size()));
  state.counters["assembly_ms"] = 1e3 * a / n;
  state.counters["factorize_ms"] = 1e3 * f / n;
  state.counters["solve_ms"] = 1e3 * s / n;
  state.counters["skeleton_ms"] = 1e3 * k / n;
  state.counters["newton_it"] = it / n;
  state.counters["contact_rounds"] = rounds / n;
  state.counters["glue_violation_m"] = glue;
  state.counters["penetration_m"] = pen;
}

void runLeg(benchmark::State& state, int n_around, int n_radial, int n_along) {
  peers::SleeveSpec sp;
  sp.p_start = Vec3(0, 0, 0.36);
  sp.p_end = Vec3(0, 0, 0.0);
  sp.inner_radius_m = 0.02;
  sp.outer_radius_m = 0.035;
  sp.n_around = n_around;
  sp.n_radial = n_radial;
  sp.n_along = n_along;
  const TetMesh sleeve = peers::makeSleeve(sp);
  std::vector<std::pair<int, int>> vl;
  for (int v : peers::sleeveInnerVertices(sp, 0.0, 0.4)) vl.emplace_back(v, 1);
  for (int v : peers::sleeveInnerVertices(sp, 0.6, 1.0)) vl.emplace_back(v, 2);
  cp::CoupledModel m;
  m.skeleton = standingLeg();
  physics::fem::NeoHookeanMaterial mat;
  mat.youngs_modulus_pa = static_cast<double>(state.range(0));
  mat.poisson_ratio = 0.46;
  mat.density_kg_m3 = 1100;
  m.skin = physics::fem::makeFemModel(sleeve, {mat}, {});
  const VecX q0 = VecX::Zero(2);
  m.glue = cp::glueAtConfiguration(m.skeleton, q0, sleeve.V, vl);
  m.servo.kp_nm_per_rad = 50;
  m.servo.kd_nms_per_rad = 2;
  cp::CoupledData d(m, q0);
  cp::Actuation act;
  act.drive.assign(2, cp::JointDrive::kServo);
  act.target_rad = VecX::Zero(2);
  std::vector<cp::CoupledStepReport> reps;
  for (auto _ : state) reps.push_back(cp::coupledStep(m, d, act));
  report(state, reps);
  state.counters["nodes"] = m.skin.numVertices();
}

void BM_CoupledStep_leg_skinbot(benchmark::State& state) { runLeg(state, 24, 3, 20); }
void BM_CoupledStep_beetleSize_skinbot(benchmark::State& state) { runLeg(state, 56, 5, 40); }

/// Capsules along every link's printed segment (startW..endW, radius = half the printed width),
/// tested against the skin's inner surface; and/or self-collision of the outer surface.
void addCollisions(pipeline::SkinnedRobot& sr, const design::RobotSpec& robot, int mode) {
  // 0 none, 1 bracing capsules, 2 capsules + self-collision, 3 self-collision only.
  constexpr pipeline::SkinCollisions kModes[] = {
      pipeline::SkinCollisions::kNone, pipeline::SkinCollisions::kBracing,
      pipeline::SkinCollisions::kAll, pipeline::SkinCollisions::kSelf};
  pipeline::addSkinCollisions(sr, robot, kModes[std::clamp(mode, 0, 3)]);
}

/// Standing beetle held by its servos. Second argument: 0 no collisions, 1 skin-bracing
/// capsules, 2 capsules + skin self-collision, 3 self-collision only (counters: active pairs,
/// collision ms).
void BM_CoupledStep_beetle_skinbot(benchmark::State& state) {
  const design::RobotSpec robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml");
  pipeline::SkinnedRobotOptions o;
  o.skin_vertices = static_cast<int>(state.range(0));
  pipeline::SkinnedRobot sr = pipeline::buildSkinnedRobot(robot, o);
  addCollisions(sr, robot, static_cast<int>(state.range(1)));
  cp::CoupledData d(sr.model, sr.q0);
  cp::Actuation act;
  act.drive.assign(static_cast<size_t>(sr.model.skeleton.numJoints()), cp::JointDrive::kServo);
  act.target_rad = sr.q0.tail(sr.model.skeleton.numJoints());
  std::vector<cp::CoupledStepReport> reps;
  for (auto _ : state) reps.push_back(cp::coupledStep(sr.model, d, act));
  report(state, reps);
  double col = 0, caps = 0, self = 0, cand = 0;
  for (const auto& r : reps)
    col += r.collision_s, caps += r.capsule_contacts, self += r.self_contacts,
        cand += r.self_candidates;
  const double n = std::max<double>(1.0, static_cast<double>(reps.size()));
  state.counters["collision_ms"] = 1e3 * col / n;
  state.counters["capsule_pairs"] = caps / n;
  state.counters["self_pairs"] = self / n;
  state.counters["self_candidates"] = cand / n;
  state.counters["nodes"] = sr.model.skin.numVertices();
}

/// The condensed frame of the standing beetle (contact forces on the sole vertices as
/// variables) against one numeric factorization of the same skin matrix. Second argument:
/// 0 per-vertex contact forces (every sole vertex below 1.5 mm), 1 per-patch (the 5 sole
/// patches per foot, each patch force spread over its vertices by lumped mass).
void BM_Condensation_beetle_skinbot(benchmark::State& state) {
  const design::RobotSpec robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml");
  pipeline::SkinnedRobotOptions o;
  o.skin_vertices = static_cast<int>(state.range(0));
  const pipeline::SkinnedRobot sr = pipeline::buildSkinnedRobot(robot, o);
  const bool per_patch = state.range(1) == 1;
  cp::CoupledData d(sr.model, sr.q0);
  std::vector<int> contact, selected;
  std::vector<cp::ContactGroup> groups;
  if (per_patch) {
    groups = sr.sole_groups;
  } else {
    for (int v : sr.model.contact.candidates)
      if (sr.design.shell.tets.V(v, 2) < 1.5e-3) contact.push_back(v);
  }
  for (const auto& p : sr.design.soles) selected.push_back(p.vertices.front());
  double fact = 0, solve = 0, total = 0;
  int n = 0;
  for (auto _ : state) {
    const cp::CondensedFrame cf = per_patch ? cp::condenseFrame(sr.model, d, groups, selected)
                                            : cp::condenseFrame(sr.model, d, contact, selected);
    fact += cf.factorization_s, solve += cf.solve_s, total += cf.total_s, ++n;
  }
  state.counters["factorize_ms"] = 1e3 * fact / n;
  state.counters["solve_ms"] = 1e3 * solve / n;
  state.counters["condense_ms"] = 1e3 * total / n;
  state.counters["condense_per_factorization"] = total / fact;
  const double nf = per_patch ? groups.size() : contact.size();
  state.counters["rhs"] = static_cast<double>(sr.model.skeleton.nv() + 1) + 3 * nf;
  state.counters["nodes"] = sr.model.skin.numVertices();
}

BENCHMARK(BM_Condensation_beetle_skinbot)
    ->Args({3000, 0})
    ->Args({3000, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_Condensation_beetle_skinbot)
    ->Args({14152, 0})
    ->Args({14152, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_CoupledStep_leg_skinbot)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(20);
BENCHMARK(BM_CoupledStep_leg_skinbot)->Arg(90000000)->Unit(benchmark::kMillisecond)->Iterations(20);
BENCHMARK(BM_CoupledStep_beetleSize_skinbot)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_CoupledStep_beetleSize_skinbot)
    ->Arg(90000000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_CoupledStep_beetle_skinbot)
    ->Args({3000, 0})
    ->Args({3000, 1})
    ->Args({3000, 2})
    ->Args({3000, 3})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);
BENCHMARK(BM_CoupledStep_beetle_skinbot)
    ->Args({14152, 0})
    ->Args({14152, 1})
    ->Args({14152, 2})
    ->Args({14152, 3})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
