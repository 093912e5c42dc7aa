/// @file
/// @brief Distances between posed FclLinkShapes (links and obstacles) through FCL 0.7: the exact
/// ground truth between the URDF's own shapes, and the convex-hull rows of the controller, with
/// witness points, the gradient and a broad phase for the minimum over many pairs.
///
/// What the distance is:
/// - Separated shapes: FCL's distance between the closest shapes (meshes: exact triangle
///   distances through the OBBRSS tree; primitives and hulls: libccd GJK to distance_tolerance),
///   with FCL's nearest points (world frame) and normal = (point_a - point_b) / distance.
/// - Contact, exact shapes: 0, in_contact. CONTAINMENT counts as contact: FCL's mesh distance is
///   surface to surface, positive for a closed mesh (or a primitive) wholly inside a closed mesh;
///   a probe point of each connected component of the inner shape is tested against the outer
///   mesh (point_in_closed_mesh()) first. Convex primitives overlapping or inside each other are
///   in contact through GJK itself. The points are then not a witness pair (FCL gives none for
///   overlaps): the probe point for containment, FCL's points otherwise; normal_defined = false.
/// - Contact with a hull on either side and a convex shape on the other (hull, box, cylinder,
///   sphere, capsule): the SIGNED distance, -(penetration depth), by the separating-axis test of
///   polytope_penetration.hpp (a cylinder as its circumscribed prism), with its witness points
///   and normal, which rows need to push out of an overlap. It is not FCL's EPA
///   (enable_signed_distance), which aborts the process on an assertion in libfcl 0.7.0.
///
/// The gradient: d(distance)/d(translation of a) = normal^T, and -normal^T for b (world frame);
/// for a point x moving with a body, the row of a distance is normal^T (J_a(point_a) -
/// J_b(point_b)) as for the segment distances of eq. (16).
///
/// Cost (one core): FCL's mesh-mesh distance takes 0.2-1 ms for two meshes of 450-1200 triangles
/// 2-30 cm apart, GJK between hulls of 70-220 vertices 2-4 us, the separating-axis test of two
/// overlapping hulls 0.15-2 ms. Hence the phases of
/// fcl_minimum_distance(): bounding spheres (broad), then the GJK distance of the meshes' hulls,
/// a lower bound (middle), then the exact distance of the few pairs still below the best.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <fcl/narrowphase/distance.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/fcl_shapes.hpp>
#include <vpc/geometry/mesh_containment.hpp>
#include <vpc/geometry/polytope_penetration.hpp>
#include <vpc/geometry/segment_distance.hpp>

namespace vpc {

/// @brief Distance between two posed links (their closest shapes).
struct FclShapeDistance {
  /// Metres: > 0 separated; 0 in contact (exact shapes); < 0 penetration (a hull and a convex
  /// shape). +infinity when no shape pair was measured (every one at or above the upper bound).
  double distance = std::numeric_limits<double>::infinity();
  Vec3 point_a = Vec3::Zero();  ///< closest point on link a, world frame (see the file comment).
  Vec3 point_b = Vec3::Zero();  ///< closest point on link b, world frame.
  Vec3 normal = Vec3::Zero();   ///< d(distance)/d(translation of a), unit; zero if undefined.
  bool normal_defined = false;  ///< false in contact of exact shapes, or at distance 0.
  bool in_contact = false;      ///< distance <= 0 (touching, overlapping or contained).
  Index shape_a = -1;           ///< index of the closest shape of a (-1: none measured).
  Index shape_b = -1;           ///< index of the closest shape of b.
};

namespace detail {

/// Whether a probe point of `inner` (world pose) lies inside the mesh `outer`; *where is it.
VPC_INLINE bool probe_inside(const FclShape& outer,
                             const Pose& world_T_outer,
                             const FclShape& inner,
                             const Pose& world_T_inner,
                             Vec3* where);

/// Whether a shape is convex and has a polytope or core for the separating-axis test.
inline bool sat_convex(const FclShape& s) { return s.kind != FclShapeKind::Mesh; }

/// Signed distance by the separating-axis test; `hull` is a Hull, `other` any sat_convex() shape.
VPC_INLINE PolytopeSignedDistance sat_distance(const FclShape& hull,
                                               const Pose& world_T_hull,
                                               const FclShape& other,
                                               const Pose& world_T_other);

/// Lower bound on the distance of two shapes, one of them a mesh, from the GJK distance of their
/// convex versions (a mesh's hull, the other shapes themselves): 0 when those overlap, or
/// -infinity when a hull overlaps (its signed distance may be negative).
VPC_INLINE double convex_bound(const FclShape& sa,
                               const Pose& wa,
                               const FclShape& sb,
                               const Pose& wb,
                               const FclShapesOptions& options);

/// One shape pair; +infinity unless below `upper` (FCL prunes its mesh traversals with it, and a
/// pair with a mesh is first bounded by convex_bound()).
VPC_INLINE FclShapeDistance shape_pair_distance(const FclShape& sa,
                                                const Pose& world_T_a,
                                                const FclShape& sb,
                                                const Pose& world_T_b,
                                                const FclShapesOptions& options,
                                                double upper);

/// Lower bound on the distance of two bounding spheres given in body frames.
inline double sphere_bound(const Pose& world_T_a,
                           const Vec3& ca,
                           double ra,
                           const Pose& world_T_b,
                           const Vec3& cb,
                           double rb) {
  return (world_T_a * ca - world_T_b * cb).norm() - ra - rb;
}

}  // namespace detail

/// @brief Lower bound on the distance of two posed links from their bounding spheres (the broad
/// phase): |c_a - c_b| - r_a - r_b.
inline double fcl_lower_bound(const FclLinkShapes& a,
                              const Pose& world_T_a,
                              const FclLinkShapes& b,
                              const Pose& world_T_b) {
  return detail::sphere_bound(world_T_a, a.bounding_center(), a.bounding_radius(), world_T_b,
                              b.bounding_center(), b.bounding_radius());
}

/// @brief Distance between two posed links: the minimum over their shape pairs, measured in
/// increasing order of their bounding spheres' lower bounds and stopped once that bound reaches
/// the best distance found (so the result is the exact minimum).
/// @param[in] a, b         the links (or obstacles).
/// @param[in] world_T_a    pose of a's body frame in the world (for an obstacle: pose_at(t)).
/// @param[in] world_T_b    pose of b's body frame.
/// @param[in] options      FCL options (distance_tolerance).
/// @param[in] upper_bound  only distances below it are measured (+inf: always); a result of
///                         +infinity with shape_a = -1 means none is below it.
/// @return see FclShapeDistance and the file comment.
/// @note Poses are not checked for finiteness (hot path: the simulator's ground truth).
VPC_INLINE FclShapeDistance
fcl_link_distance(const FclLinkShapes& a,
                  const Pose& world_T_a,
                  const FclLinkShapes& b,
                  const Pose& world_T_b,
                  const FclShapesOptions& options = {},
                  double upper_bound = std::numeric_limits<double>::infinity());

/// @brief Lower bound on the distance of two posed links from their shapes' convex versions
/// (the middle phase: a mesh's hull, GJK): the minimum over shape pairs of the larger of the
/// bounding-sphere and convex bounds; -infinity if hulls overlap.
VPC_INLINE double fcl_convex_lower_bound(const FclLinkShapes& a,
                                         const Pose& world_T_a,
                                         const FclLinkShapes& b,
                                         const Pose& world_T_b,
                                         const FclShapesOptions& options = {});

/// Two posed links (or a link and an obstacle) whose distance is wanted.
struct FclLinkPair {
  const FclLinkShapes* a = nullptr;   ///< first link (not null).
  Pose world_T_a = Pose::Identity();  ///< pose of its body frame.
  const FclLinkShapes* b = nullptr;   ///< second link (not null).
  Pose world_T_b = Pose::Identity();  ///< pose of its body frame.
};

/// Result of fcl_minimum_distance().
struct FclMinimumDistance {
  FclShapeDistance closest;  ///< the closest pair's distance (+infinity for no pair).
  Index pair = -1;           ///< its index in the list (-1: no pair).
  Index pairs_bounded = 0;   ///< pairs whose convex lower bound was computed (middle phase).
  Index pairs_measured = 0;  ///< pairs whose shapes were measured exactly.
};

/// @brief The smallest distance over many link pairs (the ground truth of a whole scene), exact,
/// best first: every pair enters a queue with its bounding-sphere lower bound; the pair of least
/// bound is taken out; a pair with a mesh whose bound is still the sphere's gets the convex
/// bound (fcl_convex_lower_bound()) and goes back; otherwise it is measured
/// (fcl_link_distance(), with the best distance so far as its upper bound). The search stops
/// when the least bound reaches the best distance (or 0, unless a hull may penetrate).
/// @param[in] pairs    the pairs (pointers not null).
/// @param[in] options  FCL options.
/// @return the closest pair and its distance, and how many pairs were bounded and measured.
/// @throws vpc::InvalidArgument if a pair has a null link.
VPC_INLINE FclMinimumDistance fcl_minimum_distance(const std::vector<FclLinkPair>& pairs,
                                                   const FclShapesOptions& options = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/fcl_shape_distance.hxx>
#endif
