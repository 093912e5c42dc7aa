/// @file
/// @brief What every benchmark of vpc_bench shares: the spread statistics reported beside the
/// median when the run has repetitions, and the size settings read from the environment.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace vpc::bench {

inline double min_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}
inline double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

/// @brief Adds the `min` and `max` aggregates over the repetitions (time and counters) to the
/// built-in mean, median, stddev and cv, so that a run with --benchmark_repetitions and
/// --benchmark_report_aggregates_only gives the range of the repetitions too.
inline benchmark::internal::Benchmark* with_spread(benchmark::internal::Benchmark* b) {
  return b->ComputeStatistics("min", &min_of)->ComputeStatistics("max", &max_of);
}

/// with_spread() in the form Benchmark::Apply() takes: `BENCHMARK(f)->Apply(vpc::bench::spread)`.
inline void spread(benchmark::internal::Benchmark* b) { with_spread(b); }

/// A positive integer from the environment variable `name`, else `fallback`.
inline int env_int(const char* name, int fallback) {
  const char* s = std::getenv(name);
  if (s == nullptr || *s == '\0') return fallback;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  return (end != s && *end == '\0' && v > 0 && v < 1000000) ? static_cast<int>(v) : fallback;
}

/// A positive number from the environment variable `name`, else `fallback`.
inline double env_double(const char* name, double fallback) {
  const char* s = std::getenv(name);
  if (s == nullptr || *s == '\0') return fallback;
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  return (end != s && *end == '\0' && v > 0 && v < 1e6) ? v : fallback;
}

}  // namespace vpc::bench
