#include "physics/fem/elastic_energy.h"

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <thread>

#include "core/error.h"

namespace skinbot::physics::fem {
namespace {

/// Below this many tets the second thread costs more than it saves.
constexpr int kMinTetsForThreads = 2048;

Mat43 gatherTet(const Eigen::Ref<const VecX>& x, const MatX4i& T, int t) {
  Mat43 xl;
  for (int a = 0; a < 4; ++a) xl.row(a) = x.segment<3>(3 * T(t, a)).transpose();
  return xl;
}

}  // namespace

double tetElasticEnergy(const NeoHookean& material, const Mat43& grad_N, double rest_volume,
                        const Mat43& x_local, Vec12* gradient, Mat12* hessian,
                        HessianProjection projection) {
  const Mat3 F = deformationGradient(x_local, grad_N);
  const double psi = material.energyDensity(F);
  if (!std::isfinite(psi)) return std::numeric_limits<double>::infinity();
  if (gradient) {
    const Mat3 P = material.firstPiola(F);
    // dE/dx_a(i) = V sum_j P(i, j) grad_N(a, j)
    const Eigen::Matrix<double, 4, 3, Eigen::RowMajor> g = rest_volume * grad_N * P.transpose();
    *gradient = Eigen::Map<const Vec12>(g.data());
  }
  if (hessian) {
    const Mat9 C = (projection == HessianProjection::kAnalyticEigen)
                       ? material.firstPiolaDerivativeProjected(F)
                       : material.firstPiolaDerivative(F);
    // H = V B^T C B with B = dFdxMatrix(grad_N), using B's structure (36 of its 108 entries are
    // nonzero): B(i + 3j, 3a + i) = grad_N(a, j).
    Mat912 CB;  // CB(:, 3b + l) = sum_k C(:, l + 3k) grad_N(b, k)
    for (int b = 0; b < 4; ++b) {
      for (int l = 0; l < 3; ++l) {
        CB.col(3 * b + l) =
            C.col(l) * grad_N(b, 0) + C.col(l + 3) * grad_N(b, 1) + C.col(l + 6) * grad_N(b, 2);
      }
    }
    const Mat43 vg = rest_volume * grad_N;
    for (int c = 0; c < 12; ++c) {
      for (int a = 0; a < 4; ++a) {
        hessian->block<3, 1>(3 * a, c) = vg(a, 0) * CB.block<3, 1>(0, c) +
                                         vg(a, 1) * CB.block<3, 1>(3, c) +
                                         vg(a, 2) * CB.block<3, 1>(6, c);
      }
    }
    if (projection == HessianProjection::kElementEigen) {
      Eigen::SelfAdjointEigenSolver<Mat12> es(*hessian);
      const Vec12 clamped = es.eigenvalues().cwiseMax(0.0);
      *hessian = es.eigenvectors() * clamped.asDiagonal() * es.eigenvectors().transpose();
    }
  }
  return rest_volume * psi;
}

struct ElasticEnergy::ChunkResult {
  double energy = 0.0;
  int first_inverted = -1;
  std::exception_ptr error;
};

ElasticEnergy::ElasticEnergy(const TetMesh& rest, const std::vector<NeoHookeanMaterial>& materials,
                             const std::vector<int>& material_of_tet, int num_threads)
    : num_vertices_(rest.numVertices()),
      num_threads_(num_threads),
      T_(rest.T),
      rest_V_(rest.V),
      elements_(precomputeTetElements(rest)) {
  if (num_threads < 1 || num_threads > 2) {
    throwBadInput("ElasticEnergy: num_threads = " + std::to_string(num_threads) +
                  ", expected 1 or 2");
  }
  if (materials.empty()) throwBadInput("ElasticEnergy: no materials given (need at least one)");
  std::vector<LameParameters> per_material;
  for (size_t i = 0; i < materials.size(); ++i) {
    materials[i].validate("material " + std::to_string(i));
    per_material.push_back(materials[i].lame());
  }
  const int nt = rest.numTets();
  if (!material_of_tet.empty() && static_cast<int>(material_of_tet.size()) != nt) {
    throwBadInput("ElasticEnergy: material_of_tet has " + std::to_string(material_of_tet.size()) +
                  " entries, expected one per tet (" + std::to_string(nt) + ") or none");
  }
  lame_.resize(nt);
  for (int t = 0; t < nt; ++t) {
    const int m = material_of_tet.empty() ? 0 : material_of_tet[t];
    if (m < 0 || m >= static_cast<int>(materials.size())) {
      throwBadInput("ElasticEnergy: tet " + std::to_string(t) + " has material id " +
                    std::to_string(m) + ", expected 0 <= id < " + std::to_string(materials.size()));
    }
    lame_[t] = per_material[m];
  }
  pattern_ = TetHessianPattern(rest.T, num_vertices_);
}

ElasticEnergy::Workspace ElasticEnergy::makeWorkspace() const {
  Workspace ws;
  ws.gradient_half = VecX::Zero(numDofs());
  ws.hessian_half.assign(pattern_.nonZeros(), 0.0);
  return ws;
}

VecX ElasticEnergy::restPositions() const {
  VecX x(numDofs());
  for (int v = 0; v < num_vertices_; ++v) x.segment<3>(3 * v) = rest_V_.row(v).transpose();
  return x;
}

void ElasticEnergy::evaluateChunk(const Eigen::Ref<const VecX>& x, int begin, int end,
                                  double* gradient, double* hessian, HessianProjection projection,
                                  ChunkResult& out) const {
  try {
    double energy = 0.0;
    Vec12 ge;
    Mat12 He;
    for (int t = begin; t < end; ++t) {
      const Mat43 xl = gatherTet(x, T_, t);
      const double e =
          tetElasticEnergy(NeoHookean(lame_[t]), elements_.grad_N[t], elements_.rest_volume(t), xl,
                           gradient ? &ge : nullptr, hessian ? &He : nullptr, projection);
      if (!std::isfinite(e)) {
        if (out.first_inverted < 0) out.first_inverted = t;
        energy = std::numeric_limits<double>::infinity();
        if (!gradient && !hessian) break;  // value only: the answer is already +infinity
        continue;
      }
      energy += e;
      if (gradient) {
        for (int a = 0; a < 4; ++a) {
          double* g = gradient + 3 * T_(t, a);
          g[0] += ge(3 * a);
          g[1] += ge(3 * a + 1);
          g[2] += ge(3 * a + 2);
        }
      }
      if (hessian) pattern_.addElementMatrix(t, He, hessian);
    }
    out.energy = energy;
  } catch (...) {
    out.error = std::current_exception();
  }
}

double ElasticEnergy::value(const Eigen::Ref<const VecX>& x) const {
  if (x.size() != numDofs()) {
    throwBadInput("ElasticEnergy::value: x has " + std::to_string(x.size()) +
                  " entries, expected 3 #V = " + std::to_string(numDofs()));
  }
  const int nt = numTets(), mid = nt / 2;
  ChunkResult r0, r1;
  if (num_threads_ >= 2 && nt >= kMinTetsForThreads) {
    std::thread worker(
        [&] { evaluateChunk(x, mid, nt, nullptr, nullptr, HessianProjection::kNone, r1); });
    evaluateChunk(x, 0, mid, nullptr, nullptr, HessianProjection::kNone, r0);
    worker.join();
  } else {
    evaluateChunk(x, 0, mid, nullptr, nullptr, HessianProjection::kNone, r0);
    evaluateChunk(x, mid, nt, nullptr, nullptr, HessianProjection::kNone, r1);
  }
  if (r0.error) std::rethrow_exception(r0.error);
  if (r1.error) std::rethrow_exception(r1.error);
  return r0.energy + r1.energy;
}

double ElasticEnergy::evaluate(const Eigen::Ref<const VecX>& x, VecX& gradient,
                               Eigen::SparseMatrix<double>* hessian, HessianProjection projection,
                               Workspace& ws) const {
  const int N = numDofs(), nnz = pattern_.nonZeros();
  if (x.size() != N) {
    throwBadInput("ElasticEnergy::evaluate: x has " + std::to_string(x.size()) +
                  " entries, expected 3 #V = " + std::to_string(N));
  }
  if (hessian && (hessian->rows() != N || hessian->cols() != N || hessian->nonZeros() != nnz ||
                  !hessian->isCompressed())) {
    throwBadInput(
        "ElasticEnergy::evaluate: the Hessian matrix does not have the energy's "
        "sparsity pattern (copy hessianPattern().pattern() once and reuse it)");
  }
  if (gradient.size() != N) gradient.resize(N);
  if (ws.gradient_half.size() != N) ws.gradient_half.resize(N);
  gradient.setZero();
  ws.gradient_half.setZero();
  double* h0 = nullptr;
  double* h1 = nullptr;
  if (hessian) {
    if (static_cast<int>(ws.hessian_half.size()) != nnz) ws.hessian_half.resize(nnz);
    std::fill(ws.hessian_half.begin(), ws.hessian_half.end(), 0.0);
    h0 = hessian->valuePtr();
    std::fill(h0, h0 + nnz, 0.0);
    h1 = ws.hessian_half.data();
  }
  const int nt = numTets(), mid = nt / 2;
  ChunkResult r0, r1;
  if (num_threads_ >= 2 && nt >= kMinTetsForThreads) {
    std::thread worker(
        [&] { evaluateChunk(x, mid, nt, ws.gradient_half.data(), h1, projection, r1); });
    evaluateChunk(x, 0, mid, gradient.data(), h0, projection, r0);
    worker.join();
  } else {
    evaluateChunk(x, 0, mid, gradient.data(), h0, projection, r0);
    evaluateChunk(x, mid, nt, ws.gradient_half.data(), h1, projection, r1);
  }
  if (r0.error) std::rethrow_exception(r0.error);
  if (r1.error) std::rethrow_exception(r1.error);
  const int bad = r0.first_inverted >= 0 ? r0.first_inverted : r1.first_inverted;
  if (bad >= 0) {
    throwNumerical("ElasticEnergy::evaluate: tet " + std::to_string(bad) + " (vertices " +
                   std::to_string(T_(bad, 0)) + ", " + std::to_string(T_(bad, 1)) + ", " +
                   std::to_string(T_(bad, 2)) + ", " + std::to_string(T_(bad, 3)) +
                   ") is inverted or degenerate (det F <= 0); forces are undefined");
  }
  gradient += ws.gradient_half;
  if (hessian) {
    for (int k = 0; k < nnz; ++k) h0[k] += h1[k];
  }
  return r0.energy + r1.energy;
}

}  // namespace skinbot::physics::fem
