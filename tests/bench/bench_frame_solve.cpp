// One frame of the frame-by-frame optimizer, solved uncondensed vs condensed (seed paper: the
// condensed solver was about 50x faster). The optimizer needs dq and the skin motion for many
// trial vectors (tau, contact forces) per frame; a QP takes about kEvaluations of them.
//   BM_FrameSolve_uncondensed_skinbot/V: factor the full linearized KKT system of DESIGN.md
//     (skeleton + skin + glue multipliers, n = nv + 3 #V + 3 #glue; UMFPACK sparse LU, since
//     the system is indefinite) once, then one sparse solve per evaluation.
//   BM_FrameSolve_uncondensedEliminated_skinbot/V: the same without the KKT LU, using the glue
//     elimination (Cholesky of the free skin + nv-column Schur complement per frame, one sparse
//     solve per evaluation): the stronger uncondensed baseline.
//   BM_FrameSolve_condensed_skinbot/V: condenseFrame once (one Cholesky factorization of the
//     free skin and one multi-column solve), then per evaluation two small dense mat-vecs
//     (dq and the selected skin positions).
// Counters: per-frame ms, per-evaluation us, and (condensed) the per-evaluation and
// per-frame ratios against both uncondensed paths measured in the same run, and the largest
// difference of dq between the two (they solve the same linear system).
// Default size 3000 skin vertices; SKINBOT_FULL=1 adds the beetle's 14,152.
//   OPENBLAS_NUM_THREADS=2 build/tests/bench/bench_frame_solve --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <Eigen/UmfPackSupport>
#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>

#include "design/robot_spec.h"
#include "physics/coupling/coupled_step.h"
#include "pipeline/skinned_robot.h"

namespace {
using namespace skinbot;
namespace cp = skinbot::physics::coupling;
constexpr int kEvaluations = 50;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Frame {
  pipeline::SkinnedRobot sr;
  std::unique_ptr<cp::CoupledData> d;
  std::vector<int> contact, selected;
  std::vector<VecX> trials;  ///< kEvaluations vectors [tau (nj); f (3 #contact)]
};

Frame& frame(int vertices) {
  static std::map<int, std::unique_ptr<Frame>> cache;
  auto& f = cache[vertices];
  if (f) return *f;
  f = std::make_unique<Frame>();
  const design::RobotSpec robot =
      design::loadRobot(design::dataDir() / "robots" / "beetle" / "robot.toml");
  pipeline::SkinnedRobotOptions o;
  o.skin_vertices = vertices;
  f->sr = pipeline::buildSkinnedRobot(robot, o);
  f->d = std::make_unique<cp::CoupledData>(f->sr.model, f->sr.q0);
  for (int v : f->sr.model.contact.candidates)
    if (f->sr.design.shell.tets.V(v, 2) < 1.5e-3) f->contact.push_back(v);
  for (const auto& p : f->sr.design.soles) f->selected.push_back(p.vertices.front());
  const int nj = f->sr.model.skeleton.numJoints();
  const int nf = 3 * static_cast<int>(f->contact.size());
  for (int e = 0; e < kEvaluations; ++e) {
    VecX t(nj + nf);
    for (int i = 0; i < t.size(); ++i) t[i] = (i < nj ? 0.5 : 0.05) * std::sin(1.0 + e + 0.37 * i);
    f->trials.push_back(t);
  }
  return *f;
}

/// The KKT matrix (both triangles) and the constant right-hand side at the linearization point
/// that condenseFrame leaves in data (the predictor; every joint torque-driven, no contact).
struct Kkt {
  Eigen::SparseMatrix<double> K;
  VecX rhs0;
  int nv = 0, nx = 0, base = 0;
};

Kkt buildKkt(const cp::CoupledModel& m, cp::CoupledData& d) {
  Kkt k;
  const double dt = m.timestep_s;
  const int nv = m.skeleton.nv(), nx = m.skin.numDofs(), ng = static_cast<int>(m.glue.size());
  k.nv = nv, k.nx = nx, k.base = m.skeleton.floating_base ? 6 : 0;
  std::vector<Eigen::Triplet<double>> t;
  const MatX Ar = d.mb.M / (dt * dt) + MatX(d.mb.damping.asDiagonal()) / dt;
  for (int i = 0; i < nv; ++i)
    for (int j = 0; j < nv; ++j) t.emplace_back(i, j, Ar(i, j));
  for (int col = 0; col < d.H.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.H, col); it; ++it) {
      t.emplace_back(nv + static_cast<int>(it.row()), nv + col, it.value());
      if (it.row() != col) t.emplace_back(nv + col, nv + static_cast<int>(it.row()), it.value());
    }
  for (int i = 0; i < ng; ++i)
    for (int a = 0; a < 3; ++a) {
      const int row = nv + nx + 3 * i + a, dof = 3 * m.glue[static_cast<size_t>(i)].vertex + a;
      for (int j = 0; j < nv; ++j) {
        t.emplace_back(row, j, -d.Jg(3 * i + a, j));
        t.emplace_back(j, row, -d.Jg(3 * i + a, j));
      }
      t.emplace_back(row, nv + dof, 1.0);
      t.emplace_back(nv + dof, row, 1.0);
    }
  const int n = nv + nx + 3 * ng;
  k.K.resize(n, n);
  k.K.setFromTriplets(t.begin(), t.end());
  k.rhs0 = VecX::Zero(n);
  k.rhs0.head(nv) = -(d.mb.damping.cwiseProduct(d.v) + d.mb.h);
  k.rhs0.segment(nv, nx) = -d.grad;
  return k;
}

struct Uncondensed {
  double factor_s = 0, solve_s = 0;
  std::vector<VecX> dq;
};

Uncondensed runUncondensed(Frame& f) {
  const cp::CoupledModel& m = f.sr.model;
  cp::condenseFrame(m, *f.d, f.contact, f.selected);  // leaves the linearized system in data
  Uncondensed u;
  double t0 = now();
  const Kkt k = buildKkt(m, *f.d);
  Eigen::UmfPackLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(k.K);
  if (lu.info() != Eigen::Success) throw std::runtime_error("UMFPACK failed on the KKT system");
  u.factor_s = now() - t0;
  const int nj = m.skeleton.numJoints();
  t0 = now();
  VecX rhs(k.rhs0.size());
  for (const VecX& trial : f.trials) {
    rhs = k.rhs0;
    rhs.segment(k.base, nj) += trial.head(nj);
    for (size_t c = 0; c < f.contact.size(); ++c)
      rhs.segment<3>(k.nv + 3 * f.contact[c]) += trial.segment<3>(nj + 3 * static_cast<int>(c));
    const VecX sol = lu.solve(rhs);
    u.dq.push_back(f.d->v * m.timestep_s + sol.head(k.nv));
  }
  u.solve_s = now() - t0;
  return u;
}

/// Uncondensed, but with skinbot's exact glue elimination instead of the KKT LU: per frame the
/// Cholesky factor of the free skin and the nv-column Schur complement; per evaluation one
/// sparse triangular solve pair for the new skin right-hand side and a small dense solve.
Uncondensed runEliminated(Frame& f) {
  const cp::CoupledModel& m = f.sr.model;
  cp::CoupledData& d = *f.d;
  Uncondensed u;
  double t0 = now();
  cp::condenseFrame(m, d, std::vector<int>{}, std::vector<int>{});  // assembly + factorization
  const MatX Y = d.factor.solve(d.P);
  const Eigen::LDLT<MatX> schur(MatX(d.S - d.P.transpose() * Y));
  VecX gF = d.grad;
  for (int i = 0; i < gF.size(); ++i)
    if (d.constrained_dof[static_cast<size_t>(i)]) gF[i] = 0.0;
  u.factor_s = now() - t0;
  const int nj = m.skeleton.numJoints(), base = m.skeleton.floating_base ? 6 : 0;
  t0 = now();
  VecX rhs, z;
  for (const VecX& trial : f.trials) {
    rhs = gF;
    for (size_t c = 0; c < f.contact.size(); ++c)
      rhs.segment<3>(3 * f.contact[c]) -= trial.segment<3>(nj + 3 * static_cast<int>(c));
    d.factor.solve(rhs, z);
    VecX r = -d.g_w + d.P.transpose() * z;
    r.segment(base, nj) += trial.head(nj);
    const VecX dw = schur.solve(r);
    const VecX dy = -z - Y * dw;  // the skin motion the objective needs
    benchmark::DoNotOptimize(dy.data());
    u.dq.push_back(d.v * m.timestep_s + dw);
  }
  u.solve_s = now() - t0;
  return u;
}

struct Condensed {
  double condense_s = 0, eval_s = 0;
  std::vector<VecX> dq;
};

Condensed runCondensed(Frame& f) {
  Condensed c;
  const int nj = f.sr.model.skeleton.numJoints();
  double t0 = now();
  const cp::CondensedFrame cf = cp::condenseFrame(f.sr.model, *f.d, f.contact, f.selected);
  c.condense_s = now() - t0;
  t0 = now();
  VecX x;
  for (const VecX& trial : f.trials) {
    c.dq.push_back(cf.dq0 + cf.DQ_tau * trial.head(nj) + cf.DQ_f * trial.tail(trial.size() - nj));
    x = cf.x0 + cf.X_tau * trial.head(nj) + cf.X_f * trial.tail(trial.size() - nj);
    benchmark::DoNotOptimize(x.data());
  }
  c.eval_s = now() - t0;
  return c;
}

void BM_FrameSolve_uncondensed_skinbot(benchmark::State& state) {
  Frame& f = frame(static_cast<int>(state.range(0)));
  double fac = 0, sol = 0;
  int n = 0;
  for (auto _ : state) {
    const Uncondensed u = runUncondensed(f);
    fac += u.factor_s, sol += u.solve_s, ++n;
  }
  state.counters["factor_ms"] = 1e3 * fac / n;
  state.counters["eval_us"] = 1e6 * sol / (n * kEvaluations);
  state.counters["frame_ms"] = 1e3 * (fac + sol) / n;
  state.counters["nodes"] = f.sr.model.skin.numVertices();
  state.counters["unknowns"] = f.sr.model.skeleton.nv() + f.sr.model.skin.numDofs() +
                               3.0 * static_cast<double>(f.sr.model.glue.size());
}

void BM_FrameSolve_uncondensedEliminated_skinbot(benchmark::State& state) {
  Frame& f = frame(static_cast<int>(state.range(0)));
  double fac = 0, sol = 0;
  int n = 0;
  for (auto _ : state) {
    const Uncondensed u = runEliminated(f);
    fac += u.factor_s, sol += u.solve_s, ++n;
  }
  state.counters["factor_ms"] = 1e3 * fac / n;
  state.counters["eval_us"] = 1e6 * sol / (n * kEvaluations);
  state.counters["frame_ms"] = 1e3 * (fac + sol) / n;
  state.counters["nodes"] = f.sr.model.skin.numVertices();
}

void BM_FrameSolve_condensed_skinbot(benchmark::State& state) {
  Frame& f = frame(static_cast<int>(state.range(0)));
  // References on the same frame, outside the timing: the KKT LU and the eliminated solve.
  const Uncondensed u = runUncondensed(f);
  const Uncondensed ue = runEliminated(f);
  double con = 0, ev = 0, mismatch = 0;
  int n = 0;
  for (auto _ : state) {
    const Condensed c = runCondensed(f);
    con += c.condense_s, ev += c.eval_s, ++n;
    for (int e = 0; e < kEvaluations; ++e)
      mismatch = std::max(mismatch, (c.dq[e] - u.dq[e]).cwiseAbs().maxCoeff());
  }
  const double eval_c = ev / (n * kEvaluations), eval_u = u.solve_s / kEvaluations;
  state.counters["condense_ms"] = 1e3 * con / n;
  state.counters["eval_us"] = 1e6 * eval_c;
  state.counters["frame_ms"] = 1e3 * (con + ev) / n;
  state.counters["per_eval_ratio"] = eval_u / eval_c;
  state.counters["per_frame_ratio"] = (u.factor_s + u.solve_s) / ((con + ev) / n);
  state.counters["dq_mismatch"] = mismatch;
  state.counters["per_eval_ratio_elim"] = (ue.solve_s / kEvaluations) / eval_c;
  state.counters["per_frame_ratio_elim"] = (ue.factor_s + ue.solve_s) / ((con + ev) / n);
  for (int e = 0; e < kEvaluations; ++e)
    mismatch = std::max(mismatch, (ue.dq[e] - u.dq[e]).cwiseAbs().maxCoeff());
  state.counters["dq_mismatch"] = mismatch;
  state.counters["nodes"] = f.sr.model.skin.numVertices();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {3000};
  if (const char* full = std::getenv("SKINBOT_FULL"); full && std::string(full) == "1")
    sizes.push_back(14152);
  for (int v : sizes) {
    benchmark::RegisterBenchmark("BM_FrameSolve_uncondensed_skinbot",
                                 BM_FrameSolve_uncondensed_skinbot)
        ->Arg(v)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    benchmark::RegisterBenchmark("BM_FrameSolve_uncondensedEliminated_skinbot",
                                 BM_FrameSolve_uncondensedEliminated_skinbot)
        ->Arg(v)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    benchmark::RegisterBenchmark("BM_FrameSolve_condensed_skinbot", BM_FrameSolve_condensed_skinbot)
        ->Arg(v)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
