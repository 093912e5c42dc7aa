/// @file
/// @brief Whether a point lies inside a closed triangle mesh (ray-crossing parity), and one
/// vertex per connected component of a mesh: the containment test that completes FCL's
/// surface-to-surface mesh distances (a closed mesh wholly inside another one is in contact,
/// while FCL reports the positive distance between their surfaces).
///
/// Parity needs no consistent orientation of the triangles, only a closed mesh (every edge shared
/// by two triangles, TriangleMesh's invariant). A ray that passes within a relative 1e-9 of an
/// edge or a vertex is ambiguous and another fixed direction is tried; a point on the surface
/// (within 1e-12 of the mesh's size) is inside. Deterministic.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

namespace detail {

/// Outcome of one ray of the parity test.
enum class RayParity { Even, Odd, OnSurface, Ambiguous };

/// Crossings of the ray p + t d (t > 0) with the triangles, Möller–Trumbore.
VPC_INLINE RayParity ray_parity(const TriangleMesh& mesh,
                                const Vec3& p,
                                const Vec3& d,
                                double surface_tolerance);

}  // namespace detail

/// @brief Whether p is inside the closed mesh (or on its surface).
/// @param[in] mesh  a closed triangle mesh (TriangleMesh's invariant; not checked: O(1) only).
/// @param[in] p     the point, in the mesh's frame, metres.
/// @return true inside or on the surface; false outside. When every one of the fixed ray
///         directions is ambiguous (the point on an edge, in practice), true.
VPC_INLINE bool point_in_closed_mesh(const TriangleMesh& mesh, const Vec3& p);

/// @brief One vertex index of each connected component of a mesh (triangles that share a
/// vertex are connected), the smallest index of each, in increasing order. A closed mesh's
/// component lies wholly inside another closed surface it does not cross iff this vertex does.
/// @param[in] mesh  the mesh (indices in range: TriangleMesh's invariant).
/// @return the vertex indices; vertices used by no triangle are not components.
VPC_INLINE std::vector<int> mesh_component_vertices(const TriangleMesh& mesh);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/mesh_containment.hxx>
#endif
