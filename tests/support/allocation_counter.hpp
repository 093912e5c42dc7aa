/// @file
/// @brief Makes heap allocations observable in one test executable: Eigen's own allocations
/// (EIGEN_RUNTIME_NO_MALLOC, with eigen_assert throwing) and every global operator new while
/// g_count_news is set, and count_allocations(), which counts them over one call. Include it first,
/// before any Eigen header, in exactly one file of a test; the Eigen configuration
/// (support/eigen_alloc_config.hpp) reaches the library through vpc_compiled_alloc.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

#include "support/eigen_alloc_config.hpp"  // also force-included by tests/CMakeLists.txt

namespace {
std::atomic<bool> g_count_news{false};  ///< count operator new calls while true.
std::atomic<long> g_news{0};            ///< operator new calls counted.

/// @brief Calls f() with every operator new counted and Eigen's heap allocations refused (one
/// throws std::logic_error through eigen_assert); both end when f returns or throws.
/// @return the operator new calls made during f().
template <typename F>
long count_allocations(F&& f) {
  struct Counting {
    Counting() {
      g_news = 0;
      Eigen::internal::set_is_malloc_allowed(false);
      g_count_news = true;
    }
    ~Counting() {
      g_count_news = false;
      Eigen::internal::set_is_malloc_allowed(true);
    }
    Counting(const Counting&) = delete;
    Counting& operator=(const Counting&) = delete;
  } counting;
  f();
  return g_news.load();
}
}  // namespace

void* operator new(std::size_t size) {
  if (g_count_news.load(std::memory_order_relaxed)) g_news.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Out of line, so that GCC does not see free() meet a new-expression (-Wmismatched-new-delete).
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
