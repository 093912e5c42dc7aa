// Distances between posed FclLinkShapes (fcl_shape_distance.hpp): analytic primitive distances,
// meshes of known shapes, containment as contact, hulls equal to the primitives they are the hull
// of, signed hull penetrations, the gradient against finite differences, and the broad phase's
// minimum equal to brute force.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/fcl_shape_distance.hpp>

#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

using vpc::CollisionShape;
using vpc::FclLinkShapes;
using vpc::FclShapeDistance;
using vpc::LinkCollision;
using vpc::Pose;
using vpc::ShapeKind;
using vpc::Vec3;

constexpr double kDistPi = 3.14159265358979323846;

LinkCollision one_shape_link(const std::string& name, const CollisionShape& s) {
  LinkCollision link;
  link.link = name;
  link.shapes = {s};
  return link;
}

FclLinkShapes dist_box(const Vec3& half) {
  CollisionShape s;
  s.kind = ShapeKind::Box;
  s.half_extents = half;
  return FclLinkShapes::from_collision(one_shape_link("box", s));
}

FclLinkShapes dist_sphere(double r) {
  CollisionShape s;
  s.kind = ShapeKind::Sphere;
  s.radius = r;
  return FclLinkShapes::from_collision(one_shape_link("sphere", s));
}

FclLinkShapes dist_cylinder(double r, double length) {
  CollisionShape s;
  s.kind = ShapeKind::Cylinder;
  s.radius = r;
  s.length = length;
  return FclLinkShapes::from_collision(one_shape_link("cylinder", s));
}

FclLinkShapes dist_mesh(vpc::TriangleMesh m, const std::string& name = "mesh") {
  CollisionShape s;
  s.kind = ShapeKind::Mesh;
  s.mesh = vpc::test::shared_mesh(std::move(m));
  return FclLinkShapes::from_collision(one_shape_link(name, s));
}

FclLinkShapes dist_box_hull(const Vec3& half) {
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c) {
    corners.push_back(
        Vec3((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1).cwiseProduct(half));
  }
  return FclLinkShapes::from_hull(vpc::convex_hull(corners), 0, "box hull");
}

Pose dist_pose(vpc::test::Random& rng, double spread) {
  Pose p = Pose::Identity();
  p.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(rng.vector(4, -1, 1))).normalized().toRotationMatrix();
  p.translation() = rng.vec3(-spread, spread);
  return p;
}

// The witnesses of a separated result are |d| apart and along the normal.
::testing::AssertionResult witnesses_consistent(const FclShapeDistance& r, double tol) {
  const double gap = (r.point_a - r.point_b).norm();
  if (std::abs(gap - std::abs(r.distance)) > tol) {
    return ::testing::AssertionFailure()
           << "|point_a - point_b| = " << gap << ", distance " << r.distance;
  }
  if ((r.point_b - r.point_a + r.distance * r.normal).norm() > tol) {
    return ::testing::AssertionFailure() << "point_b - point_a != -distance normal";
  }
  return ::testing::AssertionSuccess();
}

// Sphere-sphere, box-box apart along an axis, cylinder-sphere (beyond a cap and beside the side).
TEST(FclShapeDistance, AnalyticPrimitiveDistances) {
  vpc::test::Random rng(101);
  const FclLinkShapes s1 = dist_sphere(0.1), s2 = dist_sphere(0.25);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose a = dist_pose(rng, 1.0), b = dist_pose(rng, 1.0);
    const double ref = (a.translation() - b.translation()).norm() - 0.35;
    const FclShapeDistance r = vpc::fcl_link_distance(s1, a, s2, b);
    if (ref > 0) {
      EXPECT_NEAR(r.distance, ref, 1e-12);
      EXPECT_TRUE(witnesses_consistent(r, 1e-9));
      EXPECT_NEAR((r.point_a - a.translation()).norm(), 0.1, 1e-9);
    } else {
      EXPECT_EQ(r.distance, 0.0);
      EXPECT_TRUE(r.in_contact);
    }
  }
  const FclLinkShapes b1 = dist_box(Vec3(0.1, 0.2, 0.3)), b2 = dist_box(Vec3(0.2, 0.1, 0.1));
  const Pose frame = dist_pose(rng, 1.0);
  const Pose shifted = frame * Pose(Eigen::Translation3d(0.05, 0.42, -0.1));
  FclShapeDistance r = vpc::fcl_link_distance(b1, frame, b2, shifted);
  EXPECT_NEAR(r.distance, 0.42 - 0.2 - 0.1, 1e-9);
  EXPECT_TRUE(witnesses_consistent(r, 1e-9));
  EXPECT_LT((r.normal - frame.linear() * Vec3(0, -1, 0)).norm(), 1e-6);
  const FclLinkShapes cyl = dist_cylinder(0.05, 0.4);
  r = vpc::fcl_link_distance(cyl, frame, s1, frame * Pose(Eigen::Translation3d(0.01, 0.0, 0.5)));
  EXPECT_NEAR(r.distance, 0.5 - 0.2 - 0.1, 1e-9);  // beyond the cap
  r = vpc::fcl_link_distance(cyl, frame, s1, frame * Pose(Eigen::Translation3d(0.3, 0.4, 0.1)));
  EXPECT_NEAR(r.distance, 0.5 - 0.05 - 0.1, 1e-9);  // beside the side
  EXPECT_TRUE(witnesses_consistent(r, 1e-9));
}

// Meshes of known shapes: cube to cube along an axis; an icosphere with a vertex towards a cube's
// face and towards a sphere; in a random common frame.
TEST(FclShapeDistance, MeshesOfKnownShapes) {
  vpc::test::Random rng(103);
  const Pose frame = dist_pose(rng, 1.0);
  const FclLinkShapes cube = dist_mesh(vpc::test::box_mesh(Vec3(0.1, 0.1, 0.1)), "cube");
  const FclLinkShapes big = dist_mesh(vpc::test::box_mesh(Vec3(0.5, 0.5, 0.5)), "big cube");
  FclShapeDistance r = vpc::fcl_link_distance(cube, frame, cube,
                                              frame * Pose(Eigen::Translation3d(0.5, 0.02, 0.03)));
  EXPECT_NEAR(r.distance, 0.3, 1e-12);
  EXPECT_TRUE(witnesses_consistent(r, 1e-12));
  EXPECT_FALSE(r.in_contact);
  // The icosphere rotated so that vertex 0 points along +x: its support point along x.
  vpc::TriangleMesh ico = vpc::test::icosphere_mesh(0.2, 2);
  const Eigen::Quaterniond turn =
      Eigen::Quaterniond::FromTwoVectors(ico.vertices[0], Vec3::UnitX());
  for (Vec3& v : ico.vertices) v = turn * v;
  const FclLinkShapes ball = dist_mesh(ico, "icosphere");
  r = vpc::fcl_link_distance(ball, frame, big,
                             frame * Pose(Eigen::Translation3d(0.2 + 0.5 + 0.07, 0, 0)));
  EXPECT_NEAR(r.distance, 0.07, 1e-12);
  EXPECT_LT((r.point_a - frame * Vec3(0.2, 0, 0)).norm(), 1e-9);
  const FclLinkShapes sphere = dist_sphere(0.05);
  r = vpc::fcl_link_distance(ball, frame, sphere, frame * Pose(Eigen::Translation3d(0.4, 0, 0)));
  EXPECT_NEAR(r.distance, 0.4 - 0.2 - 0.05, 1e-9);
  // And with the arguments swapped (FCL has no shape-mesh distance: the wrapper swaps back).
  const FclShapeDistance s =
      vpc::fcl_link_distance(sphere, frame * Pose(Eigen::Translation3d(0.4, 0, 0)), ball, frame);
  EXPECT_NEAR(s.distance, r.distance, 1e-12);
  EXPECT_LT((s.point_a - r.point_b).norm(), 1e-9);
  EXPECT_LT((s.normal + r.normal).norm(), 1e-9);
}

// A shape wholly inside a closed mesh is in contact although FCL's surfaces are apart: a small
// cube or an icosphere inside a big cube mesh, a sphere inside an icosphere mesh; a mesh inside
// a primitive box is contact through FCL itself.
TEST(FclShapeDistance, ContainmentIsContact) {
  const FclLinkShapes big = dist_mesh(vpc::test::box_mesh(Vec3(0.5, 0.5, 0.5)), "big");
  const FclLinkShapes small = dist_mesh(vpc::test::box_mesh(Vec3(0.1, 0.1, 0.1)), "small");
  const FclLinkShapes ico = dist_mesh(vpc::test::icosphere_mesh(0.2, 1), "ico");
  const FclLinkShapes sphere = dist_sphere(0.05);
  const FclLinkShapes box = dist_box(Vec3(0.5, 0.5, 0.5));
  const Pose off_centre(Eigen::Translation3d(0.2, -0.1, 0.15)),
      near_centre(Eigen::Translation3d(0.05, -0.03, 0.02));
  const struct {
    const FclLinkShapes* outer;
    const FclLinkShapes* inner;
    Pose inner_pose;
  } cases[] = {{&big, &small, off_centre},
               {&big, &ico, off_centre},
               {&ico, &sphere, near_centre},
               {&box, &small, off_centre}};
  for (const auto& c : cases) {
    for (const bool swap : {false, true}) {
      const FclShapeDistance r =
          swap ? vpc::fcl_link_distance(*c.inner, c.inner_pose, *c.outer, Pose::Identity())
               : vpc::fcl_link_distance(*c.outer, Pose::Identity(), *c.inner, c.inner_pose);
      EXPECT_EQ(r.distance, 0.0) << c.outer->name() << " / " << c.inner->name();
      EXPECT_TRUE(r.in_contact);
      EXPECT_FALSE(r.normal_defined);
    }
  }
  // Moved out: the distance between the surfaces again.
  const FclShapeDistance out =
      vpc::fcl_link_distance(big, Pose::Identity(), small, Pose(Eigen::Translation3d(0.8, 0, 0)));
  EXPECT_NEAR(out.distance, 0.2, 1e-12);
  EXPECT_FALSE(out.in_contact);
}

// The hull of a box's corners measures as the box: against spheres, boxes, cylinders and capsules
// as obstacles, at random poses.
TEST(FclShapeDistance, HullOfABoxIsTheBox) {
  vpc::test::Random rng(107);
  const Vec3 half(0.1, 0.05, 0.2);
  const FclLinkShapes hull = dist_box_hull(half), box = dist_box(half);
  const vpc::Obstacle obstacles[] = {vpc::Obstacle::sphere(Vec3::Zero(), 0.05),
                                     vpc::Obstacle::box(Pose::Identity(), Vec3(0.1, 0.1, 0.1)),
                                     vpc::Obstacle::cylinder(Pose::Identity(), 0.05, 0.3),
                                     vpc::Obstacle::capsule(Pose::Identity(), 0.04, 0.3)};
  int measured = 0;
  for (const vpc::Obstacle& o : obstacles) {
    const FclLinkShapes obstacle = FclLinkShapes::from_obstacle(o);
    for (int trial = 0; trial < 10; ++trial) {
      const Pose a = dist_pose(rng, 0.1), b = dist_pose(rng, 0.8);
      const FclShapeDistance rh = vpc::fcl_link_distance(hull, a, obstacle, b);
      const FclShapeDistance rb = vpc::fcl_link_distance(box, a, obstacle, b);
      if (rb.in_contact) continue;
      ++measured;
      EXPECT_NEAR(rh.distance, rb.distance, 1e-9) << o.name;
      EXPECT_TRUE(witnesses_consistent(rh, 1e-8)) << o.name;
    }
  }
  EXPECT_GT(measured, 20);
}

// Overlapping hulls have a negative distance, the penetration depth: two boxes by 0.03 along y;
// a box and a sphere, capsule or cylinder obstacle by known depths.
TEST(FclShapeDistance, OverlappingHullsAreNegative) {
  const FclLinkShapes a = dist_box_hull(Vec3(0.2, 0.2, 0.2)),
                      b = dist_box_hull(Vec3(0.1, 0.1, 0.1));
  FclShapeDistance r =
      vpc::fcl_link_distance(a, Pose::Identity(), b, Pose(Eigen::Translation3d(0.01, 0.27, -0.02)));
  EXPECT_NEAR(r.distance, -0.03, 1e-12);
  EXPECT_TRUE(r.in_contact);
  EXPECT_TRUE(r.normal_defined);
  EXPECT_LT((r.normal - Vec3(0, -1, 0)).norm(), 1e-12);
  EXPECT_TRUE(witnesses_consistent(r, 1e-12));
  // Sphere of radius 0.05 at 0.18 along x: 0.02 + 0.05 deep.
  const FclLinkShapes ball =
      FclLinkShapes::from_obstacle(vpc::Obstacle::sphere(Vec3::Zero(), 0.05));
  r = vpc::fcl_link_distance(a, Pose::Identity(), ball, Pose(Eigen::Translation3d(0.18, 0.0, 0.0)));
  EXPECT_NEAR(r.distance, -0.07, 1e-12);
  EXPECT_LT((r.point_b - Vec3(0.13, 0, 0)).norm(), 1e-12);  // the sphere's deepest point
  // Swapped arguments: the same distance, the normal flipped.
  const FclShapeDistance s =
      vpc::fcl_link_distance(ball, Pose(Eigen::Translation3d(0.18, 0.0, 0.0)), a, Pose::Identity());
  EXPECT_NEAR(s.distance, -0.07, 1e-12);
  EXPECT_LT((s.normal + r.normal).norm(), 1e-12);
  // Capsule along y through x = 0.19: 0.01 + 0.04 deep (an obstacle is posed by pose_at(t)).
  const vpc::Obstacle capsule = vpc::Obstacle::capsule(
      Pose(Eigen::Translation3d(0.19, 0, 0)) * Eigen::AngleAxisd(kDistPi / 2, Vec3::UnitX()), 0.04,
      0.6);
  r = vpc::fcl_link_distance(a, Pose::Identity(), FclLinkShapes::from_obstacle(capsule),
                             capsule.pose_at(0.0));
  EXPECT_NEAR(r.distance, -0.05, 1e-12);
  // Cylinder (axis z) of radius 0.05 centred at x = 0.22: its prism's vertex at 0.22 - 0.05 /
  // cos(pi / 32) is the deepest point.
  const vpc::Obstacle cylinder =
      vpc::Obstacle::cylinder(Pose(Eigen::Translation3d(0.22, 0, 0)), 0.05, 0.1);
  r = vpc::fcl_link_distance(a, Pose::Identity(), FclLinkShapes::from_obstacle(cylinder),
                             cylinder.pose_at(0.0));
  EXPECT_NEAR(r.distance, -(0.2 - (0.22 - 0.05 / std::cos(kDistPi / 32))), 1e-12);
}

// d(distance) = normal . (v_a + w_a x (point_a - o_a)) - normal . v_b, by central differences:
// separated hulls (GJK's witnesses) and overlapping ones (the separating-axis test's).
TEST(FclShapeDistance, GradientMatchesFiniteDifferences) {
  vpc::test::Random rng(109);
  std::vector<Vec3> cloud_a, cloud_b;
  for (int i = 0; i < 20; ++i)
    cloud_a.push_back(rng.vec3(-1, 1).cwiseProduct(Vec3(0.2, 0.1, 0.05)));
  for (int i = 0; i < 20; ++i) cloud_b.push_back(rng.vec3(-1, 1).cwiseProduct(Vec3(0.1, 0.1, 0.1)));
  const FclLinkShapes a = FclLinkShapes::from_hull(vpc::convex_hull(cloud_a), 0, "a");
  const FclLinkShapes b = FclLinkShapes::from_hull(vpc::convex_hull(cloud_b), 0, "b");
  int separated = 0, overlapping = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Pose wa = dist_pose(rng, 0.05), wb = dist_pose(rng, trial % 2 == 0 ? 0.15 : 0.4);
    const FclShapeDistance r = vpc::fcl_link_distance(a, wa, b, wb);
    if (std::abs(r.distance) < 1e-3) continue;
    const auto d_at = [&](const Pose& pa, const Pose& pb) {
      return vpc::fcl_link_distance(a, pa, b, pb).distance;
    };
    const double h = 1e-6;
    Eigen::Matrix<double, 9, 1> fd, an;
    double kink = 0.0;
    for (int k = 0; k < 3; ++k) {
      Pose ap = wa, am = wa, bp = wb, bm = wb, rp = wa, rm = wa;
      ap.translation() += h * Vec3::Unit(k);
      am.translation() -= h * Vec3::Unit(k);
      bp.translation() += h * Vec3::Unit(k);
      bm.translation() -= h * Vec3::Unit(k);
      rp.linear() = Eigen::AngleAxisd(h, Vec3::Unit(k)).toRotationMatrix() * wa.linear();
      rm.linear() = Eigen::AngleAxisd(-h, Vec3::Unit(k)).toRotationMatrix() * wa.linear();
      const double dp = d_at(ap, wb), dm = d_at(am, wb);
      kink = std::max(kink, std::abs(dp + dm - 2 * r.distance));
      fd(k) = (dp - dm) / (2 * h);
      fd(3 + k) = (d_at(wa, bp) - d_at(wa, bm)) / (2 * h);
      fd(6 + k) = (d_at(rp, wb) - d_at(rm, wb)) / (2 * h);
      an(k) = r.normal(k);
      an(3 + k) = -r.normal(k);
      an(6 + k) = r.normal.dot(Vec3::Unit(k).cross(r.point_a - wa.translation()));
    }
    if (r.distance < 0 && kink > 1e-12) continue;  // two axes within the step
    (r.distance > 0 ? separated : overlapping)++;
    EXPECT_LT((fd - an).cwiseAbs().maxCoeff(), 1e-4)
        << "trial " << trial << " d " << r.distance << "\nfd " << fd.transpose() << "\nan "
        << an.transpose();
  }
  EXPECT_GE(separated, 10);
  EXPECT_GE(overlapping, 5);
}

// The broad phase's minimum over all pairs of a scene equals the brute-force minimum, measuring
// fewer pairs; and a distance above the upper bound is not measured.
TEST(FclShapeDistance, MinimumOverPairsIsExact) {
  vpc::test::Random rng(113);
  std::vector<FclLinkShapes> links;
  for (int k = 0; k < 4; ++k) {
    links.push_back(dist_mesh(vpc::test::box_mesh(rng.vec3(0.02, 0.1)), "box mesh"));
    links.push_back(dist_mesh(vpc::test::icosphere_mesh(rng.uniform(0.03, 0.1), 1), "ico"));
    links.push_back(dist_cylinder(rng.uniform(0.02, 0.05), rng.uniform(0.1, 0.3)));
  }
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Pose> poses;
    for (std::size_t k = 0; k < links.size(); ++k) poses.push_back(dist_pose(rng, 1.5));
    std::vector<vpc::FclLinkPair> pairs;
    double brute = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < links.size(); ++i) {
      for (std::size_t j = i + 1; j < links.size(); ++j) {
        pairs.push_back({&links[i], poses[i], &links[j], poses[j]});
        brute = std::min(brute,
                         vpc::fcl_link_distance(links[i], poses[i], links[j], poses[j]).distance);
      }
    }
    const vpc::FclMinimumDistance m = vpc::fcl_minimum_distance(pairs);
    EXPECT_EQ(m.closest.distance, brute) << "trial " << trial;
    ASSERT_GE(m.pair, 0);
    const vpc::FclLinkPair& p = pairs[static_cast<std::size_t>(m.pair)];
    EXPECT_EQ(vpc::fcl_link_distance(*p.a, p.world_T_a, *p.b, p.world_T_b).distance, brute);
    EXPECT_LT(m.pairs_measured, static_cast<vpc::Index>(pairs.size()));
    EXPECT_LE(m.pairs_measured, m.pairs_bounded + 12);  // the cylinder pairs need no bound
    EXPECT_LE(vpc::fcl_convex_lower_bound(*p.a, p.world_T_a, *p.b, p.world_T_b), brute);
    // Bounded above by the true minimum: nothing is measured below it.
    const FclShapeDistance none =
        vpc::fcl_link_distance(*p.a, p.world_T_a, *p.b, p.world_T_b, {}, brute);
    EXPECT_EQ(none.distance, std::numeric_limits<double>::infinity());
    EXPECT_EQ(none.shape_a, -1);
  }
  EXPECT_THROW(vpc::fcl_minimum_distance({vpc::FclLinkPair{}}), vpc::InvalidArgument);
}

}  // namespace
