// Micro-benchmarks of the camera model: the pinhole projection of eq. (1) with and without its
// derivative, the interaction matrix of eq. (7) for one point and stacked for the paper's target
// of 4 points, and the feature and depth velocities with their derivatives (the predictors' inner
// loop).
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>

#include "bench_common.hpp"
#include "support/random.hpp"

namespace {

constexpr std::size_t kCameraSamples = 1024;  // random inputs, cycled (a power of 2)

// Points of the camera frame in front of the camera (z in [0.5, 1.5] m).
std::vector<vpc::Vec3> camera_points() {
  vpc::test::Random rng(13);
  std::vector<vpc::Vec3> p(kCameraSamples);
  for (vpc::Vec3& v : p)
    v = vpc::Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.5, 1.5));
  return p;
}

// One projection s = (x/z, y/z); arg 1: with the 2x3 derivative ds/dp.
void BM_Project(benchmark::State& state) {
  const bool jacobian = state.range(0) != 0;
  const std::vector<vpc::Vec3> p = camera_points();
  vpc::Vec2 s;
  vpc::Matrix23<double> J;
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::ProjectionStatus status = vpc::project(p[i], &s, jacobian ? &J : nullptr);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(s.data());
    benchmark::DoNotOptimize(J.data());
    i = (i + 1) % kCameraSamples;
  }
}
BENCHMARK(BM_Project)->ArgName("jacobian")->Arg(0)->Arg(1)->Apply(vpc::bench::spread);

// The 2x6 interaction matrix of one point.
void BM_InteractionMatrix(benchmark::State& state) {
  const std::vector<vpc::Vec3> p = camera_points();
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::Vec2 s = p[i].head<2>() / p[i].z();
    const vpc::Matrix26<double> L = vpc::interaction_matrix(s, p[i].z());
    benchmark::DoNotOptimize(L.data());
    i = (i + 1) % kCameraSamples;
  }
}
BENCHMARK(BM_InteractionMatrix)->Apply(vpc::bench::spread);

// The stacked 2N x 6 interaction matrix of N points (N = 4: the paper's square target), into a
// preallocated matrix.
void BM_StackedInteractionMatrix(benchmark::State& state) {
  const vpc::Index n = static_cast<vpc::Index>(state.range(0));
  const std::vector<vpc::Vec3> p = camera_points();
  std::vector<vpc::VecX> S, z;
  for (std::size_t k = 0; k + static_cast<std::size_t>(n) <= kCameraSamples;
       k += static_cast<std::size_t>(n)) {
    S.emplace_back(2 * n);
    z.emplace_back(n);
    for (vpc::Index j = 0; j < n; ++j) {
      const vpc::Vec3& q = p[k + static_cast<std::size_t>(j)];
      S.back().segment<2>(2 * j) = q.head<2>() / q.z();
      z.back()(j) = q.z();
    }
  }
  vpc::MatX L(2 * n, 6);
  std::size_t i = 0;
  for (auto _ : state) {
    vpc::stacked_interaction_matrix<double>(S[i], z[i], L);
    benchmark::DoNotOptimize(L.data());
    benchmark::ClobberMemory();
    i = (i + 1) % S.size();
  }
}
BENCHMARK(BM_StackedInteractionMatrix)->ArgName("points")->Arg(4)->Apply(vpc::bench::spread);

// Feature velocity s_dot = L(s, z) T and depth velocity z_dot of one point for a camera twist T;
// arg 1: with their derivatives with respect to s and z (what the sensitivities need).
void BM_FeatureDepthVelocity(benchmark::State& state) {
  const bool derivatives = state.range(0) != 0;
  const std::vector<vpc::Vec3> p = camera_points();
  vpc::test::Random rng(17);
  std::vector<vpc::Vector6<double>> twist(kCameraSamples);
  for (vpc::Vector6<double>& t : twist) t = rng.vector(6, -0.5, 0.5);
  vpc::Matrix2<double> J_sd_s;
  vpc::Vec2 J_sd_z;
  Eigen::Matrix<double, 1, 2> J_zd_s;
  double J_zd_z = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::Vec2 s = p[i].head<2>() / p[i].z();
    const vpc::Vec2 sd = vpc::feature_velocity(
        s, p[i].z(), twist[i], derivatives ? &J_sd_s : nullptr, derivatives ? &J_sd_z : nullptr);
    const double zd = vpc::depth_velocity(s, p[i].z(), twist[i], derivatives ? &J_zd_s : nullptr,
                                          derivatives ? &J_zd_z : nullptr);
    benchmark::DoNotOptimize(sd.data());
    benchmark::DoNotOptimize(zd);
    benchmark::DoNotOptimize(J_sd_s.data());
    benchmark::DoNotOptimize(J_sd_z.data());
    benchmark::DoNotOptimize(J_zd_s.data());
    benchmark::DoNotOptimize(J_zd_z);
    i = (i + 1) % kCameraSamples;
  }
}
BENCHMARK(BM_FeatureDepthVelocity)
    ->ArgName("derivatives")
    ->Arg(0)
    ->Arg(1)
    ->Apply(vpc::bench::spread);

}  // namespace
