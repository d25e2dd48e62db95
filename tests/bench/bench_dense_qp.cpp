// The dense QP solver (motion/frame/dense_qp, Goldfarb-Idnani) on seeded random strictly convex
// QPs of the frame-by-frame optimizer's sizes: n variables, m_eq equalities, m_in inequalities
// built around a known feasible point (a third of them tight there), H with a condition number
// between 10 and 1e4 (tests/motion/frame/random_qp.h). One solve per benchmark iteration,
// including the Cholesky factorization of H and the workspace set-up.
//   BM_DenseQp_skinbot/n/m_eq/m_in/g_scale: solveDenseQp; g_scale 10 leaves most of n
//     inequalities active (the hard case), 1 fewer. Counters: qp_iterations (additions, dual and
//     partial steps), active (active inequalities at the solution).
//   BM_DenseQpFewActive_skinbot/n/m_eq/m_in: the feasible point near the unconstrained minimum
//     (random_qp.h randomQpNearOptimum), so that few inequalities end active.
//   BM_DenseQp_ipopt/n/m_eq/m_in/g_scale: the same QP through motion/ipopt_solver (dense Jacobian
//   and
//     Hessian, MUMPS), for scale; counter ipopt_iterations.
//   build/tests/bench/bench_dense_qp --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <random>

#include "motion/frame/dense_qp.h"
#include "motion/frame/dense_qp_nlp.h"
#include "motion/frame/random_qp.h"
#include "motion/ipopt_solver.h"

namespace {
using namespace skinbot;
using namespace skinbot::motion;

DenseQp benchQp(const benchmark::State& state) {
  std::mt19937 rng(1234);
  return randomFeasibleQp(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                          static_cast<int>(state.range(2)), rng,
                          static_cast<double>(state.range(3)));
}

void BM_DenseQp_skinbot(benchmark::State& state) {
  const DenseQp qp = benchQp(state);
  QpResult r;
  for (auto _ : state) {
    r = solveDenseQp(qp);
    benchmark::DoNotOptimize(r.x.data());
  }
  if (r.status != QpStatus::kOptimal) state.SkipWithError(r.message.c_str());
  state.counters["qp_iterations"] = r.iterations;
  state.counters["active"] = static_cast<double>(r.active_in.size());
}
BENCHMARK(BM_DenseQp_skinbot)
    ->Args({30, 5, 60, 10})
    ->Args({60, 10, 120, 10})
    ->Args({100, 10, 200, 1})
    ->Args({100, 0, 200, 10})
    ->Args({100, 10, 200, 10})
    ->Args({200, 20, 400, 1})
    ->Args({200, 20, 400, 10})
    ->Unit(benchmark::kMicrosecond);

void BM_DenseQp_ipopt(benchmark::State& state) {
  const DenseQp qp = benchQp(state);
  DenseQpNlp nlp(qp);
  IpoptResult r;
  for (auto _ : state) {
    r = solveWithIpopt(nlp);
    benchmark::DoNotOptimize(r.x.data());
  }
  if (!r.success) state.SkipWithError(r.status.c_str());
  state.counters["ipopt_iterations"] = r.iterations;
}
/// Few active inequalities: the feasible point 0.05 (per entry) from the unconstrained minimum.
void BM_DenseQpFewActive_skinbot(benchmark::State& state) {
  std::mt19937 rng(1234);
  const DenseQp qp =
      randomQpNearOptimum(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                          static_cast<int>(state.range(2)), 0.05, rng);
  QpResult r;
  for (auto _ : state) {
    r = solveDenseQp(qp);
    benchmark::DoNotOptimize(r.x.data());
  }
  if (r.status != QpStatus::kOptimal) state.SkipWithError(r.message.c_str());
  state.counters["qp_iterations"] = r.iterations;
  state.counters["active"] = static_cast<double>(r.active_in.size());
}
BENCHMARK(BM_DenseQpFewActive_skinbot)
    ->Args({100, 10, 200})
    ->Args({200, 20, 400})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_DenseQp_ipopt)->Args({100, 10, 200, 10})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
