// Convex hulls through qhull (convex_hull.hpp): the hull contains its points, is outward-oriented
// and closed, is exact on a cube, thickens degenerate sets as documented, and refuses bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/convex_hull.hpp>

#include "support/input_validation.hpp"
#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

using vpc::ConvexHull;
using vpc::Vec3;

// Largest height of p above the hull's triangle planes (<= 0 inside), over non-degenerate ones.
double hull_height(const ConvexHull& h, const Vec3& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& t : h.triangles) {
    const Vec3& a = h.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n = (h.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(h.vertices[static_cast<std::size_t>(t[2])] - a);
    if (!(n.norm() > 1e-300)) continue;
    worst = std::max(worst, n.normalized().dot(p - a));
  }
  return worst;
}

// Every directed edge appears once and its reverse once: closed and consistently oriented.
bool hull_closed(const ConvexHull& h) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : h.triangles) {
    for (std::size_t k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [e, count] : directed) {
    if (count != 1 || directed.count({e.second, e.first}) != 1) return false;
  }
  return true;
}

// Random clouds: every point inside, every vertex one of the points, outward, closed.
TEST(ConvexHull, ContainsEveryPointAndIsOutward) {
  vpc::test::Random rng(71);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec3> points;
    const int n = rng.integer(4, 400);
    for (int i = 0; i < n; ++i) points.push_back(rng.vec3(-1, 1).cwiseProduct(Vec3(1, 0.5, 0.2)));
    const ConvexHull h = vpc::convex_hull(points);
    EXPECT_TRUE(hull_closed(h)) << "trial " << trial;
    for (const Vec3& p : points) EXPECT_LE(hull_height(h, p), 1e-12) << "trial " << trial;
    for (const Vec3& v : h.vertices) {
      EXPECT_NE(std::find(points.begin(), points.end(), v), points.end());
    }
    // Outward: the centroid of the vertices is below every plane (an inward triangle would put
    // it above).
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& v : h.vertices) centroid += v / static_cast<double>(h.vertices.size());
    EXPECT_LT(hull_height(h, centroid), 0.0);
    EXPECT_GT(vpc::convex_hull_volume(h), 0.0);
  }
}

// The hull of a cube's points (corners, and a grid on its faces) is the cube.
TEST(ConvexHull, CubeIsItsOwnHull) {
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c)
    corners.emplace_back((c & 1) ? 1 : 0, (c & 2) ? 1 : 0, (c & 4) ? 1 : 0);
  std::vector<Vec3> grid;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      for (int k = 0; k <= 4; ++k) {
        if (i % 4 == 0 || j % 4 == 0 || k % 4 == 0) grid.emplace_back(i / 4.0, j / 4.0, k / 4.0);
      }
    }
  }
  for (const auto* points : {&corners, &grid}) {
    const ConvexHull h = vpc::convex_hull(*points);
    EXPECT_EQ(h.vertices.size(), 8u);
    EXPECT_EQ(h.triangles.size(), 12u);
    EXPECT_NEAR(vpc::convex_hull_volume(h), 1.0, 1e-14);
    EXPECT_TRUE(hull_closed(h));
    for (const auto& t : h.triangles) {  // each outward normal is a unit axis
      const Vec3& a = h.vertices[static_cast<std::size_t>(t[0])];
      const Vec3 n = (h.vertices[static_cast<std::size_t>(t[1])] - a)
                         .cross(h.vertices[static_cast<std::size_t>(t[2])] - a)
                         .normalized();
      EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-14);
      EXPECT_GT(n.dot(a - Vec3(0.5, 0.5, 0.5)), 0.4);
    }
  }
  // The hull of an icosphere mesh's vertices has the mesh's volume.
  const vpc::TriangleMesh ico = vpc::test::icosphere_mesh(0.3, 2);
  EXPECT_NEAR(vpc::convex_hull_volume(vpc::convex_hull(ico.vertices)), vpc::test::mesh_volume(ico),
              1e-12);
}

// Fewer than 4 points, coplanar, collinear and equal points are thickened by +-thickness along
// their flat principal axes: a thin solid that contains them.
TEST(ConvexHull, DegenerateSetsAreThickened) {
  vpc::test::Random rng(73);
  std::vector<Vec3> plane;
  for (int i = 0; i < 30; ++i) plane.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.25);
  const std::vector<std::vector<Vec3>> sets = {
      {Vec3(1, 2, 3)},
      {Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3)},
      {Vec3(0, 0, 0), Vec3(1, 0, 0)},
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
      {Vec3(0, 0, 0), Vec3(1, 2, 3), Vec3(2, 4, 6), Vec3(0.5, 1, 1.5)},
      plane};
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const ConvexHull h = vpc::convex_hull(sets[k]);
    EXPECT_GE(h.vertices.size(), 4u) << "set " << k;
    EXPECT_TRUE(hull_closed(h)) << "set " << k;
    EXPECT_GT(vpc::convex_hull_volume(h), 0.0) << "set " << k;
    for (const Vec3& p : sets[k]) EXPECT_LE(hull_height(h, p), 1e-12) << "set " << k;
    for (const Vec3& v : h.vertices) {  // within the thickness of the original points' hull
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vec3& p : sets[k]) nearest = std::min(nearest, (v - p).norm());
      EXPECT_LE(nearest, std::sqrt(3.0) * 1e-6 * (1 + 1e-9)) << "set " << k;
    }
  }
  // The plane's hull is 2e-6 thick: its volume is the polygon's area times that.
  const ConvexHull flat = vpc::convex_hull(plane);
  double area = 0.0;
  for (const auto& t : flat.triangles) {
    const Vec3& a = flat.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 n = (flat.vertices[static_cast<std::size_t>(t[1])] - a)
                       .cross(flat.vertices[static_cast<std::size_t>(t[2])] - a);
    if (n.z() > 0.0 && std::abs(n.normalized().z()) > 1.0 - 1e-9) area += 0.5 * n.norm();
  }
  EXPECT_NEAR(vpc::convex_hull_volume(flat), area * 2e-6, 1e-6 * area * 2e-6);
}

// Empty, non-finite points and bad options are refused by name.
TEST(ConvexHull, BadInputIsNamed) {
  using vpc::test::throws_with;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([] { vpc::convex_hull({}); },
                                                {"convex_hull", "points is empty"}));
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>(
      [] {
        vpc::convex_hull({Vec3(0, 0, 0), Vec3(1, std::nan(""), 0)});
      },
      {"points[1] = (1, nan, 0)"}));
  vpc::ConvexHullOptions bad;
  bad.thickness = 0.0;
  EXPECT_TRUE(throws_with<vpc::InvalidArgument>([&] { vpc::convex_hull({Vec3(0, 0, 0)}, bad); },
                                                {"options.thickness = 0"}));
}

}  // namespace
