// The enumeration of a link's collision shapes as balls in its body frame (shape_points.hpp): each
// kind gives the points that make enclosure exact, in the right frame, and bad shapes are refused
// by name.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/convex_hull.hpp>
#include <vpc/geometry/shape_points.hpp>

#include "support/input_validation.hpp"
#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

using vpc::CollisionShape;
using vpc::LinkCollision;
using vpc::PointSet;
using vpc::Pose;
using vpc::ShapeKind;
using vpc::Vec3;

constexpr double kShapePi = 3.14159265358979323846;

CollisionShape points_box(const Vec3& half) {
  CollisionShape s;
  s.kind = ShapeKind::Box;
  s.half_extents = half;
  return s;
}

// Largest signed distance of p outside a hull (> 0 outside), over its triangle planes.
double points_outside(const vpc::ConvexHull& h, const Vec3& p) {
  double worst = -INFINITY;
  for (const auto& t : h.triangles) {
    const Vec3& a = h.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n = (h.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(h.vertices[static_cast<std::size_t>(t[2])] - a);
    if (n.norm() < 1e-14) continue;
    worst = std::max(worst, n.normalized().dot(p - a));
  }
  return worst;
}

// Box corners, sphere centre with its radius, mesh vertices, all through body_T_link *
// link_T_shape.
TEST(ShapePoints, EachKindInTheBodyFrame) {
  LinkCollision link;
  link.link = "forearm";
  link.body = 2;
  link.body_T_link = Pose(Eigen::Translation3d(0.1, 0.2, 0.3)) *
                     Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized());
  CollisionShape box = points_box(Vec3(0.1, 0.2, 0.3));
  box.link_T_shape = Pose(Eigen::Translation3d(0.0, 0.0, 0.5));
  CollisionShape sphere;
  sphere.kind = ShapeKind::Sphere;
  sphere.radius = 0.07;
  sphere.link_T_shape = Pose(Eigen::Translation3d(1.0, 0.0, 0.0));
  CollisionShape mesh;
  mesh.kind = ShapeKind::Mesh;
  mesh.mesh = vpc::test::shared_mesh(vpc::test::icosphere_mesh(0.2, 1));
  link.shapes = {box, sphere, mesh};
  const PointSet set = vpc::link_points(link);
  ASSERT_EQ(set.size(), 8u + 1u + 42u);
  ASSERT_EQ(set.radii.size(), set.size());
  const Pose body_T_box = link.body_T_link * box.link_T_shape;
  for (int c = 0; c < 8; ++c) {
    const Vec3 local = body_T_box.inverse() * set.points[static_cast<std::size_t>(c)];
    EXPECT_NEAR(local.cwiseAbs().x(), 0.1, 1e-12);
    EXPECT_NEAR(local.cwiseAbs().y(), 0.2, 1e-12);
    EXPECT_NEAR(local.cwiseAbs().z(), 0.3, 1e-12);
    EXPECT_EQ(set.radii[static_cast<std::size_t>(c)], 0.0);
  }
  EXPECT_LT((set.points[8] - link.body_T_link * Vec3(1.0, 0.0, 0.0)).norm(), 1e-12);
  EXPECT_EQ(set.radii[8], 0.07);
  for (std::size_t i = 0; i < 42; ++i) {
    EXPECT_LT((set.points[9 + i] - link.body_T_link * mesh.mesh->vertices[i]).norm(), 1e-12);
  }
}

// The cylinder's points span a prism that contains the cylinder: dense samples of its surface,
// rims included, lie inside the hull of the points; and the prism is no wider than
// r / cos(pi / N).
TEST(ShapePoints, CylinderPrismContainsTheCylinder) {
  for (const int sides : {3, 8, 32}) {
    CollisionShape c;
    c.kind = ShapeKind::Cylinder;
    c.radius = 0.05;
    c.length = 0.3;
    vpc::ShapePointOptions options;
    options.cylinder_sides = sides;
    PointSet set;
    vpc::append_shape_points(c, Pose::Identity(), "cylinder", set, options);
    ASSERT_EQ(set.size(), static_cast<std::size_t>(2 * sides));
    const vpc::ConvexHull hull = vpc::convex_hull(set.points);
    vpc::test::Random rng(31);
    for (int k = 0; k < 2000; ++k) {
      const double angle = rng.uniform(0, 2 * kShapePi);
      const bool rim = k % 2 == 0;
      const Vec3 p(c.radius * std::cos(angle), c.radius * std::sin(angle),
                   rim ? (k % 4 == 0 ? 0.15 : -0.15) : rng.uniform(-0.15, 0.15));
      EXPECT_LE(points_outside(hull, p), 1e-12) << "sides " << sides;
    }
    for (const Vec3& p : set.points) {
      EXPECT_NEAR(std::hypot(p.x(), p.y()), c.radius / std::cos(kShapePi / sides), 1e-12);
    }
  }
}

// The geodesic sphere's 80 triangles are its convex hull's faces (qhull finds the same inradius),
// so polyhedral_points() of a ball gives a polyhedron that contains the ball, and not by much.
TEST(ShapePoints, PolyhedralPointsCircumscribeEachBall) {
  const auto& g = vpc::geodesic_sphere();
  ASSERT_EQ(g.directions.size(), 42u);
  ASSERT_EQ(g.triangles.size(), 80u);
  EXPECT_GT(g.inradius, 0.93);
  EXPECT_LT(g.inradius, 0.94);
  PointSet set;
  set.add(Vec3(1.0, 2.0, 3.0), 0.25);
  set.add(Vec3(0.5, 0.5, 0.5));  // a vertex stays itself
  const std::vector<Vec3> points = vpc::polyhedral_points(set);
  ASSERT_EQ(points.size(), 43u);
  EXPECT_EQ(points.back(), Vec3(0.5, 0.5, 0.5));
  const vpc::ConvexHull hull =
      vpc::convex_hull(std::vector<Vec3>(points.begin(), points.begin() + 42));
  EXPECT_EQ(hull.vertices.size(), 42u);
  double nearest_face = INFINITY;
  for (const auto& t : hull.triangles) {
    const Vec3& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n = (hull.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(hull.vertices[static_cast<std::size_t>(t[2])] - a)
                       .normalized();
    nearest_face = std::min(nearest_face, n.dot(a - Vec3(1.0, 2.0, 3.0)));
  }
  EXPECT_GE(nearest_face, 0.25 * (1.0 - 1e-12));  // contains the ball
  EXPECT_LE(nearest_face, 0.25 * (1.0 + 1e-9));   // and touches it
}

// Bad shapes and sets are refused, naming the link, the shape and the field.
TEST(ShapePoints, BadInputIsNamed) {
  using vpc::test::throws_with;
  LinkCollision link;
  link.link = "wrist";
  CollisionShape mesh;
  mesh.kind = ShapeKind::Mesh;
  link.shapes = {points_box(Vec3(0.1, 0.1, 0.1)), mesh};
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::link_points(link); },
                                                {"link 'wrist': shapes[1] (mesh)", "null"}));
  link.shapes = {points_box(Vec3(0.1, -0.1, 0.1))};
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::link_points(link); },
                                                {"shapes[0] (box)", "half_extents.y = -0.1"}));
  vpc::TriangleMesh bad = vpc::test::box_mesh(Vec3(1, 1, 1));
  bad.triangles[3][1] = 8;
  mesh.mesh = vpc::test::shared_mesh(bad);
  link.shapes = {mesh};
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::link_points(link); },
                                                {"triangles[3][1] = 8", "[0, 8)"}));
  CollisionShape cylinder;
  cylinder.kind = ShapeKind::Cylinder;
  cylinder.radius = 0.1;
  cylinder.length = std::nan("");
  link.shapes = {cylinder};
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::link_points(link); }, {"length = nan"}));
  cylinder.length = 0.1;
  PointSet out;
  vpc::ShapePointOptions few;
  few.cylinder_sides = 2;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>(
      [&] { vpc::append_shape_points(cylinder, Pose::Identity(), "c", out, few); },
      {"cylinder_sides = 2"}));
  PointSet set;
  set.add(Vec3(0, 0, 0), -1.0);
  EXPECT_TRUE(
      throws_with<vpc::InvalidArgument>([&] { vpc::polyhedral_points(set); }, {"radii[0] = -1"}));
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::polyhedral_points(PointSet{}); },
                                                {"points is empty"}));
}

}  // namespace
