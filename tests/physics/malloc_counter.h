#pragma once
// Heap-allocation counter for the no-allocation tests of test_physics (multibody_alloc_test,
// coupling/coupled_step_alloc_test). The allocator interposition itself (malloc, calloc and
// realloc forwarding to glibc's __libc_* functions, and the CHOLMOD entry points forwarding to
// libcholmod through dlsym(RTLD_NEXT)) is in malloc_counter_test.cpp, which also checks that the
// counter sees allocations here and inside libskinbot.
//
// Counting is per thread and only while a CountAllocations scope is alive, so the other tests in
// the executable are unaffected; the counter is the one piece of global state of these tests.

namespace skinbot::test {

/// Counts the heap allocations (malloc, calloc, realloc calls) this thread makes while alive.
/// Those made inside CHOLMOD's cholmod_analyze / cholmod_factorize / cholmod_solve2 (the sparse
/// Cholesky adapter's calls) are also counted separately, for tests that exclude the factor
/// library's own workspace handling (CHOLMOD allocates and frees a permuted copy of the matrix
/// in every numeric factorization).
class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  /// Every allocation since construction (including those inside CHOLMOD).
  [[nodiscard]] long count() const;
  /// Of which inside a CHOLMOD call.
  [[nodiscard]] long insideCholmod() const;
  /// count() - insideCholmod(): the allocations of skinbot's (and Eigen's, libstdc++'s) code.
  [[nodiscard]] long outsideCholmod() const { return count() - insideCholmod(); }
  /// CHOLMOD calls seen since construction (0 would make the exclusion above vacuous).
  [[nodiscard]] long cholmodCalls() const;
};

}  // namespace skinbot::test
