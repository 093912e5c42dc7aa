// Penetration of convex polytopes by the separating-axis test (polytope_penetration.hpp): exact
// against the Minkowski difference's hull (qhull of all vertex differences), witness points on
// both surfaces, and the gradient for translations and rotations against finite differences.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/convex_hull.hpp>
#include <vpc/geometry/polytope_penetration.hpp>

#include "support/random.hpp"

namespace {

using vpc::ConvexPolytope;
using vpc::Pose;
using vpc::Vec3;

Pose sat_pose(vpc::test::Random& rng, double spread) {
  Pose p = Pose::Identity();
  p.linear() =
      Eigen::Quaterniond(Eigen::Vector4d(rng.vector(4, -1, 1))).normalized().toRotationMatrix();
  p.translation() = rng.vec3(-spread, spread);
  return p;
}

std::vector<Vec3> sat_cloud(vpc::test::Random& rng, const Vec3& scale, int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.push_back(rng.vec3(-1, 1).cwiseProduct(scale));
  return p;
}

// Reference: minus the depth of the origin in K = B - A (the hull of all differences), i.e. the
// largest plane offset of K's faces taken with a minus sign; positive outside.
double sat_reference(const std::vector<Vec3>& world_a, const std::vector<Vec3>& world_b) {
  std::vector<Vec3> diff;
  for (const Vec3& x : world_a) {
    for (const Vec3& y : world_b) diff.push_back(y - x);
  }
  const vpc::ConvexHull k = vpc::convex_hull(diff);
  double depth = std::numeric_limits<double>::infinity();
  for (const auto& t : k.triangles) {
    const Vec3& a = k.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n = (k.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(k.vertices[static_cast<std::size_t>(t[2])] - a);
    if (n.norm() < 1e-14) continue;
    depth = std::min(depth, n.normalized().dot(a));  // > 0 for every face iff 0 is inside K
  }
  return -depth;
}

std::vector<Vec3> sat_posed(const std::vector<Vec3>& v, const Pose& pose) {
  std::vector<Vec3> out;
  for (const Vec3& p : v) out.push_back(pose * p);
  return out;
}

// Height of a world point above a posed polytope's faces (0 on its surface).
double sat_height(const ConvexPolytope& p, const Pose& world_T_p, const Vec3& world_x) {
  const Vec3 x = world_T_p.inverse() * world_x;
  double h = -std::numeric_limits<double>::infinity();
  for (const vpc::PolytopeFace& f : p.faces()) h = std::max(h, f.normal.dot(x) - f.offset);
  return h;
}

// Two axis-aligned boxes overlapping by 0.1 along x: distance -0.1, normal -x, witnesses on the
// two faces; the same boxes apart by 0.2 along x: 0.2 (face-vertex: the lower bound is exact).
TEST(PolytopePenetration, AxisAlignedBoxes) {
  std::vector<Vec3> a, b;
  for (int c = 0; c < 8; ++c) {
    const Vec3 s((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
    a.push_back(s.cwiseProduct(Vec3(1.0, 0.5, 0.3)));
    b.push_back(s.cwiseProduct(Vec3(0.2, 0.2, 0.2)));
  }
  const ConvexPolytope pa(vpc::convex_hull(a)), pb(vpc::convex_hull(b));
  EXPECT_EQ(pa.faces().size(), 6u);
  EXPECT_EQ(pa.edges().size(), 12u);
  const Pose world_T_b(Eigen::Translation3d(1.1, 0.1, 0.0));
  const vpc::PolytopeSignedDistance r =
      vpc::polytope_signed_distance(pa, Pose::Identity(), pb, world_T_b);
  EXPECT_NEAR(r.distance, -0.1, 1e-14);
  EXPECT_LT((r.normal - Vec3(-1, 0, 0)).norm(), 1e-14);
  EXPECT_NEAR(r.point_a.x(), 1.0, 1e-14);
  EXPECT_NEAR(r.point_b.x(), 0.9, 1e-14);
  const Pose apart(Eigen::Translation3d(1.4, 0.1, 0.0));
  EXPECT_NEAR(vpc::polytope_signed_distance(pa, Pose::Identity(), pb, apart).distance, 0.2, 1e-14);
}

// Random overlapping hulls in random poses: exact against the Minkowski reference, witnesses on
// both surfaces and |point_a - point_b| = depth.
TEST(PolytopePenetration, MatchesTheMinkowskiDifference) {
  vpc::test::Random rng(83);
  int overlapping = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<Vec3> va = sat_cloud(rng, Vec3(0.5, 0.3, 0.2), 14);
    const std::vector<Vec3> vb = sat_cloud(rng, Vec3(0.3, 0.3, 0.1), 10);
    const ConvexPolytope pa(vpc::convex_hull(va)), pb(vpc::convex_hull(vb));
    const Pose wa = sat_pose(rng, 0.2), wb = sat_pose(rng, 0.4);
    const double ref = sat_reference(sat_posed(pa.vertices(), wa), sat_posed(pb.vertices(), wb));
    if (ref >= 0.0) continue;
    ++overlapping;
    const vpc::PolytopeSignedDistance r = vpc::polytope_signed_distance(pa, wa, pb, wb);
    EXPECT_NEAR(r.distance, ref, 1e-12) << "trial " << trial;
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR((r.point_a - r.point_b).norm(), -r.distance, 1e-12);
    EXPECT_LT((r.point_b - r.point_a + r.distance * r.normal).norm(), 1e-12);
    EXPECT_NEAR(sat_height(pa, wa, r.point_a), 0.0, 1e-12) << "trial " << trial;
    EXPECT_NEAR(sat_height(pb, wb, r.point_b), 0.0, 1e-12) << "trial " << trial;
  }
  EXPECT_GT(overlapping, 30);
}

// d(distance) = normal . (v + w x (point_a - o_a)) for a motion of A (and minus that for B), by
// central differences, at random overlaps.
TEST(PolytopePenetration, GradientMatchesFiniteDifferences) {
  vpc::test::Random rng(89);
  int checked = 0;
  for (int trial = 0; trial < 40 && checked < 15; ++trial) {
    const ConvexPolytope pa(vpc::convex_hull(sat_cloud(rng, Vec3(0.5, 0.3, 0.2), 12)));
    const ConvexPolytope pb(vpc::convex_hull(sat_cloud(rng, Vec3(0.3, 0.3, 0.1), 12)));
    const Pose wa = sat_pose(rng, 0.1), wb = sat_pose(rng, 0.3);
    const vpc::PolytopeSignedDistance r = vpc::polytope_signed_distance(pa, wa, pb, wb);
    if (r.distance > -0.01) continue;
    const double h = 1e-7;
    bool smooth = true;  // skip kinks (two axes within the step)
    Eigen::Matrix<double, 9, 1> fd, an;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k) * h;
      const auto d_at = [&](const Pose& a, const Pose& b) {
        return vpc::polytope_signed_distance(pa, a, pb, b).distance;
      };
      Pose ap = wa, am = wa, bp = wb, bm = wb, rp = wa, rm = wa;
      ap.translation() += e;
      am.translation() -= e;
      bp.translation() += e;
      bm.translation() -= e;
      rp.linear() = Eigen::AngleAxisd(h, Vec3::Unit(k)).toRotationMatrix() * wa.linear();
      rm.linear() = Eigen::AngleAxisd(-h, Vec3::Unit(k)).toRotationMatrix() * wa.linear();
      const double dap = d_at(ap, wb), dam = d_at(am, wb);
      fd(k) = (dap - dam) / (2 * h);
      fd(3 + k) = (d_at(wa, bp) - d_at(wa, bm)) / (2 * h);
      fd(6 + k) = (d_at(rp, wb) - d_at(rm, wb)) / (2 * h);
      smooth = smooth && std::abs(dap + dam - 2 * r.distance) < 1e-12;
      an(k) = r.normal(k);
      an(3 + k) = -r.normal(k);
      an(6 + k) = r.normal.dot(Vec3::Unit(k).cross(r.point_a - wa.translation()));
    }
    if (!smooth) continue;
    ++checked;
    EXPECT_LT((fd - an).cwiseAbs().maxCoeff(), 1e-6)
        << "trial " << trial << "\nfd " << fd.transpose() << "\nan " << an.transpose();
  }
  EXPECT_GE(checked, 10);
}

// A point and a segment against a box: a point inside is at minus its distance to the nearest
// face; a segment through the box matches the Minkowski reference.
TEST(PolytopePenetration, PointAndSegmentCores) {
  std::vector<Vec3> box;
  for (int c = 0; c < 8; ++c) {
    box.push_back(Vec3((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1)
                      .cwiseProduct(Vec3(0.4, 0.3, 0.2)));
  }
  const ConvexPolytope pa(vpc::convex_hull(box));
  const Pose wa = Pose(Eigen::Translation3d(0.1, 0.2, 0.3)) *
                  Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized());
  const Vec3 p = wa * Vec3(0.1, -0.05, 0.15);
  vpc::PolytopeSignedDistance r = vpc::polytope_segment_signed_distance(pa, wa, p, p);
  EXPECT_NEAR(r.distance, -0.05, 1e-14);  // 0.2 - 0.15 along z
  EXPECT_LT((r.normal - wa.linear() * Vec3(0, 0, -1)).norm(), 1e-14);
  vpc::test::Random rng(97);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 q0 = wa * rng.vec3(-0.5, 0.5), q1 = wa * rng.vec3(-0.5, 0.5);
    const double ref = sat_reference(sat_posed(pa.vertices(), wa), {q0, q1});
    r = vpc::polytope_segment_signed_distance(pa, wa, q0, q1);
    if (ref < 0.0) {
      EXPECT_NEAR(r.distance, ref, 1e-12) << "trial " << trial;
      EXPECT_NEAR((r.point_a - r.point_b).norm(), -r.distance, 1e-12);
    } else {  // apart: at least the Minkowski faces' separation (the edge axes may add more)
      EXPECT_GE(r.distance, ref - 1e-12) << "trial " << trial;
    }
  }
}

}  // namespace
