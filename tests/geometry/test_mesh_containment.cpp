// Point-in-closed-mesh parity (mesh_containment.hpp) against the analytic inside of a box and of
// an icosphere, whatever the triangles' orientation, at vertices, edges and faces, and one vertex
// per connected component.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/geometry/mesh_containment.hpp>

#include "support/random.hpp"
#include "support/test_meshes.hpp"

namespace {

using vpc::Vec3;

// Random points against a box mesh and an icosphere mesh (inside: its inscribed polyhedron,
// decided analytically by the triangle planes, which are all faces of a convex mesh).
TEST(MeshContainment, MatchesTheAnalyticInside) {
  const vpc::TriangleMesh box = vpc::test::box_mesh(Vec3(0.3, 0.2, 0.1), Vec3(1, 2, 3));
  const vpc::TriangleMesh ico = vpc::test::icosphere_mesh(0.5, 2, Vec3(-1, 0, 1));
  vpc::test::Random rng(79);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 p = Vec3(1, 2, 3) + rng.vec3(-0.4, 0.4);
    const bool inside = ((p - Vec3(1, 2, 3)).cwiseAbs() - Vec3(0.3, 0.2, 0.1)).maxCoeff() < 0.0;
    EXPECT_EQ(vpc::point_in_closed_mesh(box, p), inside) << p.transpose();
    const Vec3 q = Vec3(-1, 0, 1) + rng.vec3(-0.6, 0.6);
    double height = -INFINITY;
    for (const auto& t : ico.triangles) {
      const Vec3& a = ico.vertices[static_cast<std::size_t>(t[0])];
      const Vec3 n = (ico.vertices[static_cast<std::size_t>(t[1])] - a)
                         .cross(ico.vertices[static_cast<std::size_t>(t[2])] - a)
                         .normalized();
      height = std::max(height, n.dot(q - a));
    }
    if (std::abs(height) > 1e-9) {
      EXPECT_EQ(vpc::point_in_closed_mesh(ico, q), height < 0.0) << q.transpose();
    }
  }
}

// Parity needs no orientation: flipping half the triangles changes nothing. Points exactly on a
// vertex, an edge or a face count as inside; rays through vertices and edges (the box's centre
// sees its corners along the diagonals) are resolved.
TEST(MeshContainment, OrientationFreeAndSurfaceIsInside) {
  vpc::TriangleMesh box = vpc::test::box_mesh(Vec3(1, 1, 1));
  for (std::size_t t = 0; t < box.triangles.size(); t += 2)
    std::swap(box.triangles[t][1], box.triangles[t][2]);
  EXPECT_TRUE(vpc::point_in_closed_mesh(box, Vec3(0, 0, 0)));
  EXPECT_TRUE(vpc::point_in_closed_mesh(box, Vec3(0.999, -0.999, 0.999)));
  EXPECT_FALSE(vpc::point_in_closed_mesh(box, Vec3(1.001, 0, 0)));
  EXPECT_FALSE(vpc::point_in_closed_mesh(box, Vec3(3, 3, 3)));
  EXPECT_TRUE(vpc::point_in_closed_mesh(box, Vec3(1, 1, 1)));      // a vertex
  EXPECT_TRUE(vpc::point_in_closed_mesh(box, Vec3(1, 0.3, -1)));   // an edge
  EXPECT_TRUE(vpc::point_in_closed_mesh(box, Vec3(0.2, 0.4, 1)));  // a face
  EXPECT_TRUE(vpc::point_in_closed_mesh(box, Vec3(0, 0, -1)));     // on a face's diagonal
}

// Two separate boxes in one mesh are two components; a single icosphere is one.
TEST(MeshContainment, OneVertexPerComponent) {
  vpc::TriangleMesh two = vpc::test::box_mesh(Vec3(1, 1, 1));
  const vpc::TriangleMesh other = vpc::test::box_mesh(Vec3(1, 1, 1), Vec3(5, 0, 0));
  for (const Vec3& v : other.vertices) two.vertices.push_back(v);
  for (const auto& t : other.triangles) two.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  two.vertices.push_back(Vec3(9, 9, 9));  // used by no triangle: not a component
  EXPECT_EQ(vpc::mesh_component_vertices(two), (std::vector<int>{0, 8}));
  EXPECT_EQ(vpc::mesh_component_vertices(vpc::test::icosphere_mesh(1, 1)), std::vector<int>{0});
  EXPECT_TRUE(vpc::point_in_closed_mesh(two, Vec3(5, 0.5, 0)));
  EXPECT_FALSE(vpc::point_in_closed_mesh(two, Vec3(2.5, 0, 0)));
}

}  // namespace
