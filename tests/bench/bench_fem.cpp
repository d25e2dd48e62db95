// FEM skin benchmarks on box tet meshes of beetle-skin size (13824 vertices, 41472 dofs), run
// with OPENBLAS_NUM_THREADS set to the core count:
//   *_14k        a skin-like slab 0.4 x 0.4 x 0.02 m, 47 x 47 x 5 cells (48 x 48 x 6 vertices),
//                5 tets per cell = 55225 tets, clamped along its x = 0 side, sagging under gravity
//   *_14k_cube   the solid cube 23^3 cells (24^3 vertices, 60835 tets), clamped at z = 0: the
//                worst case for fill-in, for comparison
#include <benchmark/benchmark.h>

#include <random>

#include "mesh/tet_box.h"
#include "physics/fem/backward_euler.h"
#include "physics/fem/fem_data.h"
#include "physics/fem/fem_model.h"
#include "physics/linalg/sparse_cholesky.h"

using namespace skinbot;
using namespace skinbot::physics;

namespace {

constexpr double kDt = 5e-3;

/// Built once: a box of soft skin material, clamped on one face, and a deformed state.
struct Fixture {
  fem::FemModel model;
  VecX x_deformed;
  Eigen::SparseMatrix<double> A;  // A_d = M/dt^2 + D/dt + K at rest (lower triangle)

  explicit Fixture(bool cube) {
    const TetMesh box = cube ? mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.2, 0.2, 0.2), 23, 23, 23,
                                                mesh::CubeSplit::kFiveTets)
                             : mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.4, 0.4, 0.02), 47, 47, 5,
                                                mesh::CubeSplit::kFiveTets);
    fem::FemModelOptions o;
    for (int v = 0; v < box.numVertices(); ++v) {
      if (box.V(v, cube ? 2 : 0) < 1e-12) o.fixed_vertices.push_back(v);
    }
    o.rayleigh_beta_s = 1e-3;
    fem::NeoHookeanMaterial skin;
    skin.youngs_modulus_pa = 2.0e5;
    skin.poisson_ratio = 0.45;
    skin.density_kg_m3 = 1100.0;
    model = fem::makeFemModel(box, {skin}, {}, o);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    x_deformed = model.elastic.restPositions();
    for (int i = 0; i < x_deformed.size(); ++i) x_deformed[i] += 5e-4 * u(rng);
    fem::FemData data(model);
    fem::linearize(model, data, kDt);  // builds A_d at rest: SPD, the step's pattern
    A = data.system_matrix;
  }
};

const Fixture& fixture() {
  static const Fixture f(false);
  return f;
}

const Fixture& cubeFixture() {
  static const Fixture f(true);
  return f;
}

void BM_FemAssembly_14k(benchmark::State& state, fem::HessianProjection projection) {
  const Fixture& f = fixture();
  auto ws = f.model.elastic.makeWorkspace();
  VecX g;
  Eigen::SparseMatrix<double> H = f.model.elastic.hessianPattern().pattern();
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.model.elastic.evaluate(f.x_deformed, g, &H, projection, ws));
  }
  state.counters["dofs"] = f.model.numDofs();
  state.counters["tets"] = f.model.numTets();
  state.counters["nnz_lower"] = static_cast<double>(H.nonZeros());
}
BENCHMARK_CAPTURE(BM_FemAssembly_14k, analytic_eigen, fem::HessianProjection::kAnalyticEigen)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FemAssembly_14k, element_eigen_12x12, fem::HessianProjection::kElementEigen)
    ->Unit(benchmark::kMillisecond);

void BM_CholmodFactorize(benchmark::State& state, bool cube) {
  const Fixture& f = cube ? cubeFixture() : fixture();
  linalg::SparseCholesky chol;
  chol.analyze(f.A);
  for (auto _ : state) chol.factorize(f.A);  // numeric only; symbolic analysis reused
  state.counters["analyze_s"] = chol.analyzeTimeSeconds();
  state.counters["factor_nnz"] = chol.factorNonZeros();
  state.counters["GFlop"] = chol.factorizationFlops() * 1e-9;
  state.SetLabel(chol.orderingName() + (chol.isSupernodal() ? ", supernodal" : ", simplicial"));
}
BENCHMARK_CAPTURE(BM_CholmodFactorize, slab, false)
    ->Name("BM_CholmodFactorize_14k")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CholmodFactorize, cube, true)
    ->Name("BM_CholmodFactorize_14k_cube")
    ->Unit(benchmark::kMillisecond);

void BM_CholmodSolve_14k(benchmark::State& state) {
  const Fixture& f = fixture();
  linalg::SparseCholesky chol;
  chol.factorize(f.A);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(f.A.rows(), state.range(0));
  Eigen::MatrixXd X;
  for (auto _ : state) {
    chol.solve(B, X);
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_CholmodSolve_14k)
    ->Name("BM_CholmodSolve_14k_1rhs")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CholmodSolve_14k)
    ->Name("BM_CholmodSolve_14k_100rhs")
    ->Arg(100)
    ->Unit(benchmark::kMillisecond);

void BM_FemStep_14k(benchmark::State& state) {
  const Fixture& f = fixture();
  fem::FemData data(f.model);
  // Start every step from the same sagging, moving state so iterations are comparable.
  for (int s = 0; s < 3; ++s) fem::step(f.model, data, kDt);
  const VecX x0 = data.x, v0 = data.v;
  double iterations = 0, assembly = 0, factorization = 0, solve = 0, line_search = 0;
  for (auto _ : state) {
    data.x = x0;
    data.v = v0;
    const fem::StepStats st = fem::step(f.model, data, kDt);
    iterations += st.iterations;
    assembly += st.assembly_s;
    factorization += st.factorization_s;
    solve += st.solve_s;
    line_search += st.line_search_s;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["newton_its"] = iterations / n;
  state.counters["assembly_s"] = assembly / n;
  state.counters["factorize_s"] = factorization / n;
  state.counters["solve_s"] = solve / n;
  state.counters["linesearch_s"] = line_search / n;
}
BENCHMARK(BM_FemStep_14k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
