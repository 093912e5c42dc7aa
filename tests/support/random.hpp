/// @file
/// @brief Seeded random inputs for the randomized tests. The seed and the number of trials can be
/// set from the environment (VPC_TEST_SEED, VPC_TEST_TRIALS) to widen a search.
#pragma once

#include <cstdlib>
#include <random>
#include <string>

#include <Eigen/Core>

namespace vpc::test {

inline unsigned test_seed() {
  const char* env = std::getenv("VPC_TEST_SEED");
  return env != nullptr ? static_cast<unsigned>(std::stoul(env)) : 20190711u;
}

/// Number of trials of a randomized test: `fallback` unless VPC_TEST_TRIALS is set.
inline int test_trials(int fallback) {
  const char* env = std::getenv("VPC_TEST_TRIALS");
  return env != nullptr ? std::stoi(env) : fallback;
}

class Random {
 public:
  explicit Random(unsigned seed = test_seed()) : gen_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  Eigen::VectorXd vector(Eigen::Index n, double lo, double hi) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v(i) = uniform(lo, hi);
    return v;
  }
  Eigen::Vector3d vec3(double lo, double hi) { return vector(3, lo, hi); }
  std::mt19937& engine() { return gen_; }

 private:
  std::mt19937 gen_;
};

/// A random unit vector: a point of the unit ball, away from its centre, normalised.
inline Eigen::Vector3d random_direction(Random& rng) {
  Eigen::Vector3d v;
  do {
    v = rng.vec3(-1, 1);
  } while (v.norm() < 0.1 || v.norm() > 1.0);
  return v.normalized();
}

}  // namespace vpc::test
