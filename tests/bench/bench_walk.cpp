// The walking beetle (issue 12): servo-driven trot with feet lifting off and touching down
// (tests/physics/coupling/beetle_walk_fixture.h), the case every motion check runs.
//   BM_CoupledStep_beetleWalk_skinbot/V/R/N  V skin vertices; R: 0 fast path (default options:
//                                          stale-factor PCG of at most N CG iterations, N = 0:
//                                          the default), 1 reference path
//                                          (CoupledSolverOptions::reference), 2 reference +
//                                          simplicial, 3 2 + warm contacts, 4 fast path +
//                                          inexact contact rounds (rejected), 5 the fast path
//                                          before PCG (chord steps on a reused factor)
//   BM_WalkAccuracy_beetle/V/T/R/N         T ms of the walk with the options R, N (as above), the
//                                          reference and the reference at half its force
//                                          tolerance (noise floor);
//                                          counters: largest root (m), joint (rad) and skin
//                                          vertex (m) differences to the reference
// Timed steps start after the gait's 0.1 s ramp-in (untimed). Counters: median and mean step
// (ms), per-step breakdown (assembly, factorization, solves, line search, skeleton; ms), Newton
// iterations, factorizations and contact rounds per step. Run:
//   OPENBLAS_NUM_THREADS=1 build/tests/bench/bench_walk --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include "physics/coupling/beetle_walk_fixture.h"
#include "physics/coupling/coupled_step.h"

namespace {
using namespace skinbot;
namespace cp = skinbot::physics::coupling;

const test::BeetleWalk& walk(int vertices) {
  static std::map<int, std::unique_ptr<test::BeetleWalk>> cache;
  auto& b = cache[vertices];
  if (!b) b = std::make_unique<test::BeetleWalk>(test::makeBeetleWalk(vertices));
  return *b;
}

/// The motion checks' Newton budget (motion/track_plan.cpp: newton_iterations = 8).
physics::fem::NewtonOptions checkNewton() {
  physics::fem::NewtonOptions n;
  n.max_iterations = 8;
  return n;
}

/// R of the benchmark: 1 the reference, 2 the reference with a simplicial factor, 3 that with
/// warm-started contact labels (rejected: another active set, see coupled_data.h), 0 the
/// defaults (supernodal factor, stale-factor PCG with at most `pcg_iterations` CG iterations,
/// 0: the default), 4 the defaults with inexact contact rounds (rejected for the same reason,
/// see coupled_data.h), 5 the defaults without PCG (chord steps on a reused factor).
cp::CoupledSolverOptions solverOptions(int r, int pcg_iterations = 0) {
  if (r == 0) {  // the defaults: stale-factor PCG, N = 0: its default iteration limit
    cp::CoupledSolverOptions o;
    if (pcg_iterations > 0) o.stale_factor_pcg_iterations = pcg_iterations;
    return o;
  }
  if (r == 5) {  // the defaults before PCG: chord steps on a reused factor
    cp::CoupledSolverOptions o;
    o.stale_factor_pcg_iterations = 0;
    return o;
  }
  if (r == 4) {
    cp::CoupledSolverOptions o;
    o.inexact_round_iterations = 2;
    return o;
  }
  cp::CoupledSolverOptions o = cp::CoupledSolverOptions::reference();
  o.simplicial_factor = r >= 2;
  o.warm_start_contacts = r >= 3;
  return o;
}

void BM_CoupledStep_beetleWalk_skinbot(benchmark::State& state) {
  const test::BeetleWalk& b = walk(static_cast<int>(state.range(0)));
  const cp::CoupledSolverOptions so =
      solverOptions(static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  const physics::fem::NewtonOptions newton = checkNewton();
  cp::CoupledData d(b.model, b.q0);
  const int ramp_steps = static_cast<int>(std::lround(b.ramp_s / b.model.timestep_s));
  int step = 0;
  for (; step < ramp_steps; ++step)
    cp::coupledStep(b.model, d, test::walkActuation(b, step), newton, so);
  std::vector<cp::CoupledStepReport> reps;
  for (auto _ : state) {
    const cp::Actuation act = test::walkActuation(b, step++);
    reps.push_back(cp::coupledStep(b.model, d, act, newton, so));
  }
  std::vector<double> t;
  double a = 0, f = 0, s = 0, ls = 0, k = 0, it = 0, nf = 0, rounds = 0, stick = 0;
  double cg = 0, cg_it = 0, pcg_dir = 0, pcg_abandoned = 0;
  for (const auto& r : reps) {
    t.push_back(r.total_s);
    cg += r.cg_s, cg_it += r.cg_iterations, pcg_dir += r.pcg_directions;
    pcg_abandoned += r.pcg_abandoned;
    a += r.assembly_s, f += r.factorization_s, s += r.solve_s, ls += r.line_search_s;
    k += r.skeleton_s, it += r.newton_iterations, nf += r.factorizations;
    rounds += r.contact_rounds, stick += r.stick_contacts + r.slide_contacts;
  }
  std::sort(t.begin(), t.end());
  const double n = std::max<double>(1.0, static_cast<double>(reps.size()));
  double total = 0;
  for (double x : t) total += x;
  state.counters["median_ms"] = t.empty() ? 0 : 1e3 * t[t.size() / 2];
  state.counters["mean_ms"] = 1e3 * total / n;
  state.counters["assembly_ms"] = 1e3 * a / n;
  state.counters["factorize_ms"] = 1e3 * f / n;
  state.counters["solve_ms"] = 1e3 * s / n;
  state.counters["linesearch_ms"] = 1e3 * ls / n;
  state.counters["cg_ms"] = 1e3 * cg / n;
  state.counters["cg_it"] = cg_it / n;
  state.counters["pcg_dir"] = pcg_dir / n;
  state.counters["pcg_abandoned"] = pcg_abandoned / n;
  state.counters["skeleton_ms"] = 1e3 * k / n;
  state.counters["newton_it"] = it / n;
  state.counters["factorizations"] = nf / n;
  state.counters["contact_rounds"] = rounds / n;
  state.counters["contacts"] = stick / n;
  state.counters["nodes"] = b.model.skin.numVertices();
}

/// The walk's states, every step, for `steps` steps.
std::vector<test::WalkSample> runWalk(const test::BeetleWalk& b, int steps,
                                      const physics::fem::NewtonOptions& newton,
                                      const cp::CoupledSolverOptions& so, double* seconds) {
  cp::CoupledData d(b.model, b.q0);
  std::vector<test::WalkSample> out;
  const int nj = b.model.skeleton.numJoints();
  double t = 0;
  for (int s = 0; s < steps; ++s) {
    t += cp::coupledStep(b.model, d, test::walkActuation(b, s), newton, so).total_s;
    out.push_back({d.q.head<3>(), d.q.tail(nj), d.fem.x});
  }
  if (seconds) *seconds = t;
  return out;
}

void BM_WalkAccuracy_beetle(benchmark::State& state) {
  const test::BeetleWalk& b = walk(static_cast<int>(state.range(0)));
  const int steps = static_cast<int>(std::lround(1e-3 * state.range(1) / b.model.timestep_s));
  const physics::fem::NewtonOptions newton = checkNewton();
  cp::CoupledSolverOptions perturbed = cp::CoupledSolverOptions::reference();
  perturbed.force_tolerance_fraction *= 0.5;
  double t_ref = 0, t_fast = 0;
  for (auto _ : state) {
    const auto ref = runWalk(b, steps, newton, cp::CoupledSolverOptions::reference(), &t_ref);
    const auto noise = runWalk(b, steps, newton, perturbed, nullptr);
    const auto fast = runWalk(
        b, steps, newton,
        solverOptions(static_cast<int>(state.range(2)), static_cast<int>(state.range(3))), &t_fast);
    const test::WalkDifference dn = test::compareWalks(ref, noise);
    const test::WalkDifference df = test::compareWalks(ref, fast);
    state.counters["noise_root_m"] = dn.root_m;
    state.counters["noise_joint_rad"] = dn.joint_rad;
    state.counters["noise_skin_m"] = dn.skin_m;
    state.counters["fast_root_m"] = df.root_m;
    state.counters["fast_joint_rad"] = df.joint_rad;
    state.counters["fast_skin_m"] = df.skin_m;
    state.counters["ref_step_ms"] = 1e3 * t_ref / steps;
    state.counters["fast_step_ms"] = 1e3 * t_fast / steps;
    state.counters["root_travel_m"] = (ref.back().root - b.q0.head<3>()).norm();
  }
  state.counters["nodes"] = b.model.skin.numVertices();
}

BENCHMARK(BM_CoupledStep_beetleWalk_skinbot)
    ->Args({1500, 1, 0})
    ->Args({1500, 2, 0})
    ->Args({1500, 3, 0})
    ->Args({1500, 5, 0})
    ->Args({1500, 0, 0})
    ->Args({1500, 0, 20})
    ->Args({1500, 0, 60})
    ->Args({1500, 4, 0})
    ->Args({3000, 1, 0})
    ->Args({3000, 5, 0})
    ->Args({3000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(20);
BENCHMARK(BM_WalkAccuracy_beetle)
    ->Args({1000, 500, 0, 0})
    ->Args({1000, 500, 5, 0})
    ->Args({1000, 500, 2, 0})
    ->Args({1000, 500, 4, 0})
    ->Args({1500, 1000, 0, 0})
    ->Args({1500, 1000, 5, 0})
    ->Args({3000, 200, 0, 0})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
