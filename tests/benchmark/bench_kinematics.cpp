// Micro-benchmarks of the arm kinematics on the 7-joint PR2 right arm (torso_lift_link to the
// camera): forward kinematics (eq. 3), the camera Jacobian in the camera frame (eq. 5), both
// together as the predictors call them at every stage, and the linear Jacobian of a link point (the
// distance gradients of eq. 16).
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/kinematics/arm_kinematics.hpp>

#include "bench_common.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

constexpr std::size_t kSamples = 256;  // random configurations, cycled

const vpc::ArmModel<double>& pr2_right() {
  static const vpc::ArmModel<double> model = vpc::test::pr2_arm("r");
  return model;
}

std::vector<vpc::VecX> configurations(const vpc::ArmModel<double>& arm) {
  vpc::test::Random rng(19);
  std::vector<vpc::VecX> q(kSamples);
  for (vpc::VecX& v : q) v = rng.vector(arm.dof(), -1.0, 1.0);
  return q;
}

// Every joint frame and the camera frame in F_b.
void BM_ForwardKinematics(benchmark::State& state) {
  const vpc::ArmModel<double>& arm = pr2_right();
  const std::vector<vpc::VecX> q = configurations(arm);
  vpc::ArmData<double> data(arm);
  std::size_t i = 0;
  for (auto _ : state) {
    vpc::forward_kinematics(arm, q[i], data);
    benchmark::DoNotOptimize(data.base_T_tip.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kSamples;
  }
}
BENCHMARK(BM_ForwardKinematics)->Apply(vpc::bench::spread);

// The 6 x 7 camera Jacobian from the results of an earlier forward_kinematics().
void BM_CameraJacobian(benchmark::State& state) {
  const vpc::ArmModel<double>& arm = pr2_right();
  const std::vector<vpc::VecX> q = configurations(arm);
  std::vector<vpc::ArmData<double>> data;
  for (const vpc::VecX& v : q) {
    data.emplace_back(arm);
    vpc::forward_kinematics(arm, v, data.back());
  }
  vpc::Matrix6X<double> J(6, arm.dof());
  std::size_t i = 0;
  for (auto _ : state) {
    vpc::camera_jacobian(arm, data[i], J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kSamples;
  }
}
BENCHMARK(BM_CameraJacobian)->Apply(vpc::bench::spread);

// Forward kinematics then the camera Jacobian: one stage of a predictor with sensitivities.
void BM_ForwardKinematicsCameraJacobian(benchmark::State& state) {
  const vpc::ArmModel<double>& arm = pr2_right();
  const std::vector<vpc::VecX> q = configurations(arm);
  vpc::ArmData<double> data(arm);
  vpc::Matrix6X<double> J(6, arm.dof());
  std::size_t i = 0;
  for (auto _ : state) {
    vpc::forward_kinematics(arm, q[i], data);
    vpc::camera_jacobian(arm, data, J);
    benchmark::DoNotOptimize(data.base_T_tip.data());
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kSamples;
  }
}
BENCHMARK(BM_ForwardKinematicsCameraJacobian)->Apply(vpc::bench::spread);

// The 3 x 7 linear Jacobian of a point of the last link (the closest point of a distance pair).
void BM_PointJacobian(benchmark::State& state) {
  const vpc::ArmModel<double>& arm = pr2_right();
  const std::vector<vpc::VecX> q = configurations(arm);
  std::vector<vpc::ArmData<double>> data;
  for (const vpc::VecX& v : q) {
    data.emplace_back(arm);
    vpc::forward_kinematics(arm, v, data.back());
  }
  vpc::Matrix3X<double> J(3, arm.dof());
  const vpc::Index body = arm.dof() - 1;
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::Vec3 p = data[i].base_T_tip.translation();
    vpc::point_jacobian(arm, data[i], body, p, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kSamples;
  }
}
BENCHMARK(BM_PointJacobian)->Apply(vpc::bench::spread);

}  // namespace
