// Micro-benchmarks of the distance constraints of eq. (16): the closed-form segment distance, the
// FCL obstacle queries, the whole distance set with gradients for the paper's setting (two PR2
// arms, one point obstacle, horizon Np = 5), and the distance set with gradients for each kind of
// pair (inter-arm, and links against a sphere, box, cylinder or capsule).
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/constraints/collision.hpp>
#include <vpc/geometry/fcl_distance.hpp>
#include <vpc/geometry/segment_distance.hpp>

#include "bench_common.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using vpc::test::pr2_arm;

constexpr vpc::Index kHorizon = 5;

// One segment–segment distance with closest points (random pairs, cycled).
void BM_SegmentSegmentDistance(benchmark::State& state) {
  vpc::test::Random rng(3);
  std::vector<vpc::Vec3> p(4096);
  for (vpc::Vec3& v : p) v = rng.vec3(-1, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::SegmentDistance<double> r =
        vpc::segment_segment_distance(p[i], p[i + 1], p[i + 2], p[i + 3]);
    benchmark::DoNotOptimize(r);
    i = (i + 4) % p.size();
  }
}
BENCHMARK(BM_SegmentSegmentDistance)->Apply(vpc::bench::spread);

// One link (capsule) against one obstacle: native sphere, and FCL box, cylinder, capsule.
void BM_LinkObstacleDistance(benchmark::State& state) {
  const vpc::Pose pose(Eigen::Translation3d(0.6, 0.0, 0.0));
  vpc::Obstacle o;
  switch (state.range(0)) {
    case 0:
      o = vpc::Obstacle::sphere(pose.translation(), 0.0, "point");
      break;
    case 1:
      o = vpc::Obstacle::box(pose, vpc::Vec3(0.1, 0.2, 0.3), "box");
      break;
    case 2:
      o = vpc::Obstacle::cylinder(pose, 0.1, 0.5, "cylinder");
      break;
    default:
      o = vpc::Obstacle::capsule(pose, 0.1, 0.5, "capsule");
      break;
  }
  state.SetLabel(o.name);
  const vpc::FclObstacle fo(o);
  vpc::test::Random rng(5);
  std::vector<vpc::Vec3> p(1024);
  for (vpc::Vec3& v : p) v = rng.vec3(-0.2, 0.2) + vpc::Vec3(0.0, 0.0, 0.6);
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::LinkObstacleDistance r = fo.distance(p[i], p[i + 1], 0.02);
    benchmark::DoNotOptimize(r);
    i = (i + 2) % p.size();
  }
}
BENCHMARK(BM_LinkObstacleDistance)->DenseRange(0, 3)->Apply(vpc::bench::spread);

// The paper's distance set over the horizon: two PR2 arms (16 link pairs) and one point obstacle
// (8 link pairs), distances and the 24 x 14 Jacobian at each of Np = 5 predicted configurations.
// Arg 0: FK done beforehand (compute() only); arg 1: FK of both arms included at every step.
void BM_DistanceSetHorizon(benchmark::State& state) {
  const bool with_fk = state.range(0) != 0;
  const vpc::ArmModel<double> right = pr2_arm("r"), left = pr2_arm("l");
  const vpc::DistanceSet set(
      {&right, &left}, {vpc::Obstacle::sphere(vpc::Vec3(0.79, -0.27, -0.08), 0.0, "obstacle")});
  vpc::test::Random rng(11);
  std::vector<vpc::VecX> q_right, q_left;
  std::vector<vpc::ArmData<double>> data_right, data_left;
  for (vpc::Index j = 0; j < kHorizon; ++j) {
    q_right.push_back(rng.vector(7, -0.8, 0.8));
    q_left.push_back(rng.vector(7, -0.8, 0.8));
    data_right.emplace_back(right);
    data_left.emplace_back(left);
    vpc::forward_kinematics(right, q_right.back(), data_right.back());
    vpc::forward_kinematics(left, q_left.back(), data_left.back());
  }
  std::vector<std::vector<const vpc::ArmData<double>*>> data;
  for (vpc::Index j = 0; j < kHorizon; ++j) {
    const std::size_t k = static_cast<std::size_t>(j);
    data.push_back({&data_right[k], &data_left[k]});
  }
  vpc::VecX d(set.size());
  vpc::MatX J(set.size(), set.total_dof());
  for (auto _ : state) {
    for (std::size_t j = 0; j < data.size(); ++j) {
      if (with_fk) {
        vpc::forward_kinematics(right, q_right[j], data_right[j]);
        vpc::forward_kinematics(left, q_left[j], data_left[j]);
      }
      set.compute(data[j], 0.05 * static_cast<double>(j + 1), d, J);
      benchmark::DoNotOptimize(d.data());
      benchmark::DoNotOptimize(J.data());
      benchmark::ClobberMemory();
    }
  }
  state.SetLabel(std::to_string(set.size()) + " distances x " + std::to_string(kHorizon) +
                 " steps" + (with_fk ? ", with FK" : ""));
}
BENCHMARK(BM_DistanceSetHorizon)->ArgName("fk")->Arg(0)->Arg(1)->Apply(vpc::bench::spread);

// One evaluation of a distance set with its 16 x 14 Jacobian at one configuration of the two PR2
// arms (FK done beforehand, configurations cycled): the 16 inter-arm link pairs alone, or the 16
// link-obstacle pairs (8 links per arm) with one obstacle of each shape near the arms, the sphere
// in closed form and the others through FCL.
enum class SetKind { InterArm, Sphere, Box, Cylinder, Capsule };

void bm_distance_set(benchmark::State& state, SetKind kind) {
  const vpc::ArmModel<double> right = pr2_arm("r"), left = pr2_arm("l");
  const vpc::Pose pose(Eigen::Translation3d(0.79, -0.27, -0.08));
  std::vector<vpc::Obstacle> obstacles;
  vpc::DistanceSetOptions options;
  options.inter_arm = kind == SetKind::InterArm;
  options.obstacles = kind != SetKind::InterArm;
  switch (kind) {
    case SetKind::InterArm:
      break;
    case SetKind::Sphere:
      obstacles.push_back(vpc::Obstacle::sphere(pose.translation(), 0.05, "sphere"));
      break;
    case SetKind::Box:
      obstacles.push_back(vpc::Obstacle::box(pose, vpc::Vec3(0.05, 0.05, 0.05), "box"));
      break;
    case SetKind::Cylinder:
      obstacles.push_back(vpc::Obstacle::cylinder(pose, 0.05, 0.2, "cylinder"));
      break;
    case SetKind::Capsule:
      obstacles.push_back(vpc::Obstacle::capsule(pose, 0.05, 0.2, "capsule"));
      break;
  }
  const vpc::DistanceSet set({&right, &left}, obstacles, options);
  vpc::test::Random rng(23);
  constexpr std::size_t kConfigurations = 64;
  std::vector<vpc::ArmData<double>> data_right, data_left;
  for (std::size_t k = 0; k < kConfigurations; ++k) {
    data_right.emplace_back(right);
    data_left.emplace_back(left);
    vpc::forward_kinematics(right, rng.vector(7, -0.8, 0.8), data_right.back());
    vpc::forward_kinematics(left, rng.vector(7, -0.8, 0.8), data_left.back());
  }
  std::vector<std::vector<const vpc::ArmData<double>*>> data;
  for (std::size_t k = 0; k < kConfigurations; ++k) data.push_back({&data_right[k], &data_left[k]});
  vpc::VecX d(set.size());
  vpc::MatX J(set.size(), set.total_dof());
  std::size_t i = 0;
  for (auto _ : state) {
    set.compute(data[i], 0.0, d, J);
    benchmark::DoNotOptimize(d.data());
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
    i = (i + 1) % kConfigurations;
  }
  state.SetLabel(std::to_string(set.size()) + " distances");
}

// BM_DistanceSet/<inter-arm|sphere|box|cylinder|capsule>.
const bool kDistanceSetRegistered = [] {
  const std::pair<const char*, SetKind> kinds[] = {{"inter-arm", SetKind::InterArm},
                                                   {"sphere", SetKind::Sphere},
                                                   {"box", SetKind::Box},
                                                   {"cylinder", SetKind::Cylinder},
                                                   {"capsule", SetKind::Capsule}};
  for (const auto& [name, kind] : kinds) {
    vpc::bench::with_spread(benchmark::RegisterBenchmark(
        (std::string("BM_DistanceSet/") + name).c_str(), bm_distance_set, kind));
  }
  return true;
}();

}  // namespace
