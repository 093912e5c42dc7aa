// Micro-benchmarks of the distances between collision shapes, per pair: mesh–mesh (FCL's OBBRSS
// trees with the containment test, the ground truth), hull–hull (FCL's GJK when apart, the native
// separating-axis test when overlapping), and capsule–capsule (the closed-form segment distance,
// the controller's default), on shapes of a robot link's size; and the ground truth's minimum
// over the link pairs of two 6-link arms with and without the broad phase.
#include <algorithm>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/geometry/capsule_fit.hpp>
#include <vpc/geometry/fcl_shape_distance.hpp>
#include <vpc/geometry/segment_distance.hpp>

#include "bench_common.hpp"
#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

// A link-like closed mesh: an icosphere of `level` stretched to 0.3 x 0.06 x 0.06 m (level 3:
// 642 vertices, 1280 triangles, the size of a UR5 collision mesh).
vpc::TriangleMesh shapes_link_mesh(int level) {
  vpc::TriangleMesh m = vpc::test::icosphere_mesh(1.0, level);
  for (vpc::Vec3& v : m.vertices) v = v.cwiseProduct(vpc::Vec3(0.15, 0.03, 0.03));
  return m;
}

vpc::FclLinkShapes shapes_mesh_link(int level) {
  vpc::LinkCollision link;
  link.link = "link";
  vpc::CollisionShape s;
  s.kind = vpc::ShapeKind::Mesh;
  s.mesh = vpc::test::shared_mesh(shapes_link_mesh(level));
  link.shapes = {s};
  return vpc::FclLinkShapes::from_collision(link);
}

vpc::FclLinkShapes shapes_hull_link(int level) {
  return vpc::FclLinkShapes::from_hull(vpc::convex_hull(shapes_link_mesh(level).vertices), 0,
                                       "hull");
}

vpc::Pose shapes_random_pose(vpc::test::Random& rng, const vpc::Vec3& center, double spread) {
  vpc::Pose p = vpc::Pose::Identity();
  p.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(rng.vector(4, -1, 1))).normalized().toRotationMatrix();
  p.translation() = center + rng.vec3(-spread, spread);
  return p;
}

// Pose pairs whose link distance (first shapes) lies in [lo, hi] m.
std::vector<std::pair<vpc::Pose, vpc::Pose>> shapes_poses(const vpc::FclLinkShapes& a,
                                                          const vpc::FclLinkShapes& b,
                                                          double lo,
                                                          double hi) {
  vpc::test::Random rng(131);
  std::vector<std::pair<vpc::Pose, vpc::Pose>> poses;
  while (poses.size() < 64) {
    const vpc::Pose pa = shapes_random_pose(rng, vpc::Vec3::Zero(), 0.0);
    const vpc::Pose pb = shapes_random_pose(rng, vpc::Vec3::Zero(), 0.35);
    const double d = vpc::fcl_link_distance(a, pa, b, pb).distance;
    if (d >= lo && d <= hi) poses.emplace_back(pa, pb);
  }
  return poses;
}

// One link pair through fcl_link_distance(): arg 0 = mesh–mesh (level-3 meshes), 1 = hull–hull
// (the hulls of level-2 meshes, 162 vertices), apart by 0.02-0.3 m; 2 = hull–hull overlapping.
void BM_ShapePairDistance(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const vpc::FclLinkShapes a = kind == 0 ? shapes_mesh_link(3) : shapes_hull_link(2);
  const vpc::FclLinkShapes b = kind == 0 ? shapes_mesh_link(3) : shapes_hull_link(2);
  const auto poses = kind == 2 ? shapes_poses(a, b, -0.03, -0.002) : shapes_poses(a, b, 0.02, 0.3);
  std::size_t i = 0;
  for (auto _ : state) {
    const vpc::FclShapeDistance r = vpc::fcl_link_distance(a, poses[i].first, b, poses[i].second);
    benchmark::DoNotOptimize(r);
    i = (i + 1) % poses.size();
  }
  state.SetLabel(kind == 0   ? "mesh-mesh, 1280 triangles each"
                 : kind == 1 ? "hull-hull, 162 vertices each, apart"
                             : "hull-hull, 162 vertices each, overlapping");
}
BENCHMARK(BM_ShapePairDistance)->DenseRange(0, 2)->Apply(vpc::bench::spread);

// The same pairs as enclosing capsules (fit_capsule() of the mesh's vertices): the closed-form
// segment distance minus the radii.
void BM_ShapeCapsulePairDistance(benchmark::State& state) {
  const vpc::FclLinkShapes a = shapes_mesh_link(3);
  vpc::PointSet points;
  for (const vpc::Vec3& v : shapes_link_mesh(3).vertices) points.add(v);
  const vpc::Capsule c = vpc::fit_capsule(points);
  const auto poses = shapes_poses(a, a, 0.02, 0.3);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [pa, pb] = poses[i];
    const vpc::SegmentDistance<double> r =
        vpc::segment_segment_distance<double>(pa * c.a, pa * c.b, pb * c.a, pb * c.b);
    benchmark::DoNotOptimize(r.distance - 2.0 * c.radius);
    i = (i + 1) % poses.size();
  }
  state.SetLabel("capsule-capsule");
}
BENCHMARK(BM_ShapeCapsulePairDistance)->Apply(vpc::bench::spread);

// The ground truth of a scene: two arms of 6 mesh links each (level-2 meshes), posed as two
// chains 0.5 m apart, the 36 inter-arm pairs and the 2 x 10 non-adjacent self pairs; arg 1 =
// fcl_minimum_distance() (broad phase), arg 0 = every pair measured.
void BM_ShapeSceneMinimum(benchmark::State& state) {
  const bool broad = state.range(0) != 0;
  const vpc::FclLinkShapes link = shapes_mesh_link(2);
  vpc::test::Random rng(137);
  std::vector<std::vector<vpc::FclLinkPair>> scenes;
  for (int s = 0; s < 16; ++s) {
    std::vector<vpc::Pose> poses;
    for (int arm = 0; arm < 2; ++arm) {
      vpc::Vec3 at(0.0, arm == 0 ? -0.25 : 0.25, 0.0);
      for (int k = 0; k < 6; ++k) {
        const vpc::Vec3 step = 0.25 * vpc::test::random_direction(rng);
        vpc::Pose p = vpc::Pose::Identity();
        p.linear() =
            Eigen::Quaterniond::FromTwoVectors(vpc::Vec3::UnitX(), step).toRotationMatrix();
        p.translation() = at + 0.5 * step;
        poses.push_back(p);
        at += step;
      }
    }
    std::vector<vpc::FclLinkPair> pairs;
    for (int i = 0; i < 12; ++i) {
      for (int j = i + 1; j < 12; ++j) {
        const bool same_arm = (i < 6) == (j < 6);
        if (same_arm && j - i < 2) continue;  // adjacent links touch at their joint
        pairs.push_back(
            {&link, poses[static_cast<std::size_t>(i)], &link, poses[static_cast<std::size_t>(j)]});
      }
    }
    scenes.push_back(pairs);
  }
  std::size_t i = 0;
  double measured = 0.0, bounded = 0.0;
  for (auto _ : state) {
    if (broad) {
      const vpc::FclMinimumDistance m = vpc::fcl_minimum_distance(scenes[i]);
      measured += static_cast<double>(m.pairs_measured);
      bounded += static_cast<double>(m.pairs_bounded);
      benchmark::DoNotOptimize(m);
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (const vpc::FclLinkPair& p : scenes[i]) {
        best =
            std::min(best, vpc::fcl_link_distance(*p.a, p.world_T_a, *p.b, p.world_T_b).distance);
      }
      measured += static_cast<double>(scenes[i].size());
      benchmark::DoNotOptimize(best);
    }
    i = (i + 1) % scenes.size();
  }
  state.counters["pairs_measured"] =
      benchmark::Counter(measured, benchmark::Counter::kAvgIterations);
  state.counters["pairs_bounded"] = benchmark::Counter(bounded, benchmark::Counter::kAvgIterations);
  state.SetLabel(std::to_string(scenes[0].size()) + " pairs" + (broad ? ", broad phase" : ""));
}
BENCHMARK(BM_ShapeSceneMinimum)->ArgName("broad")->Arg(0)->Arg(1)->Apply(vpc::bench::spread);

}  // namespace
