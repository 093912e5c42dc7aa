// FclLinkShapes (fcl_shapes.hpp): the FCL geometry of a link's shapes, of a hull and of an
// obstacle, with bounding spheres that contain the shapes, and bad shapes refused by name.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/fcl_shapes.hpp>

#include "support/input_validation.hpp"
#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

using vpc::CollisionShape;
using vpc::FclLinkShapes;
using vpc::FclShapeKind;
using vpc::LinkCollision;
using vpc::Pose;
using vpc::ShapeKind;
using vpc::Vec3;

// A link with one shape of each kind at various poses.
LinkCollision shapes_link() {
  LinkCollision link;
  link.link = "upper_arm";
  link.body = 1;
  link.body_T_link =
      Pose(Eigen::Translation3d(0.0, 0.1, 0.2)) * Eigen::AngleAxisd(0.3, Vec3(0, 1, 0));
  CollisionShape box;
  box.kind = ShapeKind::Box;
  box.half_extents = Vec3(0.05, 0.1, 0.2);
  box.link_T_shape = Pose(Eigen::Translation3d(0.3, 0, 0)) * Eigen::AngleAxisd(1.0, Vec3(1, 0, 0));
  CollisionShape cyl;
  cyl.kind = ShapeKind::Cylinder;
  cyl.radius = 0.04;
  cyl.length = 0.3;
  cyl.link_T_shape = Pose(Eigen::Translation3d(0, 0.2, 0)) * Eigen::AngleAxisd(0.7, Vec3(0, 0, 1));
  CollisionShape sphere;
  sphere.kind = ShapeKind::Sphere;
  sphere.radius = 0.06;
  sphere.link_T_shape = Pose(Eigen::Translation3d(-0.2, 0, 0.1));
  CollisionShape mesh;
  mesh.kind = ShapeKind::Mesh;
  mesh.mesh = vpc::test::shared_mesh(vpc::test::icosphere_mesh(0.1, 1, Vec3(0.05, 0, 0)));
  mesh.link_T_shape = Pose(Eigen::Translation3d(0, 0, -0.3));
  link.shapes = {box, cyl, sphere, mesh};
  return link;
}

// Points of each shape's surface (body frame) lie in its sphere and in the link's sphere.
TEST(FclShapes, BoundingSpheresContainTheShapes) {
  const LinkCollision link = shapes_link();
  const FclLinkShapes shapes = FclLinkShapes::from_collision(link);
  ASSERT_EQ(shapes.shapes().size(), 4u);
  EXPECT_EQ(shapes.name(), "upper_arm");
  EXPECT_EQ(shapes.body(), 1);
  EXPECT_FALSE(shapes.has_hull());
  const FclShapeKind kinds[] = {FclShapeKind::Box, FclShapeKind::Cylinder, FclShapeKind::Sphere,
                                FclShapeKind::Mesh};
  // The enumeration of shape_points.hpp covers each shape (corners, prism, ball, vertices).
  for (std::size_t i = 0; i < 4; ++i) {
    const vpc::FclShape& s = shapes.shapes()[i];
    EXPECT_EQ(s.kind, kinds[i]);
    vpc::PointSet points;
    vpc::append_shape_points(link.shapes[i], link.body_T_link * link.shapes[i].link_T_shape, "s",
                             points);
    const double widen = s.kind == FclShapeKind::Cylinder
                             ? 0.04 * (1 / std::cos(3.14159265358979323846 / 32) - 1)
                             : 0.0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double far = (points.points[k] - s.center).norm() + points.radii[k];
      EXPECT_LE(far, s.radius + widen + 1e-12) << "shape " << i;
      EXPECT_LE((points.points[k] - shapes.bounding_center()).norm() + points.radii[k],
                shapes.bounding_radius() + widen + 1e-12);
    }
    EXPECT_FALSE(s.probes.empty());
  }
  EXPECT_NE(shapes.shapes()[0].polytope, nullptr);
  EXPECT_NE(shapes.shapes()[1].polytope, nullptr);
  EXPECT_EQ(shapes.shapes()[3].probes.size(), 1u);  // one component
  EXPECT_LT((shapes.shapes()[3].body_T_shape.translation() -
             (link.body_T_link * link.shapes[3].link_T_shape).translation())
                .norm(),
            1e-15);
}

// A hull from the link's polyhedral points, and each kind of obstacle.
TEST(FclShapes, HullAndObstacles) {
  const LinkCollision link = shapes_link();
  const vpc::ConvexHull hull = vpc::convex_hull(vpc::polyhedral_points(vpc::link_points(link)));
  const FclLinkShapes h = FclLinkShapes::from_hull(hull, 1, "upper_arm hull");
  ASSERT_EQ(h.shapes().size(), 1u);
  EXPECT_TRUE(h.has_hull());
  EXPECT_EQ(h.shapes()[0].kind, FclShapeKind::Hull);
  for (const Vec3& v : hull.vertices) {
    EXPECT_LE((v - h.bounding_center()).norm(), h.bounding_radius() + 1e-12);
  }
  const Pose pose(Eigen::Translation3d(1, 2, 3));
  const vpc::Obstacle obstacles[] = {vpc::Obstacle::sphere(Vec3(1, 2, 3), 0.0, "point"),
                                     vpc::Obstacle::box(pose, Vec3(0.1, 0.2, 0.3), "box"),
                                     vpc::Obstacle::cylinder(pose, 0.1, 0.4, "cylinder"),
                                     vpc::Obstacle::capsule(pose, 0.1, 0.4, "capsule")};
  const FclShapeKind kinds[] = {FclShapeKind::Sphere, FclShapeKind::Box, FclShapeKind::Cylinder,
                                FclShapeKind::Capsule};
  for (int k = 0; k < 4; ++k) {
    const FclLinkShapes o = FclLinkShapes::from_obstacle(obstacles[k]);
    ASSERT_EQ(o.shapes().size(), 1u);
    EXPECT_EQ(o.shapes()[0].kind, kinds[k]);
    EXPECT_NE(o.shapes()[0].geometry, nullptr);
    EXPECT_EQ(o.name(), obstacles[k].name);
  }
  EXPECT_DOUBLE_EQ(FclLinkShapes::from_obstacle(obstacles[3]).bounding_radius(), 0.3);
}

// Bad shapes are refused naming the link, the shape and what is wrong.
TEST(FclShapes, BadShapesAreNamed) {
  using vpc::test::throws_with;
  LinkCollision link = shapes_link();
  vpc::TriangleMesh open = vpc::test::box_mesh(Vec3(1, 1, 1));
  open.triangles.pop_back();
  link.shapes[3].mesh = vpc::test::shared_mesh(open);
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>(
      [&] { FclLinkShapes::from_collision(link); },
      {"link 'upper_arm': shapes[3] (mesh)", "not closed", "expected 2"}));
  link.shapes[3].mesh = nullptr;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { FclLinkShapes::from_collision(link); },
                                                {"shapes[3] (mesh): mesh is null"}));
  link.shapes.clear();
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { FclLinkShapes::from_collision(link); },
                                                {"link 'upper_arm' has no shape"}));
  vpc::ConvexHull tiny;
  tiny.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  tiny.triangles = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { FclLinkShapes::from_hull(tiny, 0, "h"); },
                                                {"hull 'h' has 3 vertices"}));
  vpc::FclShapesOptions bad;
  bad.distance_tolerance = -1;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>(
      [&] { FclLinkShapes::from_obstacle(vpc::Obstacle::sphere(Vec3::Zero(), 0.1), bad); },
      {"options.distance_tolerance = -1"}));
  vpc::Obstacle o = vpc::Obstacle::sphere(Vec3::Zero(), 0.1, "ball");
  o.radius = -0.5;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { FclLinkShapes::from_obstacle(o); },
                                                {"obstacle 'ball'", "radius = -0.5"}));
}

}  // namespace
