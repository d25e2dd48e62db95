// The heap-allocation counter of malloc_counter.h: the interposed allocator and CHOLMOD entry
// points, and a check that the counter sees allocations in the test and inside libskinbot
// (otherwise every no-allocation test would pass vacuously).
//
// Interposition: the test executable defines malloc, calloc and realloc (forwarding to glibc's
// __libc_malloc, __libc_calloc, __libc_realloc) and cholmod_analyze, cholmod_factorize and
// cholmod_solve2 (forwarding to libcholmod through dlsym(RTLD_NEXT)). The dynamic linker binds
// libskinbot's and CHOLMOD's references to these definitions because the executable comes first
// in the symbol lookup order. Eigen's dynamic matrices and operator new end in malloc.
#include "physics/malloc_counter.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <vector>

#include "core/types.h"
#include "physics/multibody/test_models.h"
#include "physics/linalg/sparse_cholesky.h"
#include "physics/multibody/data.h"

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);

namespace {
thread_local bool t_counting = false;
thread_local long t_allocs = 0;
thread_local long t_cholmod_allocs = 0;
thread_local long t_cholmod_calls = 0;
thread_local int t_cholmod_depth = 0;

void noteAllocation() {
  if (!t_counting) return;
  ++t_allocs;
  if (t_cholmod_depth > 0) ++t_cholmod_allocs;
}

/// Marks the calling thread as inside CHOLMOD for the lifetime of the object.
struct InsideCholmod {
  InsideCholmod() {
    if (t_counting) ++t_cholmod_calls;
    ++t_cholmod_depth;
  }
  ~InsideCholmod() { --t_cholmod_depth; }
  InsideCholmod(const InsideCholmod&) = delete;
  InsideCholmod& operator=(const InsideCholmod&) = delete;
};

/// The next definition of `name` after this executable (libcholmod's).
template <typename Fn>
Fn nextSymbol(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (!f) std::abort();  // CHOLMOD is linked into libskinbot: this cannot be missing
  return reinterpret_cast<Fn>(f);
}

}  // namespace

extern "C" void* malloc(std::size_t size) {
  noteAllocation();
  return __libc_malloc(size);
}

extern "C" void* calloc(std::size_t n, std::size_t size) {
  noteAllocation();
  return __libc_calloc(n, size);
}

extern "C" void* realloc(void* p, std::size_t size) {
  noteAllocation();
  return __libc_realloc(p, size);
}

// CHOLMOD's int interface as the sparse Cholesky adapter calls it; the argument types are opaque
// here (C linkage: only the names are matched), so the test needs no cholmod.h.
extern "C" void* cholmod_analyze(void* A, void* common) {
  InsideCholmod in;
  static const auto next = nextSymbol<void* (*)(void*, void*)>("cholmod_analyze");
  return next(A, common);
}

extern "C" int cholmod_factorize(void* A, void* L, void* common) {
  InsideCholmod in;
  static const auto next = nextSymbol<int (*)(void*, void*, void*)>("cholmod_factorize");
  return next(A, L, common);
}

extern "C" int cholmod_solve2(int sys, void* L, void* B, void* Bset, void** X, void** Xset,
                              void** Y, void** E, void* common) {
  InsideCholmod in;
  static const auto next =
      nextSymbol<int (*)(int, void*, void*, void*, void**, void**, void**, void**, void*)>(
          "cholmod_solve2");
  return next(sys, L, B, Bset, X, Xset, Y, E, common);
}

namespace skinbot::test {

CountAllocations::CountAllocations() {
  t_allocs = 0;
  t_cholmod_allocs = 0;
  t_cholmod_calls = 0;
  t_counting = true;
}
CountAllocations::~CountAllocations() { t_counting = false; }
long CountAllocations::count() const { return t_allocs; }
long CountAllocations::insideCholmod() const { return t_cholmod_allocs; }
long CountAllocations::cholmodCalls() const { return t_cholmod_calls; }

}  // namespace skinbot::test

using namespace skinbot;
using skinbot::test::CountAllocations;

TEST(MallocCounter, SeesAllocationsHereAndInsideLibskinbot) {
  std::mt19937 rng(401);
  const physics::multibody::Model m = multibody_test::makeChain(rng, 3, true);
  long here = 0, in_library = 0;
  {
    CountAllocations c;
    VecX x = VecX::Zero(100);
    std::vector<int> v(10);
    here = c.count();
    EXPECT_GT(x.size() + static_cast<long>(v.size()), 0);
  }
  {
    CountAllocations c;
    const physics::multibody::Data d(m);  // sized inside libskinbot.so
    in_library = c.count();
    EXPECT_EQ(d.nv, m.nv());
    EXPECT_EQ(c.insideCholmod(), 0);
  }
  EXPECT_GE(here, 2)
      << "malloc interposition is not active: the no-allocation tests would be vacuous";
  EXPECT_GE(in_library, 10) << "allocations inside libskinbot are not seen";
}

TEST(MallocCounter, AttributesAllocationsInsideCholmodCalls) {
  // A 1D Laplacian: the adapter's analyze / factorize / solve go through the interposed CHOLMOD
  // entry points, and what CHOLMOD allocates there is attributed to it.
  const int n = 200;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0);
    if (i > 0) t.emplace_back(i, i - 1, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  physics::linalg::SparseCholesky chol;
  const VecX b = VecX::Ones(n);
  VecX x(n);
  CountAllocations c;
  chol.analyze(A);
  chol.factorize(A);
  chol.solve(b, x);
  EXPECT_EQ(c.cholmodCalls(), 3) << "the CHOLMOD entry points are not interposed";
  EXPECT_GT(c.insideCholmod(), 0) << "CHOLMOD's own allocations are not seen";
  EXPECT_LE(c.insideCholmod(), c.count());
  EXPECT_NEAR(x[n / 2], 0.5 * (n / 2 + 1) * (n - n / 2), 1e-6 * n * n);  // x_i = (i+1)(n-i)/2
}
