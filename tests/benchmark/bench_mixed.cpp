// The collision models on the robots' own shapes:
//
//   BM_PiecePairDistance/<pair>   one distance between two posed shapes 0.02-0.3 m apart:
//                                 capsule-capsule (closed form, the screen), and the convex
//                                 pieces of CollisionModel::Mixed through FCL's GJK: box-box,
//                                 box-cylinder, cylinder-cylinder (a cylinder is its 32-sided
//                                 prism) and hull-hull (the hulls of two 162-vertex meshes)
//   BM_MixedDistanceSet/<scene>/<model>   DistanceSet::compute() at random configurations near
//                                 the start pose: pr2 (models/pr2_arms.urdf, self-collision on),
//                                 ur5 (two models/ur5.urdf arms 0.8 m apart), for capsules and
//                                 mixed
//   BM_MixedStep/<scene>/<model>  one controller step (VpcController::step()) of the closed loop
//                                 from the start pose, default options with self-collision:
//                                 pr2 (the paper's q_init to the section 5.2 goal) and ur5 (two
//                                 arms, tool down, to goals 0.3 rad away), for paper_segments (the
//                                 PR2's kinematics only), capsules and mixed. Each iteration is
//                                 the loop's next step; only step() is timed. Counters: solved
//                                 (fraction of steps whose command is the solution), evals,
//                                 median_ms (the median step).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/constraints/collision.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/geometry/convex_pieces.hpp>
#include <vpc/geometry/link_capsules.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/geometry/self_collision.hpp>
#include <vpc/simulation/simulator.hpp>

#include "bench_common.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

vpc::ConvexPiece mixed_piece(const vpc::CollisionShape& s) {
  vpc::LinkCollision link;
  link.link = "piece";
  link.body = 0;
  link.shapes = {s};
  return vpc::detail::make_convex_piece(link, s, "piece", {});
}

vpc::Pose mixed_pose(vpc::test::Random& rng, double spread) {
  vpc::Pose p = vpc::Pose::Identity();
  p.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(rng.vector(4, -1, 1))).normalized().toRotationMatrix();
  p.translation() = rng.vec3(-spread, spread);
  return p;
}

void BM_PiecePairDistance(benchmark::State& state, int kind) {
  vpc::CollisionShape box, cyl, mesh;
  box.kind = vpc::ShapeKind::Box;
  box.half_extents = vpc::Vec3(0.1, 0.05, 0.03);
  cyl.kind = vpc::ShapeKind::Cylinder;
  cyl.radius = 0.05;
  cyl.length = 0.2;
  mesh.kind = vpc::ShapeKind::Mesh;
  vpc::TriangleMesh m = vpc::test::icosphere_mesh(1.0, 2);
  for (vpc::Vec3& v : m.vertices) v = v.cwiseProduct(vpc::Vec3(0.15, 0.03, 0.03));
  mesh.mesh = vpc::test::shared_mesh(m);
  const vpc::CollisionShape* shapes[4][2] = {
      {&box, &box}, {&box, &box}, {&box, &cyl}, {&cyl, &cyl}};
  if (kind == 4) shapes[0][0] = shapes[0][1] = &mesh;
  const int k = kind == 4 ? 0 : kind;
  const vpc::ConvexPiece a = mixed_piece(*shapes[k][0]), b = mixed_piece(*shapes[k][1]);
  vpc::test::Random rng(17);
  std::vector<std::pair<vpc::Pose, vpc::Pose>> poses;
  while (poses.size() < 64) {
    const vpc::Pose pa = mixed_pose(rng, 0.0), pb = mixed_pose(rng, 0.35);
    const double d = vpc::fcl_link_distance(a.shapes, pa, b.shapes, pb).distance;
    if (d >= 0.02 && d <= 0.3) poses.emplace_back(pa, pb);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::Pose& pa = poses[i].first;
    const vpc::Pose& pb = poses[i].second;
    if (kind == 0) {  // the pieces' enclosing capsules
      const auto r =
          vpc::segment_segment_distance(vpc::Vec3(pa * a.bound.a), vpc::Vec3(pa * a.bound.b),
                                        vpc::Vec3(pb * b.bound.a), vpc::Vec3(pb * b.bound.b));
      benchmark::DoNotOptimize(r.distance);
    } else {
      const vpc::FclShapeDistance r = vpc::fcl_link_distance(a.shapes, pa, b.shapes, pb);
      benchmark::DoNotOptimize(r.distance);
    }
    i = (i + 1) % poses.size();
  }
}

const bool kPiecePairsRegistered = [] {
  const char* names[] = {"capsule-capsule", "box-box", "box-cylinder", "cylinder-cylinder",
                         "hull-hull"};
  for (int k = 0; k < 5; ++k) {
    vpc::bench::with_spread(benchmark::RegisterBenchmark(
        (std::string("BM_PiecePairDistance/") + names[k]).c_str(), BM_PiecePairDistance, k));
  }
  return true;
}();

// A scene of the benchmarks: arms with their start joints and goals.
vpc::test::ArmScene mixed_scene(const std::string& name, vpc::CollisionModel model) {
  vpc::test::ArmScene s;
  if (name == "pr2") {
    const vpc::VecX q0 = vpc::pr2_paper_q_init(), q_star = vpc::pr2_paper_q_star_5_2();
    for (int a = 0; a < 2; ++a) {
      const std::string side = a == 0 ? "r" : "l";
      s.add_arm(model == vpc::CollisionModel::PaperSegments ? vpc::test::pr2_arm(side)
                                                            : vpc::test::pr2_arm_shapes(side),
                vpc::test::pr2_urdf(q0, a), vpc::test::pr2_urdf(q_star, a));
    }
    return s;
  }
  const auto ur5 = vpc::ArmModel<double>::from_urdf_file(vpc::test::models_dir() + "/ur5.urdf",
                                                         "base_link", "camera_optical_frame");
  vpc::Pose right = vpc::Pose::Identity();
  right.translation() = vpc::Vec3(0.0, 0.8, 0.0);
  vpc::VecX q0(6), goal_a(6), goal_b(6);
  q0 << 0.0, -1.6, 1.6, -1.57, -1.57, 0.0;
  goal_a << 0.3, -1.2, 1.4, -1.8, -1.57, 0.0;
  goal_b << -0.3, -1.2, 1.4, -1.8, -1.57, 0.0;
  s.add_arm(ur5, q0, goal_a);
  s.add_arm(ur5.placed(right), q0, goal_b);
  return s;
}

vpc::VpcOptions mixed_options(vpc::CollisionModel model) {
  vpc::VpcOptions o;
  o.collision_model = model;
  o.self_collision = model != vpc::CollisionModel::PaperSegments;
  return o;
}

void BM_MixedDistanceSet(benchmark::State& state, std::string scene, vpc::CollisionModel model) {
  const vpc::test::ArmScene s = mixed_scene(scene, model);
  std::vector<const vpc::ArmModel<double>*> models;
  std::vector<vpc::LinkGeometry<double>> links;
  std::vector<std::vector<vpc::DisabledPair>> disabled;
  for (const auto& m : s.models) {
    models.push_back(&m);
    links.push_back(vpc::link_capsules(m, model, 0.0));
    disabled.push_back(vpc::disabled_self_pairs(m, links.back(), 0.02));
  }
  vpc::DistanceSetOptions o;
  o.self_collision = true;
  o.d_min = 0.1;
  o.self_d_min = 0.02;
  o.self_disabled = disabled;
  o.exact_shapes = model == vpc::CollisionModel::Mixed;
  const vpc::DistanceSet set(models, links, {}, o);
  vpc::test::Random rng(3);
  std::vector<std::vector<vpc::ArmData<double>>> data(16);
  for (auto& d : data) {
    for (std::size_t a = 0; a < s.models.size(); ++a) {
      d.emplace_back(s.models[a]);
      vpc::forward_kinematics(s.models[a], s.q0[a] + rng.vector(s.models[a].dof(), -0.3, 0.3),
                              d.back());
    }
  }
  std::vector<std::vector<const vpc::ArmData<double>*>> ptrs(data.size());
  for (std::size_t k = 0; k < data.size(); ++k) {
    for (const auto& d : data[k]) ptrs[k].push_back(&d);
  }
  vpc::VecX d(set.size());
  vpc::MatX J(set.size(), set.total_dof());
  std::size_t i = 0;
  for (auto _ : state) {
    set.compute(ptrs[i], 0.0, d, J);
    benchmark::DoNotOptimize(d.data());
    i = (i + 1) % ptrs.size();
  }
  state.SetLabel(std::to_string(set.size()) + " rows");
}

void BM_MixedStep(benchmark::State& state, std::string scene, vpc::CollisionModel model) {
  const vpc::test::ArmScene s = mixed_scene(scene, model);
  const vpc::VpcOptions o = mixed_options(model);
  vpc::VpcController controller(s.tasks, {}, o, vpc::ControllerOptions{});
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  double t = 0.0, solved = 0.0, evals = 0.0, steps = 0.0;
  std::vector<double> times;
  for (auto _ : state) {
    const std::vector<vpc::ArmMeasurement> m = s.measure(sim);
    const auto start = std::chrono::steady_clock::now();
    const vpc::StepResult r = controller.step(m, t);
    const auto stop = std::chrono::steady_clock::now();
    times.push_back(std::chrono::duration<double>(stop - start).count());
    state.SetIterationTime(times.back());
    solved += r.source == vpc::CommandSource::Solution ? 1.0 : 0.0;
    evals += r.evaluations;
    steps += 1.0;
    sim.step(r.command, o.dt);
    t += o.dt;
  }
  state.counters["solved"] = solved / steps;
  state.counters["evals"] = evals / steps;
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = times.empty() ? 0.0 : 1e3 * times[times.size() / 2];
}

const bool kMixedRegistered = [] {
  const std::pair<const char*, vpc::CollisionModel> models[] = {
      {"paper_segments", vpc::CollisionModel::PaperSegments},
      {"capsules", vpc::CollisionModel::Capsules},
      {"mixed", vpc::CollisionModel::Mixed}};
  const int steps = vpc::bench::env_int("VPC_BENCH_MIXED_STEPS", 80);
  for (const std::string scene : {"pr2", "ur5"}) {
    for (const auto& [name, model] : models) {
      if (model != vpc::CollisionModel::PaperSegments) {
        vpc::bench::with_spread(
            benchmark::RegisterBenchmark(("BM_MixedDistanceSet/" + scene + "/" + name).c_str(),
                                         BM_MixedDistanceSet, scene, model));
      }
      if (scene == "ur5" && model == vpc::CollisionModel::PaperSegments) continue;
      vpc::bench::with_spread(
          benchmark::RegisterBenchmark(("BM_MixedStep/" + scene + "/" + name).c_str(), BM_MixedStep,
                                       scene, model))
          ->UseManualTime()
          ->Iterations(steps)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
