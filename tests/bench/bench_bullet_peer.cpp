// Benchmarks of the Bullet 3.24 peer (tests/peers): one 5 ms coupled step of a skinned two-link
// leg standing on the ground, for comparison with skinbot's own coupled step.
//   BM_CoupledStep_leg_bullet/E        sleeve of 2016 nodes, E in Pa
//   BM_CoupledStep_beetleSize_bullet/E sleeve of 13776 nodes
// Counters: glue drift before Bullet's anchor snap (m) and after it (m), max skin penetration of
// the ground (m), Bullet substeps per step, skin nodes, wall time per Bullet substep (ms).
#include <benchmark/benchmark.h>

#ifdef SKINBOT_HAVE_BULLET_PEER

#include <algorithm>

#include "peers/bullet_peer.h"
#include "peers/peer_meshes.h"

namespace skinbot::peers {
namespace {

using physics::multibody::Link;
using physics::multibody::Model;

/// Fixed-base leg: hip at z = 0.38 m, thigh and shin 0.2 m each along -z, revolute about y;
/// the sleeve ends at z = 0 so its lower rim stands on the ground.
Model standingLeg() { return fixedTwoLinkLeg(0.38); }

void runLeg(benchmark::State& state, int n_around, int n_radial, int n_along) {
  SleeveSpec s;
  s.p_start = Vec3(0, 0, 0.36);
  s.p_end = Vec3(0, 0, 0.0);
  s.inner_radius_m = 0.02;
  s.outer_radius_m = 0.035;
  s.n_around = n_around;
  s.n_radial = n_radial;
  s.n_along = n_along;
  const TetMesh sleeve = makeSleeve(s);
  std::vector<std::pair<int, int>> glue;
  for (int v : sleeveInnerVertices(s, 0.0, 0.4)) glue.emplace_back(v, 1);
  for (int v : sleeveInnerVertices(s, 0.6, 1.0)) glue.emplace_back(v, 2);
  BulletPeerOptions opt;  // explicit, automatic substeps, damping 0: the peer's working setting
  opt.youngs_modulus_pa = static_cast<double>(state.range(0));
  opt.poisson_ratio = 0.46;
  BulletPeer peer(standingLeg(), VecX::Zero(2), sleeve, glue, opt);
  peer.setJointTargets(VecX::Zero(2), 50.0, 2.0);
  double presnap = 0, drift = 0, pen = 0, seconds = 0;
  for (auto _ : state) {
    peer.step();
    const BulletStepReport& r = peer.lastReport();
    presnap = std::max(presnap, r.glue_presnap_drift_max_m);
    drift = std::max(drift, r.glue_drift_max_m);
    pen = std::max(pen, r.penetration_max_m);
    seconds += r.seconds;
    if (peer.blewUp()) {
      state.SkipWithError(peer.blowUpReason().c_str());
      break;
    }
  }
  state.counters["glue_presnap_m"] = presnap;
  state.counters["glue_drift_m"] = drift;
  state.counters["penetration_m"] = pen;
  state.counters["substeps"] = peer.substeps();
  state.counters["nodes"] = peer.numSkinNodes();
  if (state.iterations() > 0)
    state.counters["ms_per_substep"] =
        1e3 * seconds / (static_cast<double>(state.iterations()) * peer.substeps());
}

void BM_CoupledStep_leg_bullet(benchmark::State& state) { runLeg(state, 24, 3, 20); }
void BM_CoupledStep_beetleSize_bullet(benchmark::State& state) { runLeg(state, 56, 5, 40); }

// Explicit substeps grow as sqrt(E): at 9e7 Pa one 5 ms step is thousands of Bullet steps, so
// the iteration counts are fixed small.
BENCHMARK(BM_CoupledStep_leg_bullet)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(20);
BENCHMARK(BM_CoupledStep_leg_bullet)->Arg(90000000)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_CoupledStep_beetleSize_bullet)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace skinbot::peers

#endif  // SKINBOT_HAVE_BULLET_PEER

BENCHMARK_MAIN();
