// Obstacle distances (native spheres, FCL boxes, cylinders and capsules) against exact and
// sampled references, overlaps, the normal as the distance's gradient, moving obstacles, and the
// validation of the obstacle factories. (FCL's closed forms against vpc's segment and sphere
// distances: test_fcl_distance.cpp.)
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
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
using vpc::Pose;
using vpc::Vec3;
using vpc::test::random_direction;

Pose random_pose(vpc::test::Random& rng, double spread) {
  Pose pose = Pose::Identity();
  pose.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(rng.vector(4, -1, 1)).normalized()).toRotationMatrix();
  pose.translation() = rng.vec3(-spread, spread);
  return pose;
}

// Minimum of a convex function of u in [0, 1] by ternary search (to ~1e-30 in u).
template <typename F>
double convex_min(F&& f) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) < f(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))});
}

// Exact signed distance from a point (obstacle frame) to the surface of an obstacle; > 0 outside.
double signed_point_distance(const Obstacle& o, const Vec3& p) {
  switch (o.shape) {
    case vpc::ObstacleShape::Sphere:
      return p.norm() - o.radius;
    case vpc::ObstacleShape::Box: {
      const Vec3 q = p.cwiseAbs() - o.half_extents;
      if ((q.array() > 0.0).any()) return q.cwiseMax(0.0).norm();
      return q.maxCoeff();
    }
    case vpc::ObstacleShape::Cylinder: {
      const double dr = std::hypot(p.x(), p.y()) - o.radius;
      const double dz = std::abs(p.z()) - 0.5 * o.length;
      if (dr > 0.0 || dz > 0.0) return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
      return std::max(dr, dz);
    }
    case vpc::ObstacleShape::Capsule: {
      const Vec3 c(0, 0, std::clamp(p.z(), -0.5 * o.length, 0.5 * o.length));
      return (p - c).norm() - o.radius;
    }
  }
  return 0.0;
}

// Exact distance from the segment axis to the obstacle (0 when they meet).
double reference_axis_distance(const Obstacle& o,
                               const Pose& base_T_o,
                               const Vec3& a0,
                               const Vec3& a1) {
  const Pose o_T_base = base_T_o.inverse();
  return convex_min([&](double u) {
    return std::max(0.0, signed_point_distance(o, o_T_base * (a0 + u * (a1 - a0))));
  });
}

// Boxes, cylinders and capsules through FCL against exact references (convex minimisation of the
// exact point–shape distance along the link), with closest points on the axis and the surface.
TEST(FclDistance, ObstacleDistancesMatchExactReference) {
  vpc::test::Random rng;
  const double tol[] = {0.0, 1e-9, 1e-8, 1e-9};  // by shape: FCL's GJK on cylinders is ~2e-10
  double worst[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < vpc::test::test_trials(6000); ++trial) {
    const int shape = 1 + trial % 3;
    const Pose pose = random_pose(rng, 0.3);
    Obstacle o;
    if (shape == 1)
      o = Obstacle::box(
          pose, Vec3(rng.uniform(0.05, 0.4), rng.uniform(0.05, 0.4), rng.uniform(0.05, 0.4)));
    if (shape == 2) o = Obstacle::cylinder(pose, rng.uniform(0.05, 0.3), rng.uniform(0.1, 0.8));
    if (shape == 3) o = Obstacle::capsule(pose, rng.uniform(0.05, 0.3), rng.uniform(0.0, 0.8));
    Vec3 a0 = rng.vec3(-1.5, 1.5), a1 = rng.vec3(-1.5, 1.5);
    if (trial % 7 == 0) a1 = a0;                                       // point-like link
    if (trial % 7 == 1) a1 = a0 + pose.linear().col(trial % 3) * 0.6;  // parallel to a face/axis
    const double r = trial % 2 == 0 ? 0.0 : rng.uniform(0.0, 0.05);
    const vpc::FclObstacle fo(o);
    const vpc::LinkObstacleDistance got = fo.distance(a0, a1, r);
    const double ref = reference_axis_distance(o, pose, a0, a1);
    if (ref < 1e-6) continue;  // overlaps are tested analytically below
    EXPECT_NEAR(got.distance + r, ref, tol[shape]) << "trial " << trial << " " << o.name;
    worst[shape] = std::max(worst[shape], std::abs(got.distance + r - ref));
    // link_p on the axis at parameter t; obstacle_p on the surface; the pair realises the distance.
    EXPECT_MATRIX_NEAR(got.link_p, a0 + got.t * (a1 - a0), 1e-12);
    EXPECT_NEAR(signed_point_distance(o, pose.inverse() * got.obstacle_p), 0.0, tol[shape]);
    EXPECT_NEAR((got.link_p - got.obstacle_p).norm() - r, got.distance, tol[shape]) << o.name;
    EXPECT_NEAR(signed_point_distance(o, pose.inverse() * got.link_p), ref, tol[shape]);
    ASSERT_TRUE(got.normal_defined);
    EXPECT_MATRIX_NEAR(got.normal, (got.link_p - got.obstacle_p).normalized(), 1e-10);
  }
  std::cout << "[ fcl      ] worst error vs exact: box " << worst[1] << ", cylinder " << worst[2]
            << ", capsule " << worst[3] << "\n";
}

// A link axis inside a box or cylinder (FCL reports -1 there) is measured natively: the signed
// distance of its deepest point, against the exact reference; surface point and normal consistent.
TEST(FclDistance, OverlappingAxisMatchesExactSignedReference) {
  vpc::test::Random rng;
  int overlaps = 0;
  for (int trial = 0; trial < vpc::test::test_trials(3000); ++trial) {
    const Pose pose = random_pose(rng, 0.2);
    const Obstacle o = trial % 2 == 0
                           ? Obstacle::box(pose, Vec3(rng.uniform(0.1, 0.4), rng.uniform(0.1, 0.4),
                                                      rng.uniform(0.1, 0.4)))
                           : Obstacle::cylinder(pose, rng.uniform(0.1, 0.3), rng.uniform(0.2, 0.8));
    const Vec3 a0 = pose * rng.vec3(-0.3, 0.3);
    const Vec3 a1 = trial % 5 == 0 ? Vec3(a0 + pose.linear().col(trial % 3) * 0.3)
                                   : Vec3(pose * rng.vec3(-0.6, 0.6));
    const double r = rng.uniform(0.0, 0.05);
    const vpc::LinkObstacleDistance got = vpc::capsule_obstacle_distance(a0, a1, r, o);
    const Pose o_T_base = pose.inverse();
    const double ref = convex_min(
        [&](double u) { return signed_point_distance(o, o_T_base * (a0 + u * (a1 - a0))); });
    if (ref > 0.0) continue;
    ++overlaps;
    EXPECT_NEAR(got.distance + r, ref, 1e-9) << "trial " << trial << " " << o.name;
    EXPECT_NEAR(signed_point_distance(o, o_T_base * got.link_p), ref, 1e-9) << "trial " << trial;
    EXPECT_NEAR(signed_point_distance(o, o_T_base * got.obstacle_p), 0.0, 1e-12);
    EXPECT_NEAR((got.obstacle_p - got.link_p).norm(), -ref, 1e-9) << "trial " << trial;
    // One face nearest: its unit normal; two (a kink): a shorter combination, still outward.
    if (got.normal_defined && -ref > 1e-9) {
      const Vec3 out_dir = (got.obstacle_p - got.link_p).normalized();
      if (std::abs(got.normal.norm() - 1.0) < 1e-12) {
        EXPECT_MATRIX_NEAR(got.normal, out_dir, 1e-9) << "trial " << trial;
      } else {
        // (zero when the kink is between opposite faces: the deepest point does not move then)
        EXPECT_LT(got.normal.norm(), 1.0);
        EXPECT_GE(got.normal.dot(out_dir), -1e-12) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(overlaps, vpc::test::test_trials(3000) / 2);
}

// Regression (FCL 0.7.0 libccd): a link parallel to the top face of a box got a witness point
// centimetres away from the point below it; the surface point is recomputed exactly.
TEST(FclDistance, LinkParallelToBoxFaceHasExactWitness) {
  vpc::test::Random rng;
  const Obstacle table = Obstacle::box(Pose::Identity(), Vec3(0.4, 0.3, 0.02), "table");
  for (int trial = 0; trial < vpc::test::test_trials(500); ++trial) {
    const double height = rng.uniform(0.05, 0.5);
    const Vec3 a0(rng.uniform(-0.3, 0.3), rng.uniform(-0.2, 0.2), height);
    const Vec3 a1 = a0 + Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), 0.0);
    const vpc::LinkObstacleDistance got = vpc::capsule_obstacle_distance(a0, a1, 0.01, table);
    EXPECT_NEAR(got.distance, height - 0.02 - 0.01, 1e-12) << "trial " << trial;
    EXPECT_NEAR(got.obstacle_p.z(), 0.02, 1e-12);
    EXPECT_NEAR((got.link_p - got.obstacle_p).head<2>().norm(), 0.0, 1e-12) << "trial " << trial;
    EXPECT_MATRIX_NEAR(got.normal, Vec3::UnitZ(), 1e-12);
    // Wholly over the table, every point of the link is closest: the middle is returned.
    if ((a0.head<2>().cwiseAbs().array() < Eigen::Array2d(0.4, 0.3)).all() &&
        (a1.head<2>().cwiseAbs().array() < Eigen::Array2d(0.4, 0.3)).all()) {
      EXPECT_NEAR(got.t, 0.5, 1e-9) << "trial " << trial;
    }
  }
}

// d(distance)/d(a0, a1) = [(1 - t) n^T, t n^T] for every shape, separated or overlapping: the
// normal is the gradient the controller assembles with the arm's point Jacobian.
TEST(FclDistance, NormalGivesTheGradientOfTheDistance) {
  vpc::test::Random rng;
  int checked = 0;
  for (int trial = 0; trial < vpc::test::test_trials(800); ++trial) {
    const Pose pose = random_pose(rng, 0.2);
    Obstacle o;
    switch (trial % 4) {
      case 0:
        o = Obstacle::sphere(pose.translation(), rng.uniform(0.0, 0.3));
        break;
      case 1:
        o = Obstacle::box(pose, Vec3(0.2, 0.15, 0.3));
        break;
      case 2:
        o = Obstacle::cylinder(pose, 0.2, 0.5);
        break;
      default:
        o = Obstacle::capsule(pose, 0.15, 0.4);
        break;
    }
    const Vec3 a0 = rng.vec3(-1, 1), a1 = rng.vec3(-1, 1);
    const double r = 0.02;
    const vpc::FclObstacle fo(o);
    const vpc::LinkObstacleDistance got = fo.distance(a0, a1, r);
    // Stay away from the kinks: touching (|distance + r| small) and t at an end.
    if (std::abs(got.distance + r) < 1e-2 || !got.normal_defined) continue;
    Eigen::Matrix<double, 6, 1> x;
    x << a0, a1;
    Eigen::Matrix<double, 1, 6> J, J_num;
    J << (1.0 - got.t) * got.normal.transpose(), got.t * got.normal.transpose();
    const double h = 1e-6;  // the pieces of an overlap curve: a larger step sees it
    for (int i = 0; i < 6; ++i) {
      Eigen::Matrix<double, 6, 1> xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      J_num(i) = (fo.distance(xp.head<3>(), xp.tail<3>(), r).distance -
                  fo.distance(xm.head<3>(), xm.tail<3>(), r).distance) /
                 (2.0 * h);
    }
    EXPECT_MATRIX_NEAR(J, J_num, 1e-5)
        << "trial " << trial << " " << o.name << " d " << got.distance << " t " << got.t;
    ++checked;
  }
  EXPECT_GT(checked, vpc::test::test_trials(800) / 2);
}

// Sanity check independent of the exact formulas: sampling the obstacle surface gives distances
// that are never below FCL's and within the sampling resolution of it.
TEST(FclDistance, ObstacleDistancesAgreeWithSurfaceSampling) {
  vpc::test::Random rng;
  const int n = 60;
  for (int trial = 0; trial < vpc::test::test_trials(60); ++trial) {
    const int shape = trial % 3;
    const Pose pose = random_pose(rng, 0.2);
    const Vec3 h(0.2, 0.3, 0.25);
    Obstacle o = shape == 0   ? Obstacle::box(pose, h)
                 : shape == 1 ? Obstacle::cylinder(pose, 0.2, 0.5)
                              : Obstacle::capsule(pose, 0.15, 0.4);
    const Vec3 a0 = random_direction(rng) * rng.uniform(0.8, 1.5);
    const Vec3 a1 = a0 + random_direction(rng) * rng.uniform(0.1, 0.8);
    const double d = vpc::capsule_obstacle_distance(a0, a1, 0.0, o).distance;
    if (d < 1e-3) continue;  // a link through the surface: sampling only bounds from above
    double sampled = std::numeric_limits<double>::infinity();
    // Surface parametrisations in the obstacle frame; spacing <= ~0.6/n on every shape.
    auto visit = [&](const Vec3& local) {
      sampled =
          std::min(sampled, vpc::point_segment_distance<double>(pose * local, a0, a1).distance);
    };
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double u = -1.0 + 2.0 * i / n, v = -1.0 + 2.0 * j / n;
        const double phi = M_PI * (u + 1.0), z = v;
        if (shape == 0) {
          for (int axis = 0; axis < 3; ++axis) {
            for (double side : {-1.0, 1.0}) {
              Vec3 p;
              p(axis) = side * h(axis);
              p((axis + 1) % 3) = u * h((axis + 1) % 3);
              p((axis + 2) % 3) = v * h((axis + 2) % 3);
              visit(p);
            }
          }
        } else if (shape == 1) {
          visit(Vec3(0.2 * std::cos(phi), 0.2 * std::sin(phi), 0.25 * z));
          visit(Vec3(0.2 * (0.5 * (v + 1)) * std::cos(phi), 0.2 * (0.5 * (v + 1)) * std::sin(phi),
                     0.25));
          visit(Vec3(0.2 * (0.5 * (v + 1)) * std::cos(phi), 0.2 * (0.5 * (v + 1)) * std::sin(phi),
                     -0.25));
        } else {
          visit(Vec3(0.15 * std::cos(phi), 0.15 * std::sin(phi), 0.2 * z));
          const double theta = 0.5 * M_PI * (v + 1) / 2;  // hemisphere caps
          for (double side : {-1.0, 1.0}) {
            visit(Vec3(0.15 * std::sin(theta) * std::cos(phi),
                       0.15 * std::sin(theta) * std::sin(phi),
                       side * (0.2 + 0.15 * std::cos(theta))));
          }
        }
      }
    }
    const double resolution = 0.6 / n * 2.0;
    EXPECT_GE(sampled, d - 1e-9) << "trial " << trial << " " << o.name;
    EXPECT_LE(sampled, d + resolution) << "trial " << trial << " " << o.name;
  }
}

// FCL 0.7's libccd GJK is wrong for a zero-length capsule (1.66 for 1.5): point-like links are
// sent as a radius-0 sphere.
TEST(FclDistance, PointLikeLinkAgainstBox) {
  const Obstacle box = Obstacle::box(Pose::Identity(), Vec3(0.5, 0.5, 0.5));
  const vpc::LinkObstacleDistance got =
      vpc::capsule_obstacle_distance(Vec3(2, 0, 0), Vec3(2, 0, 0), 0.1, box);
  EXPECT_NEAR(got.distance, 1.4, 1e-12);
  EXPECT_MATRIX_NEAR(got.obstacle_p, Vec3(0.5, 0, 0), 1e-12);
  EXPECT_MATRIX_NEAR(got.normal, Vec3(1, 0, 0), 1e-12);
}

// When the axis enters the obstacle, the distance is minus the penetration depth minus the radius,
// and the normal still gives d(distance)/d(link_p) (pointing out of the obstacle).
TEST(FclDistance, OverlappingAxisGivesNegativeDistance) {
  const Obstacle box = Obstacle::box(Pose::Identity(), Vec3(0.5, 0.5, 0.5));
  const Obstacle cylinder = Obstacle::cylinder(Pose::Identity(), 0.5, 1.0);
  for (double z : {0.45, 0.3, 0.1}) {
    for (const Obstacle* o : {&box, &cylinder}) {
      const vpc::LinkObstacleDistance got =
          vpc::capsule_obstacle_distance(Vec3(-1, 0.05, z), Vec3(1, 0.05, z), 0.02, *o);
      EXPECT_NEAR(got.distance, -(0.5 - z) - 0.02, 1e-6) << o->name << " z " << z;
      EXPECT_NEAR(got.obstacle_p.z(), 0.5, 1e-6) << o->name << " z " << z;
      ASSERT_TRUE(got.normal_defined);
      EXPECT_MATRIX_NEAR(got.normal, Vec3(0, 0, 1), 1e-6) << o->name << " z " << z;
    }
  }
  // Capsules stay in FCL's closed form, which is signed: the axis 0.1 from the capsule axis.
  const Obstacle capsule = Obstacle::capsule(Pose::Identity(), 0.3, 1.0);
  const vpc::LinkObstacleDistance got =
      vpc::capsule_obstacle_distance(Vec3(-1, 0.1, 0), Vec3(1, 0.1, 0), 0.02, capsule);
  EXPECT_NEAR(got.distance, 0.1 - 0.3 - 0.02, 1e-12);
  EXPECT_MATRIX_NEAR(got.normal, Vec3(0, 1, 0), 1e-12);
  // Native sphere with the axis inside.
  const vpc::LinkObstacleDistance in_sphere = vpc::capsule_sphere_distance(
      Vec3(-1, 0.1, 0), Vec3(1, 0.1, 0), 0.02, Obstacle::sphere(Vec3::Zero(), 0.3));
  EXPECT_NEAR(in_sphere.distance, 0.1 - 0.3 - 0.02, 1e-15);
  EXPECT_MATRIX_NEAR(in_sphere.normal, Vec3(0, 1, 0), 1e-15);
  EXPECT_MATRIX_NEAR(in_sphere.obstacle_p, Vec3(0, 0.3, 0), 1e-15);
}

// A link through the centre of a sphere: the normal is undefined, flagged and zero.
TEST(FclDistance, SphereCentreOnTheAxisHasNoNormal) {
  const vpc::LinkObstacleDistance got =
      vpc::capsule_sphere_distance(Vec3(-1, 0, 0), Vec3(1, 0, 0), 0.0, Vec3::Zero(), 0.2);
  EXPECT_NEAR(got.distance, -0.2, 1e-15);
  EXPECT_FALSE(got.normal_defined);
  EXPECT_TRUE(got.normal.isZero(0.0));
}

// Moving obstacles are measured at the pose of the requested time.
TEST(Obstacle, MovingObstaclePoseAtTime) {
  const Vec3 c0(0.5, 0.0, 0.0), v(0.0, 0.2, 0.0);
  const Obstacle moving = Obstacle::sphere(c0, 0.05, "ball").with_motion([c0, v](double t) {
    Pose p = Pose::Identity();
    p.translation() = c0 + v * t;
    return p;
  });
  const Obstacle still = Obstacle::sphere(c0, 0.05);
  EXPECT_MATRIX_NEAR(still.pose_at(3.0).translation(), c0, 0.0);
  EXPECT_MATRIX_NEAR(moving.pose_at(0.5).translation(), Vec3(0.5, 0.1, 0.0), 1e-15);
  const Vec3 a0(0, -1, 0), a1(0, 1, 0);
  for (double t : {0.0, 0.25, 1.0, 2.0}) {
    EXPECT_NEAR(vpc::capsule_sphere_distance(a0, a1, 0.0, moving, t).distance, 0.45, 1e-15);
  }
  EXPECT_NEAR(vpc::capsule_sphere_distance(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.0, moving, 2.0).distance,
              (Vec3(0.5, 0.4, 0) - Vec3::Zero()).norm() - 0.05, 1e-15);

  // A rotating, translating box through FclObstacle equals a static box at that pose.
  const Vec3 h(0.1, 0.2, 0.3);
  const auto motion = [](double t) {
    Pose p = Pose::Identity();
    p.linear() = Eigen::AngleAxisd(0.8 * t, Vec3::UnitZ()).toRotationMatrix();
    p.translation() = Vec3(0.6, 0.1 * t, 0.0);
    return p;
  };
  const vpc::FclObstacle box(Obstacle::box(Pose::Identity(), h).with_motion(motion));
  const Vec3 b0(0, -0.5, 0.1), b1(0.1, 0.5, 0.2);
  for (double t : {0.0, 0.05, 0.1, 0.2, 0.25}) {
    const vpc::LinkObstacleDistance got = box.distance(b0, b1, 0.01, t);
    const vpc::LinkObstacleDistance want =
        vpc::capsule_obstacle_distance(b0, b1, 0.01, Obstacle::box(motion(t), h), 0.0);
    EXPECT_NEAR(got.distance, want.distance, 1e-12) << "t " << t;
    EXPECT_NEAR(got.distance + 0.01,
                reference_axis_distance(Obstacle::box(motion(t), h), motion(t), b0, b1), 1e-9);
  }
  EXPECT_GT(
      std::abs(box.distance(b0, b1, 0.0, 0.25).distance - box.distance(b0, b1, 0.0, 0.0).distance),
      1e-3);
}

// The factories validate each field and name it in the message.
TEST(Obstacle, FactoriesValidateAndNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto message_of = [](auto&& make) {
    try {
      make();
    } catch (const vpc::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NO_THROW(Obstacle::sphere(Vec3::Zero(), 0.0));
  EXPECT_NE(message_of([&] { Obstacle::sphere(Vec3::Zero(), -0.1); }).find("radius"),
            std::string::npos);
  EXPECT_NE(message_of([&] { Obstacle::sphere(Vec3::Zero(), -0.1); }).find(">= 0"),
            std::string::npos);
  EXPECT_EQ(
      message_of([&] { Obstacle::sphere(Vec3::Zero(), -0.1); }).rfind("[vpc] Obstacle::sphere", 0),
      0u);
  EXPECT_THROW(Obstacle::sphere(Vec3::Zero(), nan), vpc::InvalidArgument);
  EXPECT_THROW(Obstacle::sphere(Vec3(nan, 0, 0), 0.1), vpc::InvalidArgument);
  EXPECT_NE(message_of([&] {
              Obstacle::box(Pose::Identity(), Vec3(0.1, 0.0, 0.1));
            }).find("half_extents.y"),
            std::string::npos);
  EXPECT_THROW(Obstacle::box(Pose::Identity(), Vec3(0.1, 0.1, -1)), vpc::InvalidArgument);
  EXPECT_NE(message_of([&] { Obstacle::cylinder(Pose::Identity(), 0.1, 0.0); }).find("length"),
            std::string::npos);
  EXPECT_NE(message_of([&] { Obstacle::cylinder(Pose::Identity(), 0.0, 1.0); }).find("> 0"),
            std::string::npos);
  EXPECT_NO_THROW(Obstacle::capsule(Pose::Identity(), 0.1, 0.0));
  EXPECT_THROW(Obstacle::capsule(Pose::Identity(), 0.0, 0.1), vpc::InvalidArgument);
  EXPECT_THROW(Obstacle::capsule(Pose::Identity(), 0.1, std::numeric_limits<double>::infinity()),
               vpc::InvalidArgument);
  Pose sheared = Pose::Identity();
  sheared.matrix()(0, 1) = 0.5;
  EXPECT_NE(
      message_of([&] { Obstacle::box(sheared, Vec3(0.1, 0.1, 0.1)); }).find("base_T_obstacle"),
      std::string::npos);
  Pose mirrored = Pose::Identity();
  mirrored.matrix()(2, 2) = -1.0;
  EXPECT_THROW(Obstacle::cylinder(mirrored, 0.1, 0.1), vpc::InvalidArgument);
  EXPECT_THROW(Obstacle::sphere(Vec3::Zero(), 0.1).with_motion({}), vpc::InvalidArgument);
  // The native path refuses shapes it cannot measure.
  EXPECT_THROW(vpc::capsule_sphere_distance(Vec3::Zero(), Vec3::UnitX(), 0.0,
                                            Obstacle::box(Pose::Identity(), Vec3(1, 1, 1))),
               vpc::InvalidArgument);
  vpc::FclDistanceOptions bad;
  bad.distance_tolerance = 0.0;
  EXPECT_THROW(vpc::FclObstacle(Obstacle::sphere(Vec3::Zero(), 0.1), bad), vpc::InvalidArgument);
}

}  // namespace
