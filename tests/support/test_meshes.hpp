/// @file
/// @brief Closed triangle meshes of known shapes, written programmatically for the geometry
/// tests: a box (8 vertices, 12 triangles) and an icosphere (the icosahedron subdivided), both
/// counter-clockwise seen from outside.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>

namespace vpc::test {

/// The closed mesh of the box of half sizes `half` centred at `center`.
inline TriangleMesh box_mesh(const Vec3& half, const Vec3& center = Vec3::Zero()) {
  TriangleMesh m;
  m.source = "box_mesh";
  for (int c = 0; c < 8; ++c) {
    m.vertices.push_back(center + Vec3((c & 1) ? half.x() : -half.x(),
                                       (c & 2) ? half.y() : -half.y(),
                                       (c & 4) ? half.z() : -half.z()));
  }
  // Faces as quads, counter-clockwise from outside: -z, +z, -y, +y, -x, +x.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// The icosphere of circumradius `radius` (every vertex on the sphere) centred at `center`:
/// the icosahedron with each triangle split in four `level` times (12, 42, 162 vertices).
inline TriangleMesh icosphere_mesh(double radius, int level, const Vec3& center = Vec3::Zero()) {
  const double t = 0.5 * (1.0 + std::sqrt(5.0));
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    const auto midpoint = [&](int a, int b) {
      const std::pair<int, int> key(std::min(a, b), std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]),
                ca = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], ab, ca});
      g.push_back({tri[1], bc, ab});
      g.push_back({tri[2], ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  TriangleMesh m;
  m.source = "icosphere_mesh";
  for (const Vec3& p : v) m.vertices.push_back(center + radius * p);
  m.triangles = f;
  return m;
}

/// A mesh as the shared, immutable pointer CollisionShape holds.
inline std::shared_ptr<const TriangleMesh> shared_mesh(TriangleMesh m) {
  return std::make_shared<const TriangleMesh>(std::move(m));
}

/// Volume of a closed mesh (signed: positive when its triangles are counter-clockwise from
/// outside), by the divergence theorem.
inline double mesh_volume(const TriangleMesh& m) {
  double six_v = 0.0;
  for (const auto& t : m.triangles) {
    six_v += m.vertices[static_cast<std::size_t>(t[0])].dot(
        m.vertices[static_cast<std::size_t>(t[1])].cross(
            m.vertices[static_cast<std::size_t>(t[2])]));
  }
  return six_v / 6.0;
}

}  // namespace vpc::test
