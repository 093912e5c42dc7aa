/// @file
/// @brief The Eigen configuration of the allocation-counting tests: Eigen refuses heap
/// allocations while they are counted (EIGEN_RUNTIME_NO_MALLOC), and an Eigen assertion throws
/// std::logic_error instead of aborting. Force-included (-include) before anything else in every
/// translation unit of vpc_tests_alloc and of vpc_compiled_alloc, the library compiled with it
/// (tests/CMakeLists.txt): the configuration must be the same in every unit of the program.
#pragma once

#define EIGEN_RUNTIME_NO_MALLOC
#include <stdexcept>
#define eigen_assert(x)                                              \
  do {                                                               \
    if (!(x)) throw std::logic_error("Eigen assertion failed: " #x); \
  } while (false)
