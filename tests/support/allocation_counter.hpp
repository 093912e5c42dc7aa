/// @file
/// @brief Counts the heap allocations made during one call: count_allocations(f). The test
/// executable that links support/allocation_counter.cpp (vpc_tests_alloc, tests/CMakeLists.txt)
/// interposes the C allocator (malloc, calloc, realloc and the aligned ones), which every heap
/// allocation of the program reaches: operator new, Eigen's aligned_malloc, the C libraries. Each
/// call is counted while counting is on, except those made by NLopt's own code, which allocates
/// its work arrays per run (docs/design.md); those are counted apart, in nlopt_allocations().
#pragma once

namespace vpc::test {

/// Starts counting, from zero. Allocations made by NLopt's shared library are counted apart.
void start_counting_allocations();

/// Stops counting. @return the allocations counted since start_counting_allocations(), NLopt's
/// own left out.
long stop_counting_allocations();

/// @return the allocations made by NLopt's own code during the last count (not in its result).
long nlopt_allocations();

/// @brief Calls f() with every heap allocation counted; counting ends when f returns or throws.
/// @return the allocations made during f(), NLopt's own left out.
template <typename F>
long count_allocations(F&& f) {
  struct StopOnExit {  // also when f throws; stopping twice gives the same count
    ~StopOnExit() { (void)stop_counting_allocations(); }
  } stop;
  start_counting_allocations();
  f();
  return stop_counting_allocations();
}

}  // namespace vpc::test
