// Cross-checks against FCL 0.7's closed forms: segment_segment_distance() against FCL's
// capsule–capsule (distances and witness points, nearly parallel links included) and the native
// sphere path against FCL's sphere–capsule. The obstacle distances (FCL boxes, cylinders and
// capsules) against exact and sampled references, moving obstacles and the validation of the
// obstacle factories: test_obstacle_distance.cpp.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <vpc/geometry/fcl_distance.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>

#include "support/matrix_compare.hpp"
#include "support/random.hpp"

namespace {

using vpc::Obstacle;
using vpc::Vec3;
using vpc::test::random_direction;

// Kinds of random segment pairs, degenerate ones included.
enum class PairKind {
  General,
  Parallel,
  NearlyParallel,
  CollinearOverlap,
  CollinearDisjoint,
  OnePoint,
  TwoPoints,
  Crossing,
  TouchingEnds,
  TShape,
  Short,
  Count
};

void random_pair(vpc::test::Random& rng, PairKind kind, Vec3* a0, Vec3* a1, Vec3* b0, Vec3* b1) {
  *a0 = rng.vec3(-1, 1);
  *a1 = rng.vec3(-1, 1);
  *b0 = rng.vec3(-1, 1);
  *b1 = rng.vec3(-1, 1);
  const Vec3 d = (*a1 - *a0).normalized();
  switch (kind) {
    case PairKind::General:
    case PairKind::Count:
      break;
    case PairKind::Parallel:
      if (rng.integer(0, 1) == 0) {  // axis-aligned, exactly parallel
        const int axis = rng.integer(0, 2);
        *a1 = *a0 + Vec3::Unit(axis) * rng.uniform(0.1, 1.0);
        *b1 = *b0 + Vec3::Unit(axis) * rng.uniform(-1.0, 1.0);
      } else {
        *b1 = *b0 + (*a1 - *a0) * rng.uniform(-1.5, 1.5);
      }
      break;
    case PairKind::NearlyParallel: {
      const Vec3 axis = d.cross(random_direction(rng)).normalized();
      *b1 = *b0 + Eigen::AngleAxisd(std::pow(10.0, rng.uniform(-6, -2)), axis) * d *
                      rng.uniform(0.1, 2.0);
      break;
    }
    case PairKind::CollinearOverlap:
      *b0 = *a0 + (*a1 - *a0) * rng.uniform(-0.5, 0.9);
      *b1 = *a0 + (*a1 - *a0) * rng.uniform(0.1, 1.5);
      break;
    case PairKind::CollinearDisjoint:
      *b0 = *a0 + (*a1 - *a0) * rng.uniform(1.1, 2.0);
      *b1 = *a0 + (*a1 - *a0) * rng.uniform(1.1, 3.0);
      break;
    case PairKind::OnePoint:
      if (rng.integer(0, 1) == 0) {
        *a1 = *a0;
      } else {
        *b1 = *b0;
      }
      break;
    case PairKind::TwoPoints:
      *a1 = *a0;
      *b1 = *b0;
      break;
    case PairKind::Crossing: {
      const Vec3 p = *a0 + (*a1 - *a0) * rng.uniform(0.05, 0.95);
      *b1 = p + (p - *b0) * rng.uniform(0.1, 1.0);
      break;
    }
    case PairKind::TouchingEnds:
      *b0 = rng.integer(0, 1) == 0 ? *a1 : *a0;
      break;
    case PairKind::TShape:
      *b0 = *a0 + (*a1 - *a0) * rng.uniform(0.0, 1.0);
      break;
    case PairKind::Short:
      *a1 = *a0 + random_direction(rng) * std::pow(10.0, rng.uniform(-9, -3));
      break;
  }
}

// Sine of the angle between two segments, 1 when one of them is a point.
double sin_angle(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  const Vec3 da = a1 - a0, db = b1 - b0;
  if (da.norm() < 1e-12 || db.norm() < 1e-12) return 1.0;
  return da.cross(db).norm() / (da.norm() * db.norm());
}

// segment_segment_distance() against FCL's capsule–capsule on >= 10 000 random pairs, degenerate
// cases included: distances (FCL minus the radii) to 1e-9 and, where the closest pair is unique
// and well-conditioned, FCL's witness points (radius-0 capsules: the axis points) to 1e-9.
// FCL 0.7 computes capsule–capsule in closed form (detail::capsuleCapsuleDistance) with both
// GST_LIBCCD and GST_INDEP provided the request is unsigned; the test checks both solvers.
TEST(FclDistance, SegmentDistanceMatchesFclCapsuleCapsule) {
  vpc::test::Random rng;
  const int trials = vpc::test::test_trials(12000);
  const int kinds = static_cast<int>(PairKind::Count);
  double worst_distance = 0.0, worst_point = 0.0, worst_alt_pair = 0.0;
  int points_checked = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const PairKind kind = static_cast<PairKind>(trial % kinds);
    Vec3 a0, a1, b0, b1;
    random_pair(rng, kind, &a0, &a1, &b0, &b1);
    const double ra = rng.uniform(0.0, 0.05), rb = rng.uniform(0.0, 0.05);
    const fcl::GJKSolverType solver = trial % 2 == 0 ? fcl::GST_LIBCCD : fcl::GST_INDEP;
    const vpc::SegmentDistance<double> r = vpc::segment_segment_distance(a0, a1, b0, b1);
    const vpc::FclCapsuleDistance f =
        vpc::fcl_capsule_capsule_distance(a0, a1, ra, b0, b1, rb, solver);
    const double err = std::abs(f.distance + ra + rb - r.distance);
    EXPECT_LE(err, 1e-9) << "trial " << trial << " kind " << static_cast<int>(kind);
    worst_distance = std::max(worst_distance, err);

    // Radius-0 capsules: FCL's nearest points are its closest points on the axes.
    const vpc::FclCapsuleDistance f0 =
        vpc::fcl_capsule_capsule_distance(a0, a1, 0, b0, b1, 0, solver);
    const bool well_conditioned = sin_angle(a0, a1, b0, b1) > 1e-2;
    if (r.unique && well_conditioned) {
      const double e_pts =
          std::max((f0.nearest_a - r.closest_a).norm(), (f0.nearest_b - r.closest_b).norm());
      EXPECT_LE(e_pts, 1e-9) << "trial " << trial << " kind " << static_cast<int>(kind);
      worst_point = std::max(worst_point, e_pts);
      ++points_checked;
    } else {
      // Not unique (or ill-conditioned): FCL's pair must be another closest pair.
      const double on_a = vpc::point_segment_distance(f0.nearest_a, a0, a1).distance;
      const double on_b = vpc::point_segment_distance(f0.nearest_b, b0, b1).distance;
      const double gap = std::abs((f0.nearest_a - f0.nearest_b).norm() - r.distance);
      const double e_alt = std::max({on_a, on_b, gap});
      EXPECT_LE(e_alt, 1e-9) << "trial " << trial << " kind " << static_cast<int>(kind);
      worst_alt_pair = std::max(worst_alt_pair, e_alt);
    }
  }
  EXPECT_GE(trials, 10000);
  EXPECT_GT(points_checked, trials / 2);
  RecordProperty("worst_distance_error", std::to_string(worst_distance));
  RecordProperty("worst_point_error", std::to_string(worst_point));
  std::cout << "[ fcl      ] capsule-capsule over " << trials << " pairs: worst distance error "
            << worst_distance << ", worst witness error " << worst_point << " (" << points_checked
            << " unique pairs), worst alternative-pair error " << worst_alt_pair << "\n";
}

// Below ~1e-6 rad FCL's normal-equation form loses accuracy on nearly parallel links (its error
// grows like eps / angle) while the cross-product form stays at rounding level. The truth is known
// by construction: lines crossing the common perpendicular n at distance `gap`.
TEST(FclDistance, NearlyParallelAccuracyComparedWithFcl) {
  vpc::test::Random rng;
  double worst_vpc = 0.0, worst_fcl = 0.0;
  for (int trial = 0; trial < vpc::test::test_trials(2000); ++trial) {
    const Vec3 d = random_direction(rng);
    const double angle = std::pow(10.0, rng.uniform(-12, -4));
    const Vec3 n = d.cross(random_direction(rng)).normalized();  // turn d about n: e stays ⟂ n
    const Vec3 e = (Eigen::AngleAxisd(angle, n) * d).normalized();
    const Vec3 c = rng.vec3(-1, 1);
    const double gap = trial % 2 == 0 ? 0.0 : rng.uniform(0.0, 0.2);
    const Vec3 a0 = c - rng.uniform(0.1, 1) * d, a1 = c + rng.uniform(0.1, 1) * d;
    const Vec3 b0 = c + gap * n - rng.uniform(0.1, 1) * e,
               b1 = c + gap * n + rng.uniform(0.1, 1) * e;
    const double ours = vpc::segment_segment_distance(a0, a1, b0, b1).distance;
    const double theirs = vpc::fcl_capsule_capsule_distance(a0, a1, 0, b0, b1, 0).distance;
    EXPECT_NEAR(ours, gap, 1e-14) << "trial " << trial << " angle " << angle;
    worst_vpc = std::max(worst_vpc, std::abs(ours - gap));
    worst_fcl = std::max(worst_fcl, std::abs(theirs - gap));
  }
  RecordProperty("worst_vpc_error", std::to_string(worst_vpc));
  RecordProperty("worst_fcl_error", std::to_string(worst_fcl));
  std::cout << "[ fcl      ] nearly parallel (1e-12..1e-4 rad): vpc worst " << worst_vpc
            << ", FCL worst " << worst_fcl << "\n";
}

// The native sphere path (no FCL) agrees with FCL's closed-form sphere–capsule, radius 0 included.
TEST(FclDistance, NativeSphereMatchesFclSphere) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(3000); ++trial) {
    Vec3 a0 = rng.vec3(-1, 1), a1 = rng.vec3(-1, 1);
    if (trial % 10 == 0) a1 = a0;
    const Vec3 c = rng.vec3(-1.5, 1.5);
    const double R = trial % 3 == 0 ? 0.0 : rng.uniform(0.0, 0.3);
    const double r = rng.uniform(0.0, 0.05);
    const vpc::LinkObstacleDistance nat = vpc::capsule_sphere_distance(a0, a1, r, c, R);
    double length = 0.0;
    const fcl::Transform3d tf_link = vpc::detail::fcl_segment_frame(a0, a1, &length);
    fcl::Transform3d tf_sphere = fcl::Transform3d::Identity();
    tf_sphere.translation() = c;
    const fcl::Capsuled capsule(r, length);
    const fcl::Sphered sphere(R);
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    const double d = fcl::distance(&capsule, tf_link, &sphere, tf_sphere, request, result);
    if (d < 0.0) {  // FCL's sphere–capsule does not report overlaps: -1
      EXPECT_LE(nat.distance, 1e-12) << "trial " << trial;
      continue;
    }
    EXPECT_NEAR(nat.distance, d, 1e-9) << "trial " << trial;
    ASSERT_TRUE(nat.normal_defined);
    EXPECT_MATRIX_NEAR(nat.obstacle_p, result.nearest_points[1], 1e-9) << "trial " << trial;
    EXPECT_MATRIX_NEAR(nat.link_p - r * nat.normal, result.nearest_points[0], 1e-9)
        << "trial " << trial;
    // The dispatcher of fcl_distance.hpp gives the native result.
    const vpc::LinkObstacleDistance via =
        vpc::capsule_obstacle_distance(a0, a1, r, Obstacle::sphere(c, R));
    EXPECT_EQ(via.distance, nat.distance);
  }
}

}  // namespace
