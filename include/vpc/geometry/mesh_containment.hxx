/// @file
/// @brief The definitions of <vpc/geometry/mesh_containment.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/mesh_containment.hpp>

namespace vpc::detail {

VPC_INLINE RayParity ray_parity(const TriangleMesh& mesh,
                                const Vec3& p,
                                const Vec3& d,
                                double surface_tolerance) {
  constexpr double kEdge = 1e-9;  // barycentric margin of an edge or vertex hit
  int crossings = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 e1 = mesh.vertices[static_cast<std::size_t>(t[1])] - a;
    const Vec3 e2 = mesh.vertices[static_cast<std::size_t>(t[2])] - a;
    const Vec3 n = e1.cross(e2);
    const double area2 = n.norm();
    if (!(area2 > 0.0)) continue;  // a zero-area triangle bounds nothing
    const Vec3 s = p - a;
    const double height = n.dot(s) / area2;  // signed distance of p to the triangle's plane
    const Vec3 pvec = d.cross(e2);
    const double det = e1.dot(pvec);
    if (std::abs(det) <= 1e-12 * area2) {  // ray parallel to the plane
      if (std::abs(height) <= surface_tolerance) return RayParity::Ambiguous;
      continue;
    }
    const double inv = 1.0 / det;
    const double u = s.dot(pvec) * inv;
    if (u < -kEdge || u > 1.0 + kEdge) continue;
    const Vec3 qvec = s.cross(e1);
    const double v = d.dot(qvec) * inv;
    if (v < -kEdge || u + v > 1.0 + kEdge) continue;
    const double along = e2.dot(qvec) * inv;  // ray parameter of the hit (d is a unit vector)
    if (std::abs(height) <= surface_tolerance) return RayParity::OnSurface;
    if (along < 0.0) continue;
    if (u < kEdge || v < kEdge || u + v > 1.0 - kEdge) return RayParity::Ambiguous;
    ++crossings;
  }
  return crossings % 2 == 1 ? RayParity::Odd : RayParity::Even;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE bool point_in_closed_mesh(const TriangleMesh& mesh, const Vec3& p) {
  double size = 0.0;
  for (const Vec3& v : mesh.vertices) size = std::max(size, (v - mesh.vertices.front()).norm());
  const double tolerance = 1e-12 * std::max(size, 1e-300);
  // Fixed, "irrational" directions: no edge of a designed mesh is aligned with them.
  static const std::array<Vec3, 4> kDirections = {
      Vec3(0.5773502691, 0.3810249751, 0.7218989183).normalized(),
      Vec3(-0.2690598923, 0.9211019201, -0.2813357113).normalized(),
      Vec3(0.8154339223, -0.4312271801, -0.3862110019).normalized(),
      Vec3(-0.6180339887, -0.2360679775, 0.7500000001).normalized()};
  for (const Vec3& d : kDirections) {
    switch (detail::ray_parity(mesh, p, d, tolerance)) {
      case detail::RayParity::Odd:
      case detail::RayParity::OnSurface:
        return true;
      case detail::RayParity::Even:
        return false;
      case detail::RayParity::Ambiguous:
        break;
    }
  }
  return true;
}

VPC_INLINE std::vector<int> mesh_component_vertices(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) {
      parent[static_cast<std::size_t>(v)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
      v = parent[static_cast<std::size_t>(v)];
    }
    return v;
  };
  std::vector<bool> used(mesh.vertices.size(), false);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k)
      used[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])] = true;
    for (int k = 1; k < 3; ++k) {
      const int a = find(t[0]), b = find(t[static_cast<std::size_t>(k)]);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::vector<int> out;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (used[v] && find(static_cast<int>(v)) == static_cast<int>(v))
      out.push_back(static_cast<int>(v));
  }
  return out;
}

}  // namespace vpc
