// Closed-form segment–segment and point–segment distances (paper eq. 16, Fig. 1): brute force,
// exact references, degenerate cases, closest-point consistency, derivatives, float vs double.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <unsupported/Eigen/AutoDiff>

#include <vpc/geometry/segment_distance.hpp>

#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/random.hpp"

namespace {

using vpc::Vec3;
using Seg = vpc::SegmentDistance<double>;

Seg seg_dist(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  return vpc::segment_segment_distance(a0, a1, b0, b1);
}

// Reference point–segment distance in long double, written independently of the library.
template <typename T>
T ref_point_segment(const Eigen::Matrix<T, 3, 1>& p,
                    const Eigen::Matrix<T, 3, 1>& a0,
                    const Eigen::Matrix<T, 3, 1>& a1) {
  const Eigen::Matrix<T, 3, 1> d = a1 - a0;
  const T dd = d.squaredNorm();
  T u = dd > T(0) ? (p - a0).dot(d) / dd : T(0);
  u = std::min(T(1), std::max(T(0), u));
  return (p - (a0 + u * d)).norm();
}

// Exact reference in long double: the minimum of the convex quadratic over the unit square is the
// interior stationary point (if inside) or the minimum over the four edges (point–segment). The
// interior point takes s from cross products and t by projection, so that nearly parallel pairs
// keep a reference accurate to long-double rounding.
long double ref_segment_segment(const Vec3& a0d,
                                const Vec3& a1d,
                                const Vec3& b0d,
                                const Vec3& b1d) {
  using V = Eigen::Matrix<long double, 3, 1>;
  const V a0 = a0d.cast<long double>(), a1 = a1d.cast<long double>();
  const V b0 = b0d.cast<long double>(), b1 = b1d.cast<long double>();
  long double best = std::min({ref_point_segment(a0, b0, b1), ref_point_segment(a1, b0, b1),
                               ref_point_segment(b0, a0, a1), ref_point_segment(b1, a0, a1)});
  const V da = a1 - a0, db = b1 - b0, n = da.cross(db);
  const long double nn = n.squaredNorm();
  if (nn > 0) {
    const long double s = (b0 - a0).cross(db).dot(n) / nn;
    if (s >= 0 && s <= 1) {
      const V pa = a0 + s * da;
      const long double t = (pa - b0).dot(db) / db.squaredNorm();
      if (t >= 0 && t <= 1) best = std::min(best, (pa - b0 - t * db).norm());
    }
  }
  return best;
}

Vec3 random_unit(vpc::test::Random& rng) {
  Vec3 v;
  do {
    v = rng.vec3(-1, 1);
  } while (v.norm() < 0.1 || v.norm() > 1.0);
  return v.normalized();
}

// A unit vector making a tiny angle with `d`.
Vec3 tilted(const Vec3& d, double angle, vpc::test::Random& rng) {
  Vec3 perp = d.cross(random_unit(rng)).normalized();
  return (Eigen::AngleAxisd(angle, perp) * d).normalized();
}

// Closest-point invariants that hold for every result: parameters in [0, 1], points on the
// segments at those parameters, distance = |closest_a - closest_b|, and first-order optimality.
void expect_consistent(
    const Seg& r, const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double tol) {
  ASSERT_GE(r.s, 0.0);
  ASSERT_LE(r.s, 1.0);
  ASSERT_GE(r.t, 0.0);
  ASSERT_LE(r.t, 1.0);
  EXPECT_MATRIX_NEAR(r.closest_a, a0 + r.s * (a1 - a0), tol);
  EXPECT_MATRIX_NEAR(r.closest_b, b0 + r.t * (b1 - b0), tol);
  EXPECT_NEAR((r.closest_a - r.closest_b).norm(), r.distance, tol);
  // Optimality (KKT) in s and t: moving inside [0,1] does not decrease the distance.
  const Vec3 diff = r.closest_a - r.closest_b;
  const double g_s = diff.dot(a1 - a0), g_t = -diff.dot(b1 - b0);
  const double scale = tol * (1.0 + (a1 - a0).norm() + (b1 - b0).norm());
  if (r.s > 0.0 && r.s < 1.0) {
    EXPECT_NEAR(g_s, 0.0, scale);
  }
  if (r.s == 0.0) {
    EXPECT_GE(g_s, -scale);
  }
  if (r.s == 1.0) {
    EXPECT_LE(g_s, scale);
  }
  if (r.t > 0.0 && r.t < 1.0) {
    EXPECT_NEAR(g_t, 0.0, scale);
  }
  if (r.t == 0.0) {
    EXPECT_GE(g_t, -scale);
  }
  if (r.t == 1.0) {
    EXPECT_LE(g_t, scale);
  }
}

// Sampling on an (n+1)^2 grid of (s, t) never beats the closed form, and comes within the grid
// resolution bound (|da| + |db|) / (2n) of it.
TEST(SegmentDistance, MatchesBruteForceSamplingOnRandomPairs) {
  vpc::test::Random rng;
  const int n = 200;
  double worst_gap = 0.0;
  for (int trial = 0; trial < vpc::test::test_trials(300); ++trial) {
    Vec3 a0 = rng.vec3(-1, 1), a1 = rng.vec3(-1, 1), b0 = rng.vec3(-1, 1), b1 = rng.vec3(-1, 1);
    if (trial % 4 == 1) b1 = b0 + (a1 - a0) * rng.uniform(-1.5, 1.5);  // parallel
    if (trial % 4 == 2) b1 = b0 + tilted((a1 - a0).normalized(), 1e-7, rng) * rng.uniform(0.1, 2);
    const Seg r = seg_dist(a0, a1, b0, b1);
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i) {
      const Vec3 pa = a0 + (a1 - a0) * (double(i) / n);
      for (int j = 0; j <= n; ++j) {
        sampled = std::min(sampled, (pa - (b0 + (b1 - b0) * (double(j) / n))).norm());
      }
    }
    const double resolution = ((a1 - a0).norm() + (b1 - b0).norm()) / (2.0 * n);
    EXPECT_GE(sampled, r.distance - 1e-12) << "trial " << trial;
    EXPECT_LE(sampled, r.distance + resolution + 1e-12) << "trial " << trial;
    worst_gap = std::max(worst_gap, sampled - r.distance);
  }
  RecordProperty("worst_sampling_gap", std::to_string(worst_gap));
}

// Against an exact long-double reference, on random, parallel, nearly parallel, short and crossing
// pairs, with the closest-point invariants.
TEST(SegmentDistance, MatchesExactReferenceAndIsConsistent) {
  vpc::test::Random rng;
  double worst = 0.0;
  for (int trial = 0; trial < vpc::test::test_trials(20000); ++trial) {
    const double scale = std::pow(10.0, rng.uniform(-2, 1));
    const Vec3 offset = rng.vec3(-3, 3);
    Vec3 a0 = rng.vec3(-1, 1), a1 = rng.vec3(-1, 1), b0 = rng.vec3(-1, 1), b1 = rng.vec3(-1, 1);
    switch (trial % 8) {
      case 1:  // exactly parallel direction (up to rounding)
        b1 = b0 + (a1 - a0) * rng.uniform(-2, 2);
        break;
      case 2:  // nearly parallel, 1e-12 .. 1e-3 rad
        b1 = b0 + tilted((a1 - a0).normalized(), std::pow(10.0, rng.uniform(-12, -3)), rng) *
                      rng.uniform(0.05, 2);
        break;
      case 3:  // crossing: both pass through one point
      {
        const Vec3 p = rng.vec3(-1, 1);
        a0 = p - random_unit(rng) * rng.uniform(0.01, 1);
        a1 = p + (p - a0).normalized() * rng.uniform(0.01, 1);
        b0 = p - random_unit(rng) * rng.uniform(0.01, 1);
        b1 = p + (p - b0).normalized() * rng.uniform(0.01, 1);
        break;
      }
      case 4:  // very short segment
        a1 = a0 + random_unit(rng) * std::pow(10.0, rng.uniform(-14, -4));
        break;
      case 5:  // zero-length segment
        b1 = b0;
        break;
      case 6:  // touching: an end of b on segment a
        b0 = a0 + (a1 - a0) * rng.uniform(0, 1);
        break;
      default:
        break;
    }
    a0 = offset + scale * a0;
    a1 = offset + scale * a1;
    b0 = offset + scale * b0;
    b1 = offset + scale * b1;
    const Seg r = seg_dist(a0, a1, b0, b1);
    const double ref = static_cast<double>(ref_segment_segment(a0, a1, b0, b1));
    const double tol = 1e-14 * (1.0 + offset.norm() + 2.0 * scale);
    EXPECT_NEAR(r.distance, ref, tol) << "trial " << trial << " case " << trial % 8;
    worst = std::max(worst, std::abs(r.distance - ref) / (1.0 + offset.norm() + 2.0 * scale));
    expect_consistent(r, a0, a1, b0, b1, 1e-12 * (1.0 + offset.norm() + 2.0 * scale));
    // Symmetric in the two segments and in the orientation of each.
    EXPECT_NEAR(seg_dist(b0, b1, a0, a1).distance, r.distance, tol);
    EXPECT_NEAR(seg_dist(a1, a0, b1, b0).distance, r.distance, tol);
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(SegmentDistance, ParallelOverlapReturnsMidpointAndIsNotUnique) {
  const Vec3 a0(0, 0, 0), a1(1, 0, 0);
  const Seg r = seg_dist(a0, a1, Vec3(0.25, 1, 0), Vec3(1.5, 1, 0));
  EXPECT_FALSE(r.unique);
  EXPECT_NEAR(r.distance, 1.0, 1e-15);
  EXPECT_NEAR(r.s, 0.625, 1e-15);  // middle of the overlap [0.25, 1]
  EXPECT_NEAR(r.t, 0.3, 1e-15);
  EXPECT_MATRIX_NEAR(r.closest_a, Vec3(0.625, 0, 0), 1e-15);
  EXPECT_MATRIX_NEAR(r.closest_b, Vec3(0.625, 1, 0), 1e-15);
}

TEST(SegmentDistance, AntiParallelOverlap) {
  const Seg r = seg_dist(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1.5, 0, 2), Vec3(0.25, 0, 2));
  EXPECT_FALSE(r.unique);
  EXPECT_NEAR(r.distance, 2.0, 1e-15);
  EXPECT_NEAR(r.s, 0.625, 1e-15);
  EXPECT_NEAR(r.t, 0.7, 1e-15);
}

TEST(SegmentDistance, CollinearOverlapIsZeroAndNotUnique) {
  const Seg r = seg_dist(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0, 0), Vec3(2, 0, 0));
  EXPECT_FALSE(r.unique);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_NEAR(r.s, 0.75, 1e-15);
  // b contains a: the overlap is all of a.
  const Seg inside = seg_dist(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0), Vec3(-2, 0, 0));
  EXPECT_FALSE(inside.unique);
  EXPECT_NEAR(inside.s, 0.5, 1e-15);
  EXPECT_NEAR(inside.distance, 0.0, 1e-15);
}

TEST(SegmentDistance, CollinearDisjointUsesNearestEnds) {
  const Vec3 a0(0, 0, 0), a1(1, 0, 0);
  Seg r = seg_dist(a0, a1, Vec3(2, 0, 0), Vec3(3, 0, 0));
  EXPECT_TRUE(r.unique);
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_EQ(r.s, 1.0);
  EXPECT_EQ(r.t, 0.0);
  r = seg_dist(a0, a1, Vec3(3, 0, 0), Vec3(2, 0, 0));
  EXPECT_EQ(r.s, 1.0);
  EXPECT_EQ(r.t, 1.0);
  r = seg_dist(a0, a1, Vec3(-3, 0, 0), Vec3(-2, 0, 0));
  EXPECT_EQ(r.s, 0.0);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_DOUBLE_EQ(r.distance, 2.0);
  // Parallel, offset and disjoint: end to end.
  r = seg_dist(a0, a1, Vec3(2, 1, 0), Vec3(4, 1, 0));
  EXPECT_TRUE(r.unique);
  EXPECT_DOUBLE_EQ(r.distance, std::sqrt(2.0));
}

// Parallel segments whose projections meet in one point have a unique closest pair.
TEST(SegmentDistance, ParallelProjectionsTouchingAtOnePointAreUnique) {
  const Seg r = seg_dist(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(2, 1, 0));
  EXPECT_TRUE(r.unique);
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_EQ(r.s, 1.0);
  EXPECT_EQ(r.t, 0.0);
}

// Parallel segments of random direction: the rounding of the direction must not break the branch.
TEST(SegmentDistance, RotatedParallelSegmentsAreDetected) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(2000); ++trial) {
    const Vec3 d = random_unit(rng);
    const Vec3 perp = d.cross(random_unit(rng)).normalized();
    const double gap = rng.uniform(0.0, 0.5);
    const Vec3 a0 = rng.vec3(-2, 2);
    const double la = rng.uniform(0.1, 1.0);
    const Vec3 a1 = a0 + la * d;
    // b covers [u_lo, u_hi] along d (always overlapping a), in either orientation.
    const double u_lo = rng.uniform(-0.5, 0.5) * la, u_hi = u_lo + rng.uniform(0.6, 1.5) * la;
    Vec3 b0 = a0 + u_lo * d + gap * perp, b1 = a0 + u_hi * d + gap * perp;
    if (trial % 2 == 1) std::swap(b0, b1);
    const Seg r = seg_dist(a0, a1, b0, b1);
    EXPECT_NEAR(r.distance, gap, 1e-14) << "trial " << trial;
    EXPECT_FALSE(r.unique) << "trial " << trial;
    // Midpoint of the overlap of b's projection with a.
    const double lo = std::max(0.0, u_lo / la), hi = std::min(1.0, u_hi / la);
    EXPECT_NEAR(r.s, 0.5 * (lo + hi), 1e-12) << "trial " << trial;
  }
}

TEST(SegmentDistance, PointLikeSegments) {
  const Vec3 p(0.3, 0.4, 0.0), q(1.0, 2.0, 2.0);
  // Both points.
  Seg r = seg_dist(p, p, q, q);
  EXPECT_DOUBLE_EQ(r.distance, (p - q).norm());
  EXPECT_TRUE(r.unique);
  EXPECT_EQ(r.s, 0.0);
  EXPECT_EQ(r.t, 0.0);
  // A point and a segment, in both orders.
  r = seg_dist(p, p, Vec3(-1, 0, 0), Vec3(1, 0, 0));
  EXPECT_DOUBLE_EQ(r.distance, 0.4);
  EXPECT_NEAR(r.t, 0.65, 1e-15);
  EXPECT_MATRIX_NEAR(r.closest_a, p, 0.0);
  r = seg_dist(Vec3(-1, 0, 0), Vec3(1, 0, 0), p, p);
  EXPECT_DOUBLE_EQ(r.distance, 0.4);
  EXPECT_NEAR(r.s, 0.65, 1e-15);
  // A rounding-level segment counts as a point.
  r = seg_dist(p, p + Vec3(1e-20, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0));
  EXPECT_NEAR(r.distance, 0.4, 1e-15);
  EXPECT_EQ(r.s, 0.0);
  // The same point twice.
  r = seg_dist(p, p, p, p);
  EXPECT_EQ(r.distance, 0.0);
}

TEST(SegmentDistance, CrossingSegmentsAreAtZero) {
  Seg r = seg_dist(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0));
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_DOUBLE_EQ(r.s, 0.5);
  EXPECT_DOUBLE_EQ(r.t, 0.5);
  // Skew: crossing in projection, 0.5 apart.
  r = seg_dist(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0.2, -1, 0.5), Vec3(0.2, 1, 0.5));
  EXPECT_DOUBLE_EQ(r.distance, 0.5);
  EXPECT_MATRIX_NEAR(r.closest_a, Vec3(0.2, 0, 0), 1e-15);
  EXPECT_MATRIX_NEAR(r.closest_b, Vec3(0.2, 0, 0.5), 1e-15);
}

TEST(SegmentDistance, TouchingAtEndpointsIsExactlyZero) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(1000); ++trial) {
    const Vec3 a0 = rng.vec3(-1, 1), a1 = rng.vec3(-1, 1), b1 = rng.vec3(-1, 1);
    const Seg end_to_end = seg_dist(a0, a1, a1, b1);  // a's end is b's start
    EXPECT_EQ(end_to_end.distance, 0.0) << "trial " << trial;
    const Seg start_to_start = seg_dist(a0, a1, a0, b1);
    EXPECT_EQ(start_to_start.distance, 0.0) << "trial " << trial;
  }
  // T shape: an end of b touches the interior of a.
  const Seg t_shape = seg_dist(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0.5, 0, 0), Vec3(0.5, 0, 1));
  EXPECT_EQ(t_shape.distance, 0.0);
  EXPECT_DOUBLE_EQ(t_shape.s, 0.25);
  EXPECT_EQ(t_shape.t, 0.0);
}

// Nearly parallel links keep an accurate distance even where their closest points are
// ill-conditioned (angles down to 1e-15 rad, including nearly parallel crossing links).
TEST(SegmentDistance, NearlyParallelDistanceIsAccurate) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(3000); ++trial) {
    const Vec3 d = random_unit(rng);
    const double angle = std::pow(10.0, rng.uniform(-15, -2));
    // e is d turned about n: n stays exactly perpendicular to both (a cross product of nearly
    // parallel vectors would not be).
    const Vec3 n = d.cross(random_unit(rng)).normalized();
    const Vec3 e = (Eigen::AngleAxisd(angle, n) * d).normalized();
    const Vec3 c = rng.vec3(-1, 1);
    const double gap = trial % 3 == 0 ? 0.0 : rng.uniform(0, 0.2);
    const Vec3 a0 = c - rng.uniform(0.1, 1) * d, a1 = c + rng.uniform(0.1, 1) * d;
    const Vec3 b0 = c + gap * n - rng.uniform(0.1, 1) * e,
               b1 = c + gap * n + rng.uniform(0.1, 1) * e;
    const Seg r = seg_dist(a0, a1, b0, b1);
    // The common perpendicular is n at c: the distance is `gap`, up to the input rounding.
    EXPECT_NEAR(r.distance, gap, 1e-14) << "trial " << trial << " angle " << angle;
    const double ref = static_cast<double>(ref_segment_segment(a0, a1, b0, b1));
    EXPECT_NEAR(r.distance, ref, 1e-14) << "trial " << trial << " angle " << angle;
    expect_consistent(r, a0, a1, b0, b1, 1e-12);
  }
}

TEST(PointSegmentDistance, Cases) {
  const Vec3 a0(0, 0, 0), a1(2, 0, 0);
  auto r = vpc::point_segment_distance(Vec3(0.5, 1, 0), a0, a1);  // projects inside
  EXPECT_DOUBLE_EQ(r.distance, 1.0);
  EXPECT_DOUBLE_EQ(r.t, 0.25);
  EXPECT_MATRIX_NEAR(r.closest, Vec3(0.5, 0, 0), 1e-15);
  r = vpc::point_segment_distance(Vec3(-3, 4, 0), a0, a1);  // before a0
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.t, 0.0);
  r = vpc::point_segment_distance(Vec3(5, 0, 4), a0, a1);  // beyond a1
  EXPECT_DOUBLE_EQ(r.distance, 5.0);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_MATRIX_NEAR(r.closest, a1, 0.0);
  r = vpc::point_segment_distance(Vec3(1.2, 0, 0), a0, a1);  // on the segment
  EXPECT_EQ(r.distance, 0.0);
  r = vpc::point_segment_distance(Vec3(1, 1, 1), a0, a0);  // zero-length segment
  EXPECT_DOUBLE_EQ(r.distance, std::sqrt(3.0));
  EXPECT_EQ(r.t, 0.0);
  // Random points against the long-double reference.
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(5000); ++trial) {
    const Vec3 p = rng.vec3(-2, 2), b0 = rng.vec3(-1, 1), b1 = rng.vec3(-1, 1);
    const auto q = vpc::point_segment_distance(p, b0, b1);
    using V = Eigen::Matrix<long double, 3, 1>;
    const V pl = p.cast<long double>(), b0l = b0.cast<long double>(), b1l = b1.cast<long double>();
    EXPECT_NEAR(q.distance, static_cast<double>(ref_point_segment(pl, b0l, b1l)), 1e-14);
    EXPECT_NEAR((p - q.closest).norm(), q.distance, 1e-15);
    EXPECT_MATRIX_NEAR(q.closest, b0 + q.t * (b1 - b0), 1e-15);
  }
}

// The envelope-theorem gradients match central differences of the distance in the 12 (or 9)
// end coordinates, where the distance is positive and the closest pair unique.
TEST(SegmentDistance, GradientMatchesFiniteDifferences) {
  vpc::test::Random rng;
  int checked = 0;
  for (int trial = 0; trial < vpc::test::test_trials(2000); ++trial) {
    Eigen::VectorXd x = rng.vector(12, -1, 1);
    if (trial % 5 == 1) {  // nearly parallel, still well separated
      x.segment<3>(9) = x.segment<3>(6) +
                        tilted((x.segment<3>(3) - x.segment<3>(0)).normalized(), 1e-3, rng) * 0.7;
    }
    // As a 2-vector: GCC 12 warns (-Warray-bounds, a false positive) on size-1 dynamic vectors.
    const auto f = [](const Eigen::VectorXd& v) {
      Eigen::VectorXd out = Eigen::VectorXd::Zero(2);
      out(0) = vpc::segment_segment_distance<double>(v.segment<3>(0), v.segment<3>(3),
                                                     v.segment<3>(6), v.segment<3>(9))
                   .distance;
      return out;
    };
    const Seg r = seg_dist(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9));
    if (r.distance < 1e-2) continue;
    Eigen::Matrix<double, 1, 12> J;
    ASSERT_TRUE(vpc::segment_distance_gradient(r, &J));
    // Nearly parallel links move their closest points by ~step / angle^2: a smaller step keeps
    // the stencil inside one smooth piece (at the price of more rounding).
    const bool nearly_parallel = trial % 5 == 1;
    const Eigen::MatrixXd J_num =
        vpc::test::numerical_jacobian(f, x, nearly_parallel ? 1e-9 : 1e-7);
    EXPECT_MATRIX_NEAR(J, J_num.row(0), nearly_parallel ? 3e-6 : 1e-6) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, vpc::test::test_trials(2000) / 2);
  for (int trial = 0; trial < vpc::test::test_trials(500); ++trial) {
    const Eigen::VectorXd x = rng.vector(9, -1, 1);
    const auto f = [](const Eigen::VectorXd& v) {
      return vpc::point_segment_distance<double>(v.segment<3>(0), v.segment<3>(3), v.segment<3>(6))
          .distance;
    };
    const auto r =
        vpc::point_segment_distance<double>(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6));
    if (r.distance < 1e-2) continue;
    Eigen::Matrix<double, 1, 9> J;
    ASSERT_TRUE(vpc::point_segment_distance_gradient<double>(x.segment<3>(0), r, &J));
    // As a 2-vector: GCC 12 warns (-Warray-bounds, a false positive) on size-1 dynamic vectors.
    const Eigen::MatrixXd J_num = vpc::test::numerical_jacobian(
        [&f](const Eigen::VectorXd& v) { return Eigen::VectorXd(Eigen::Vector2d(f(v), 0.0)); }, x,
        1e-7);
    EXPECT_MATRIX_NEAR(J, J_num.row(0), 1e-6) << "trial " << trial;
  }
}

// Exact derivatives by automatic differentiation agree with the envelope-theorem gradient.
TEST(SegmentDistance, GradientMatchesAutoDiff) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 12, 1>>;
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(500); ++trial) {
    const Eigen::VectorXd x = rng.vector(12, -1, 1);
    vpc::Vector3<AD> p[4];
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) p[i](k) = AD(x(3 * i + k), 12, 3 * i + k);
    }
    const vpc::SegmentDistance<AD> r_ad = vpc::segment_segment_distance(p[0], p[1], p[2], p[3]);
    const Seg r = seg_dist(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9));
    if (r.distance < 1e-3) continue;
    Eigen::Matrix<double, 1, 12> J;
    vpc::segment_distance_gradient(r, &J);
    EXPECT_NEAR(r_ad.distance.value(), r.distance, 1e-15);
    EXPECT_MATRIX_NEAR(J, r_ad.distance.derivatives().transpose(), 1e-10) << "trial " << trial;
  }
}

// At distance 0 the gradient is undefined: false and a zero row, never NaN.
TEST(SegmentDistance, GradientAtZeroDistanceIsFlaggedAndZero) {
  const Seg r = seg_dist(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0));
  Eigen::Matrix<double, 1, 12> J = Eigen::Matrix<double, 1, 12>::Constant(7.0);
  EXPECT_FALSE(vpc::segment_distance_gradient(r, &J));
  EXPECT_TRUE(J.isZero(0.0));
  Vec3 n(1, 2, 3);
  EXPECT_FALSE(vpc::distance_normal(Vec3(1, 1, 1), Vec3(1, 1, 1), &n));
  EXPECT_TRUE(n.isZero(0.0));
  EXPECT_TRUE(vpc::distance_normal(Vec3(0, 0, 3), Vec3(0, 0, 1), &n));
  EXPECT_MATRIX_NEAR(n, Vec3(0, 0, 1), 0.0);
}

// The float instantiation agrees with double to float precision.
TEST(SegmentDistance, FloatAgreesWithDouble) {
  vpc::test::Random rng;
  for (int trial = 0; trial < vpc::test::test_trials(5000); ++trial) {
    Vec3 a0 = rng.vec3(-1, 1), a1 = rng.vec3(-1, 1), b0 = rng.vec3(-1, 1), b1 = rng.vec3(-1, 1);
    if (trial % 4 == 1) b1 = b0 + (a1 - a0) * 0.5;
    if (trial % 4 == 2) b1 = b0;
    // Round the inputs to float first so that both compute the same problem.
    const Eigen::Vector3f fa0 = a0.cast<float>(), fa1 = a1.cast<float>(), fb0 = b0.cast<float>(),
                          fb1 = b1.cast<float>();
    const auto rf = vpc::segment_segment_distance(fa0, fa1, fb0, fb1);
    const Seg rd =
        seg_dist(fa0.cast<double>(), fa1.cast<double>(), fb0.cast<double>(), fb1.cast<double>());
    EXPECT_NEAR(static_cast<double>(rf.distance), rd.distance, 2e-6) << "trial " << trial;
    const auto pf = vpc::point_segment_distance(fa0, fb0, fb1);
    const auto pd = vpc::point_segment_distance<double>(fa0.cast<double>(), fb0.cast<double>(),
                                                        fb1.cast<double>());
    EXPECT_NEAR(static_cast<double>(pf.distance), pd.distance, 2e-6) << "trial " << trial;
  }
}

// Non-finite input gives a non-finite distance (no hang, no exception).
TEST(SegmentDistance, NonFiniteInputPropagates) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Seg r = seg_dist(Vec3(nan, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0));
  EXPECT_FALSE(std::isfinite(r.distance));
}

}  // namespace
