// Enclosing capsules (capsule_fit.hpp): every ball of the set is inside (checked with an
// independent point-segment distance), the fit is tight on shapes whose best capsule is known,
// deterministic, valid on degenerate sets, and splits an L-shaped link but not a straight one.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/capsule_fit.hpp>
#include <vpc/geometry/shape_points.hpp>

#include "support/input_validation.hpp"
#include "support/random.hpp"

namespace {

using vpc::Capsule;
using vpc::PointSet;
using vpc::Vec3;

constexpr double kFitPi = 3.14159265358979323846;

// Distance from p to the segment [a, b], written independently of segment_distance.hpp.
double fit_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Largest excess of a ball beyond the capsule (<= 0: enclosed), independent of the library.
double fit_excess(const Capsule& c, const PointSet& s) {
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    worst = std::max(worst, fit_segment_distance(s.points[i], c.a, c.b) + s.radii[i] - c.radius);
  }
  return worst;
}

// Points on the surface of the capsule (a, b, r).
PointSet capsule_surface(const Vec3& a, const Vec3& b, double r, int n, vpc::test::Random& rng) {
  const Vec3 axis = (b - a).normalized();
  const Vec3 x = axis.unitOrthogonal(), y = axis.cross(x);
  PointSet s;
  for (int k = 0; k < n; ++k) {
    if (k % 3 == 0) {  // a cap
      const Vec3 u = vpc::test::random_direction(rng);
      const bool at_b = u.dot(axis) > 0.0;
      s.add((at_b ? b : a) + r * u);
    } else {
      const double angle = rng.uniform(0, 2 * kFitPi);
      s.add(a + rng.uniform(0, 1) * (b - a) + r * (std::cos(angle) * x + std::sin(angle) * y));
    }
  }
  return s;
}

// Random clouds of points and balls of several kinds are enclosed.
TEST(CapsuleFit, EnclosesRandomCloudsAndBalls) {
  vpc::test::Random rng(41);
  const int trials = vpc::test::test_trials(24);
  for (int trial = 0; trial < trials; ++trial) {
    PointSet s;
    const int n = rng.integer(2, 120);
    const Vec3 scale(rng.uniform(0.01, 0.5), rng.uniform(0.01, 0.5), rng.uniform(0.01, 0.5));
    const Vec3 offset = rng.vec3(-1, 1);
    for (int i = 0; i < n; ++i) {
      const Vec3 p = offset + rng.vec3(-1, 1).cwiseProduct(scale);
      s.add(p, trial % 3 == 0 ? rng.uniform(0.0, 0.05) : 0.0);
    }
    const Capsule c = vpc::fit_capsule(s);
    EXPECT_LE(fit_excess(c, s), 1e-12) << "trial " << trial;
    EXPECT_LE(vpc::capsule_excess(c, s), 0.0) << "trial " << trial;
    EXPECT_TRUE(c.a.allFinite() && c.b.allFinite() && std::isfinite(c.radius));
  }
}

// A long thin box: the corners are enclosed and the radius is about half the diagonal of the
// cross-section (slightly more: a wider capsule is shorter).
TEST(CapsuleFit, LongThinBoxHasHalfDiagonalRadius) {
  PointSet s;
  for (int c = 0; c < 8; ++c) {
    s.add(Vec3((c & 1) ? 0.5 : -0.5, (c & 2) ? 0.04 : -0.04, (c & 4) ? 0.03 : -0.03));
  }
  const Capsule c = vpc::fit_capsule(s);
  const double half_diagonal = std::hypot(0.04, 0.03);
  EXPECT_LE(fit_excess(c, s), 1e-12);
  EXPECT_GE(c.radius, half_diagonal - 1e-12);
  EXPECT_LE(c.radius, 1.01 * half_diagonal);
  EXPECT_NEAR(std::abs((c.b - c.a).normalized().x()), 1.0, 1e-6);
  EXPECT_LE((c.b - c.a).norm(), 1.0);
}

// The real surface of a cylinder (1e4 samples, rims included) is inside the capsule fitted to its
// circumscribed prism's points.
TEST(CapsuleFit, CylinderSurfaceIsInside) {
  vpc::CollisionShape cyl;
  cyl.kind = vpc::ShapeKind::Cylinder;
  cyl.radius = 0.045;
  cyl.length = 0.25;
  const vpc::Pose body_T_cyl = vpc::Pose(Eigen::Translation3d(0.1, -0.2, 0.3)) *
                               Eigen::AngleAxisd(0.9, Vec3(0.3, -1.0, 0.5).normalized());
  PointSet s;
  vpc::append_shape_points(cyl, body_T_cyl, "cylinder", s);
  const Capsule c = vpc::fit_capsule(s);
  vpc::test::Random rng(43);
  PointSet surface;
  for (int k = 0; k < 10000; ++k) {
    const double angle = rng.uniform(0, 2 * kFitPi);
    const double rho = k % 4 == 0 ? cyl.radius * std::sqrt(rng.uniform(0, 1)) : cyl.radius;
    const double z = k % 4 == 0   ? (k % 8 == 0 ? 0.125 : -0.125)
                     : k % 4 == 1 ? (k % 8 == 1 ? 0.125 : -0.125)  // the rims
                                  : rng.uniform(-0.125, 0.125);
    surface.add(body_T_cyl * Vec3(rho * std::cos(angle), rho * std::sin(angle), z));
  }
  EXPECT_LE(fit_excess(c, surface), 1e-12);
  // Tight: the radius is within the prism's widening of the cylinder's.
  EXPECT_LE(c.radius, cyl.radius / std::cos(kFitPi / 32) * 1.02);
}

// Points on a capsule's own surface give back that capsule.
TEST(CapsuleFit, CapsuleSurfaceGivesTheSameCapsule) {
  vpc::test::Random rng(47);
  for (int trial = 0; trial < 3; ++trial) {
    const Vec3 a = rng.vec3(-0.5, 0.5);
    const Vec3 b = a + rng.uniform(0.2, 0.6) * vpc::test::random_direction(rng);
    const double r = rng.uniform(0.03, 0.08);
    const PointSet s = capsule_surface(a, b, r, 400, rng);
    const Capsule c = vpc::fit_capsule(s);
    const bool swapped = (c.a - a).norm() > (c.a - b).norm();
    EXPECT_LT(((swapped ? c.b : c.a) - a).norm(), 1e-3) << "trial " << trial;
    EXPECT_LT(((swapped ? c.a : c.b) - b).norm(), 1e-3) << "trial " << trial;
    EXPECT_NEAR(c.radius, r, 1e-3) << "trial " << trial;
    EXPECT_LE(fit_excess(c, s), 1e-12);
  }
}

// Balls of one radius on a line: the capsule of that radius between the first and last centres.
TEST(CapsuleFit, SpheresOnALine) {
  PointSet s;
  const Vec3 d = Vec3(1.0, -2.0, 0.5).normalized();
  for (int i = 0; i < 5; ++i) s.add(Vec3(0.1, 0.2, 0.3) + 0.1 * i * d, 0.05);
  const Capsule c = vpc::fit_capsule(s);
  EXPECT_NEAR(c.radius, 0.05, 1e-9);
  EXPECT_NEAR((c.b - c.a).norm(), 0.4, 1e-6);
  EXPECT_NEAR(vpc::capsule_volume(c), kFitPi * 0.05 * 0.05 * 0.4 + 4.0 / 3.0 * kFitPi * 1.25e-4,
              1e-8);
  EXPECT_LE(fit_excess(c, s), 1e-12);
}

// The same input gives the same capsule, to the bit.
TEST(CapsuleFit, Deterministic) {
  vpc::test::Random rng(53);
  PointSet s;
  for (int i = 0; i < 80; ++i) s.add(rng.vec3(-1, 1).cwiseProduct(Vec3(0.4, 0.1, 0.2)));
  const Capsule c1 = vpc::fit_capsule(s), c2 = vpc::fit_capsule(s);
  EXPECT_EQ(c1.a, c2.a);
  EXPECT_EQ(c1.b, c2.b);
  EXPECT_EQ(c1.radius, c2.radius);
  const std::vector<Capsule> m1 = vpc::fit_capsules(s, 3), m2 = vpc::fit_capsules(s, 3);
  ASSERT_EQ(m1.size(), m2.size());
  for (std::size_t i = 0; i < m1.size(); ++i) {
    EXPECT_EQ(m1[i].a, m2[i].a);
    EXPECT_EQ(m1[i].radius, m2[i].radius);
  }
}

// One point, equal points, collinear and coplanar points give valid enclosing capsules.
TEST(CapsuleFit, DegenerateSetsGiveValidCapsules) {
  PointSet one;
  one.add(Vec3(1, 2, 3));
  Capsule c = vpc::fit_capsule(one);
  EXPECT_EQ(c.radius, 0.0);
  EXPECT_LT((c.a - Vec3(1, 2, 3)).norm(), 1e-12);
  EXPECT_LT((c.b - Vec3(1, 2, 3)).norm(), 1e-12);
  PointSet equal;
  for (int i = 0; i < 4; ++i) equal.add(Vec3(1, 2, 3), 0.1);
  c = vpc::fit_capsule(equal);
  EXPECT_NEAR(c.radius, 0.1, 1e-12);
  EXPECT_LT((c.b - c.a).norm(), 1e-9);
  EXPECT_LE(fit_excess(c, equal), 1e-12);
  PointSet line;
  for (int i = 0; i < 6; ++i) line.add(Vec3(1, 2, 3) * 0.1 * i);
  c = vpc::fit_capsule(line);
  EXPECT_LT(c.radius, 1e-9);
  EXPECT_NEAR((c.b - c.a).norm(), Vec3(1, 2, 3).norm() * 0.5, 1e-6);
  EXPECT_LE(fit_excess(c, line), 1e-12);
  vpc::test::Random rng(59);
  PointSet plane;
  for (int i = 0; i < 40; ++i) plane.add(Vec3(rng.uniform(-1, 1), rng.uniform(-0.2, 0.2), 0.3));
  c = vpc::fit_capsule(plane);
  EXPECT_LE(fit_excess(c, plane), 1e-12);
  EXPECT_LT(c.radius, 0.25);  // lies along x: about the half-width, not the half-length
}

// Bad sets and options are refused with a message naming the element.
TEST(CapsuleFit, BadInputIsNamed) {
  using vpc::test::throws_with;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([] { vpc::fit_capsule(PointSet{}); },
                                                {"fit_capsule", "points is empty"}));
  PointSet s;
  s.add(Vec3(0, 0, 0));
  s.add(Vec3(0, std::nan(""), 0));
  EXPECT_TRUE(
      throws_with<vpc::InvalidArgument>([&] { vpc::fit_capsule(s); }, {"points[1] = (0, nan, 0)"}));
  s.points[1] = Vec3(1, 0, 0);
  s.radii[1] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::fit_capsule(s); }, {"radii[1] = inf"}));
  s.radii.pop_back();
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::fit_capsule(s); },
                                                {"radii: expected size 2, got 1"}));
  s.radii.push_back(0.0);
  vpc::CapsuleFitOptions bad;
  bad.split_gain = 1.5;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::fit_capsules(s, 2, bad); },
                                                {"options.split_gain = 1.5"}));
  EXPECT_TRUE(
      throws_with<vpc::InvalidArgument>([&] { vpc::fit_capsules(s, 0); }, {"max_capsules = 0"}));
}

// An L-shaped link (a tube along x and a housing across its end) is split, enclosing every
// point and saving at least the required 25 % per capsule added; a straight tube keeps one
// capsule.
TEST(CapsuleFit, SplitsAnLShapedLinkOnly) {
  vpc::test::Random rng(61);
  PointSet tube = capsule_surface(Vec3(0, 0, 0), Vec3(0.4, 0, 0), 0.03, 240, rng);
  PointSet l_shape = tube;
  l_shape.append(capsule_surface(Vec3(0.45, 0, -0.1), Vec3(0.45, 0, 0.1), 0.05, 240, rng));
  const double single = vpc::capsule_volume(vpc::fit_capsule(l_shape));
  const std::vector<Capsule> parts = vpc::fit_capsules(l_shape, 4);
  ASSERT_GE(parts.size(), 2u);
  double total = 0.0;
  for (const Capsule& c : parts) total += vpc::capsule_volume(c);
  EXPECT_LE(total, std::pow(0.75, static_cast<double>(parts.size() - 1)) * single);
  const std::vector<Capsule> two = vpc::fit_capsules(l_shape, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_LE(vpc::capsule_volume(two[0]) + vpc::capsule_volume(two[1]), 0.75 * single);
  for (std::size_t i = 0; i < l_shape.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (const Capsule& c : parts) {
      best = std::min(best, fit_segment_distance(l_shape.points[i], c.a, c.b) - c.radius);
    }
    EXPECT_LE(best, 1e-12) << "point " << i;
  }
  EXPECT_EQ(vpc::fit_capsules(tube, 4).size(), 1u);
  const std::vector<Capsule> one = vpc::fit_capsules(l_shape, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(vpc::capsule_volume(one[0]), single);
}

}  // namespace

namespace {

// Whether p is inside the union of the capsules (to 1e-12).
bool inside_union(const std::vector<Capsule>& parts, const Vec3& p) {
  for (const Capsule& c : parts) {
    if (fit_segment_distance(p, c.a, c.b) <= c.radius + 1e-12) return true;
  }
  return false;
}

// A shape's points are one piece: an L of two cylinders splits between the cylinders, never
// inside one, so the union encloses their whole surfaces, not only the rims the points sample;
// a single long cylinder stays one capsule however many are allowed.
TEST(CapsuleFit, SplitsBetweenShapesNeverInsideOne) {
  vpc::CollisionShape tube;
  tube.kind = vpc::ShapeKind::Cylinder;
  tube.radius = 0.03;
  tube.length = 0.6;
  vpc::CollisionShape housing = tube;
  housing.radius = 0.06;
  housing.length = 0.2;
  const vpc::Pose along_x(Eigen::Translation3d(0.3, 0, 0) *
                          Eigen::AngleAxisd(0.5 * kFitPi, Vec3::UnitY()));
  const vpc::Pose across(Eigen::Translation3d(0.66, 0, 0));
  PointSet l_shape;
  vpc::append_shape_points(tube, along_x, "tube", l_shape);
  vpc::append_shape_points(housing, across, "housing", l_shape);
  const std::vector<Capsule> parts = vpc::fit_capsules(l_shape, 4);
  ASSERT_EQ(parts.size(), 2u);
  vpc::test::Random rng(7);
  for (const auto& [shape, pose] : {std::pair{tube, along_x}, std::pair{housing, across}}) {
    for (int k = 0; k < 10000; ++k) {
      const double a = rng.uniform(0, 2 * kFitPi), z = rng.uniform(-0.5, 0.5) * shape.length;
      const Vec3 p = pose * Vec3(shape.radius * std::cos(a), shape.radius * std::sin(a), z);
      ASSERT_TRUE(inside_union(parts, p)) << p.transpose();
    }
  }
  PointSet straight;
  vpc::append_shape_points(tube, along_x, "tube", straight);
  EXPECT_EQ(vpc::fit_capsules(straight, 4).size(), 1u);
}

}  // namespace
