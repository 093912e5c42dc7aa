/// @file
/// @brief Signed distance between OVERLAPPING convex polytopes (and between a polytope and a
/// segment or a point), by the separating-axis test: minus the penetration depth, with witness
/// points and the gradient. The distance rows of convex hulls need it to push out of an overlap.
///
/// Why native: FCL 0.7.0's signed distance (libccd's EPA, enable_signed_distance) aborts the
/// process on an assertion (`ComputeVisiblePatch: isOutsidePolytopeFace`) for some overlapping
/// convex polytopes (about 1 in 10^4 random overlaps of two rotated boxes given as fcl::Convex),
/// and its GST_INDEP solver has no signed distance for them. GJK (unsigned) still measures
/// separated pairs (fcl_shapes.hpp); this header takes over once they overlap.
///
/// Method. For a unit axis u (pointing from A to B), the separation along u is
/// s(u) = min_{y in B} u.y - max_{x in A} u.x. The penetration depth PD is the shortest translation
/// that separates the polytopes, and -PD = max over ALL unit u of s(u), attained at a face normal
/// of the Minkowski difference B - A: a face normal of A, of B, or the cross product of an edge of
/// A and an edge of B whose arcs cross on the Gauss map (Gregorius, "The Separating Axis Test
/// between Convex Polyhedra", GDC 2013). The maximum of s over those candidates, each evaluated
/// with the exact support of both polytopes, is therefore exactly -PD; adding candidates (both
/// signs of the axes of edges whose adjacency is unknown) never changes it. An edge axis is
/// oriented outward of A's edge, whose points (closest to B's edge) are then the witnesses. For
/// SEPARATED polytopes the same maximum is positive and a lower bound on the distance (exact when
/// the closest features are a face and a vertex), hence "valid when overlapping". The signed
/// distance max_k s_k is piecewise linear in the translations: its gradient with respect to a
/// translation of A is -u*.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/convex_hull.hpp>
#include <vpc/geometry/segment_distance.hpp>

namespace vpc {

/// A face plane of a polytope: normal . x <= offset inside, unit outward normal.
struct PolytopeFace {
  Vec3 normal = Vec3::UnitZ();  ///< unit outward normal.
  double offset = 0.0;          ///< normal . x on the face, metres.
};

/// An edge of a polytope with its two adjacent faces (face1 = -1 where the adjacency is unknown:
/// next to a zero-area triangle; such an edge is always a candidate axis).
struct PolytopeEdge {
  int v0 = 0, v1 = 0;          ///< vertex indices.
  int face0 = -1, face1 = -1;  ///< adjacent faces (indices into faces()).
};

/// @brief A convex polytope prepared for the separating-axis test: vertices, distinct face planes
/// (coplanar triangles merged) and the edges between distinct faces.
///
/// Invariant: built from a closed outward hull (convex_hull()); faces() are the distinct planes of
/// its triangles of non-zero area; edges() the hull's edges whose two faces differ (flat edges
/// between coplanar triangles are not edges).
class ConvexPolytope {
 public:
  /// An empty polytope (no vertex); measure nothing with it.
  ConvexPolytope() = default;

  /// @brief Prepares `hull`.
  /// @param[in] hull  a closed, outward-oriented convex hull (convex_hull()'s invariant).
  explicit ConvexPolytope(const ConvexHull& hull);

  /// Vertices, the hull's frame, metres.
  const std::vector<Vec3>& vertices() const { return vertices_; }
  /// Distinct face planes.
  const std::vector<PolytopeFace>& faces() const { return faces_; }
  /// Edges between distinct faces.
  const std::vector<PolytopeEdge>& edges() const { return edges_; }

 private:
  std::vector<Vec3> vertices_;
  std::vector<PolytopeFace> faces_;
  std::vector<PolytopeEdge> edges_;
};

/// @brief Result of the separating-axis test: see the file comment.
struct PolytopeSignedDistance {
  /// max_k s_k, metres: -(penetration depth) when the shapes overlap; a lower bound on the
  /// distance (> 0) when they are separated.
  double distance = -std::numeric_limits<double>::infinity();
  Vec3 point_a =
      Vec3::Zero();  ///< witness on A, world frame (point_b - point_a = -distance normal).
  Vec3 point_b = Vec3::Zero();  ///< witness on B, world frame.
  /// d(distance)/d(translation of A) = normal^T, unit, world frame (from B towards A; minus the
  /// axis u*); the gradient for a translation of B is -normal^T.
  Vec3 normal = Vec3::Zero();
};

namespace detail {

/// min and max of u . v over the points.
VPC_INLINE void support_range(const std::vector<Vec3>& points,
                              const Vec3& u,
                              double* lo,
                              double* hi);

/// The candidate axis u = (a1 - a0) x (b1 - b0) of an edge of A and an edge of B (or the
/// segment), oriented outward of A (u . outward > 0) when the edge's faces are known, both ways
/// otherwise. s(u) <= u . (b0 - a0) (b0 is in B, a0 in A), so the full supports are computed only
/// when that bound beats *best; the axis is kept, with the edges' closest points as witnesses, if
/// s(u) does.
VPC_INLINE void edge_axis(const Vec3& a0,
                          const Vec3& a1,
                          const Vec3& outward,
                          bool known,
                          const Vec3& b0,
                          const Vec3& b1,
                          const std::vector<Vec3>& va,
                          const std::vector<Vec3>& vb,
                          double* best,
                          Vec3* axis,
                          Vec3* p_a,
                          Vec3* p_b);

}  // namespace detail

/// @brief Signed distance of two convex polytopes by the separating-axis test (exact when they
/// overlap; see the file comment).
/// @param[in] a, b                 the polytopes (not empty), each in its own frame.
/// @param[in] world_T_a, world_T_b their poses.
/// @return distance, witness points and normal (world frame). Cost: O(F_a V_b + F_b V_a + E_a E_b
///         + K (V_a + V_b)) for K crossing edge pairs.
VPC_INLINE PolytopeSignedDistance polytope_signed_distance(const ConvexPolytope& a,
                                                           const Pose& world_T_a,
                                                           const ConvexPolytope& b,
                                                           const Pose& world_T_b);

/// @brief Signed distance of a convex polytope A and a segment [p0, p1] (a point if p0 == p1)
/// by the separating-axis test (exact when they overlap). Subtract a radius for a capsule or a
/// sphere: the surface witness is then point_b + radius * normal.
/// @param[in] a          the polytope (not empty), in its frame.
/// @param[in] world_T_a  its pose.
/// @param[in] p0, p1     ends of the segment, world frame, metres.
/// @return distance, witness points (point_b on the segment) and normal, world frame.
VPC_INLINE PolytopeSignedDistance polytope_segment_signed_distance(const ConvexPolytope& a,
                                                                   const Pose& world_T_a,
                                                                   const Vec3& p0,
                                                                   const Vec3& p1);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/polytope_penetration.hxx>
#endif
