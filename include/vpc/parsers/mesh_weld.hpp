/// @file
/// @brief Turns a triangle soup into a TriangleMesh (internal): merges coincident vertices, drops
/// the triangles that merging makes degenerate, and checks that the mesh is closed.
///
/// Plain Eigen and the standard library: read_mesh_file() (parsers/mesh_file.hpp) feeds it the
/// triangles assimp read, already in metres in the shape frame.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>

namespace vpc::detail {

/// Vertices closer than this fraction of the mesh's bounding-box diagonal are one vertex (1 um on
/// a 1 m part): the same corner written twice, or reached through two node transforms that
/// differ by float rounding.
inline constexpr double kWeldRelativeTolerance = 1e-6;

/// @brief Merges the corners of `corners` (three per triangle, finite) into a TriangleMesh.
/// @param[in] source   file name, for the result and the messages.
/// @param[in] corners  3 T points: triangle t is corners[3t], [3t+1], [3t+2].
/// @throws vpc::ModelError naming `source` if no triangle is left once coincident vertices are
///         merged (an empty or flat-to-a-point mesh), or if the mesh is not closed: some edge is
///         not shared by exactly two triangles.
VPC_INLINE TriangleMesh weld_triangles(const std::string& source, const std::vector<Vec3>& corners);

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/parsers/mesh_weld.hxx>
#endif
