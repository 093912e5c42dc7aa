/// @file
/// @brief Distances between link capsules and box, cylinder and capsule obstacles through FCL 0.7,
/// and FCL's capsule–capsule distance for cross-checking segment_segment_distance(). FCL is
/// included only by the geometry/fcl_*.hpp headers (the URDF's own shapes: fcl_shapes.hpp).
///
/// FCL 0.7.0 behaviour this wrapper relies on or works around (each checked by
/// tests/geometry/test_fcl_distance.cpp):
/// - Capsule–capsule is closed form (detail::capsuleCapsuleDistance) with both solver types, but
///   only with enable_signed_distance = false: the signed path goes to the generic GJK/EPA.
/// - Segment–box with GST_INDEP is wrong by centimetres; GST_LIBCCD is exact there, hence the
///   default solver.
/// - libccd's GJK stops when one iteration improves by less than distance_tolerance, which is not
///   a bound on the error: against a cylinder, 1e-6 gives errors of 3e-4 m, 1e-12 gives 2e-10 m.
/// - A zero-length Capsule makes libccd's GJK return wrong distances (1.66 for 1.5): a point-like
///   link is sent as a Sphere of radius 0 (closed-form sphere–box and sphere–cylinder), except
///   against capsules, whose closed form handles zero length.
/// - Without enable_signed_distance, overlapping shapes return -1 and zero nearest points. The
///   signed path (libccd EPA) is not an option: the Debian libfcl 0.7.0 is built with assertions
///   and aborts the process (`ComputeVisiblePatch: Assertion isOutsidePolytopeFace failed`) on
///   segment-vs-box overlaps. A link axis entering a box or cylinder is measured natively instead
///   (signed distance of the deepest point of the axis, exact point–box/cylinder formulas).
/// - Nearly parallel capsules: FCL's normal-equation form loses accuracy below ~1e-6 rad (errors
///   of ~1e-8 m at 1e-10 rad), where segment_segment_distance() stays at rounding level.
/// - A DistanceResult keeps the minimum over calls: reusing one returns stale distances, so each
///   query uses a fresh one.
/// - Nearest points are in the world frame (the frame of the transforms passed) in 0.7.0 for
///   every pair used here, both solvers. But libccd's witness point on a box (or cylinder) is
///   wrong by up to 0.11 m for a segment parallel to a face (2.5% of such queries), while the
///   distance and the point on the segment are right: the surface point is recomputed exactly
///   from FCL's point on the axis (point–box/cylinder closed forms), and checked against FCL's
///   distance (a native search takes over if they disagree).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>

namespace vpc {

/// Options of the FCL queries, in the style of fcl::DistanceRequest.
struct FclDistanceOptions {
  /// Narrow-phase solver. GST_LIBCCD: GST_INDEP errs by centimetres on segment–box in FCL 0.7.0.
  fcl::GJKSolverType solver = fcl::GST_LIBCCD;
  /// GJK stopping tolerance (per-iteration improvement), metres. 1e-12 gives about 2e-10 m of
  /// error against cylinders (FCL's default 1e-6 gives 3e-4 m); boxes are exact either way.
  double distance_tolerance = 1e-12;
  /// Links shorter than this (metres) are sent to FCL as a point at a0 (see the file comment).
  double point_link_length = 1e-10;
};

/// Raw result of an FCL capsule–capsule query: points on the capsule *surfaces*, world frame.
struct FclCapsuleDistance {
  double distance = 0.0;          ///< FCL's distance, segment distance - ra - rb (signed).
  Vec3 nearest_a = Vec3::Zero();  ///< FCL's nearest point on capsule a.
  Vec3 nearest_b = Vec3::Zero();  ///< FCL's nearest point on capsule b.
};

namespace detail {

/// Frame of an FCL capsule whose axis is the segment a0 → a1: origin at the midpoint, z along the
/// segment (FCL capsules and cylinders are centred, along local z).
VPC_INLINE fcl::Transform3d fcl_segment_frame(const Vec3& a0, const Vec3& a1, double* length);

/// One FCL query with a fresh result (FCL keeps the minimum over calls on a reused result).
VPC_INLINE double fcl_query(const fcl::CollisionGeometryd& g1,
                            const fcl::Transform3d& tf1,
                            const fcl::CollisionGeometryd& g2,
                            const fcl::Transform3d& tf2,
                            const FclDistanceOptions& options,
                            bool signed_distance,
                            Vec3* p1,
                            Vec3* p2);

/// The FCL shape of an obstacle (null for spheres, which are measured natively).
VPC_INLINE std::shared_ptr<const fcl::CollisionGeometryd> make_fcl_geometry(const Obstacle& o);

/// Signed distance from a point of the obstacle frame to the surface of a box or cylinder, with
/// the nearest surface point and the outward normal (the gradient), obstacle frame.
/// @return false when the normal is not unique (a point on the axis of a cylinder, nearest to
///         its side); a valid direction is still written.
VPC_INLINE bool box_cylinder_signed_distance(
    const Obstacle& o, const Vec3& p, double* sd, Vec3* surface_p, Vec3* normal);

/// The link result at parameter u of the axis: exact signed distance of that axis point to a box
/// or cylinder, nearest surface point and normal, in the base frame.
VPC_INLINE LinkObstacleDistance box_cylinder_result(const Obstacle& o,
                                                    const Pose& base_T_obstacle,
                                                    const Vec3& a0,
                                                    const Vec3& a1,
                                                    double link_radius,
                                                    double u);

/// Parameter of the closest axis point to a box or cylinder that the axis does not enter, from
/// FCL's estimate: the signed distance along the axis is convex and C1 there, so its minimisers are
/// where its slope changes sign. First a bisection in +-1e-4 around the estimate (libccd leaves
/// ~1e-10 m of error on curved cylinders, visible in finite-difference gradients); when that
/// bracket does not hold the sign change, the whole set of minimisers is bracketed and its middle
/// returned, which is deterministic for a link parallel to a face (as segment_segment_distance()
/// returns the middle of a parallel overlap).
VPC_INLINE double separated_axis_parameter(
    const Obstacle& o, const Pose& base_T_obstacle, const Vec3& a0, const Vec3& a1, double u);

/// Native distance from a link axis to a box or cylinder, overlapping or not: the signed distance
/// of the axis point that minimises it (a convex function along the segment: golden-section
/// search). Where the minimum is flat (an axis parallel to a face inside the obstacle), the middle
/// of the flat part is returned, whose normal is the gradient of the minimum. Continuous at 0.
VPC_INLINE LinkObstacleDistance native_axis_distance(const Obstacle& o,
                                                     const Pose& base_T_obstacle,
                                                     const Vec3& a0,
                                                     const Vec3& a1,
                                                     double link_radius);

}  // namespace detail

/// @brief FCL's distance between two capsules given by their axis segments and radii, for the
/// cross-check of segment_segment_distance(). Closed form in FCL 0.7 (both solver types) because
/// the request is unsigned.
/// @param[in] a0, a1  axis of capsule a, metres.
/// @param[in] ra      its radius, metres (>= 0).
/// @param[in] b0, b1  axis of capsule b, metres.
/// @param[in] rb      its radius, metres (>= 0).
/// @param[in] solver  FCL solver type; both give the closed form for this pair.
/// @return FCL's signed distance and its nearest points on the two surfaces (world frame).
/// @throws vpc::InvalidArgument if an end is not finite or a radius is negative or not finite.
VPC_INLINE FclCapsuleDistance
fcl_capsule_capsule_distance(const Vec3& a0,
                             const Vec3& a1,
                             double ra,
                             const Vec3& b0,
                             const Vec3& b1,
                             double rb,
                             fcl::GJKSolverType solver = fcl::GST_LIBCCD);

/// @brief An Obstacle with its FCL geometry built once, for repeated distance queries.
///
/// Invariant: the geometry matches obstacle().shape and dimensions; spheres have none and are
/// measured natively. Copies share the (immutable) geometry.
class FclObstacle {
 public:
  /// @param[in] obstacle  the obstacle (checked again with Obstacle::validate(), for obstacles
  ///                      filled in by hand).
  /// @param[in] options   FCL query options.
  /// @throws vpc::InvalidArgument if the obstacle's dimensions or pose are out of range, or the
  ///         options are (tolerance not > 0 and finite, point_link_length < 0).
  explicit FclObstacle(Obstacle obstacle, FclDistanceOptions options = {});

  /// The obstacle description.
  const Obstacle& obstacle() const { return obstacle_; }
  /// The query options.
  const FclDistanceOptions& options() const { return options_; }

  /// @brief Distance from a link capsule to this obstacle at time t.
  /// @param[in] a0, a1       ends of the link axis, base frame, metres.
  /// @param[in] link_radius  radius of the link capsule, metres (>= 0).
  /// @param[in] t            time at which the obstacle pose is evaluated, seconds.
  /// @return signed distance, closest point on the link axis and on the obstacle surface, normal;
  ///         see LinkObstacleDistance. Spheres use capsule_sphere_distance() (no FCL); a link axis
  ///         that enters a box or cylinder is measured natively (deepest point of the axis).
  ///         Non-finite ends give a NaN distance with normal_defined = false (FCL is not called
  ///         with them).
  /// @throws vpc::InvalidArgument if link_radius is negative or not finite, or as
  ///         Obstacle::pose_at() (O(1) checks).
  /// @note FCL allocates a few bytes per query for its libccd shape wrappers (boxes, cylinders).
  LinkObstacleDistance distance(const Vec3& a0,
                                const Vec3& a1,
                                double link_radius,
                                double t = 0.0) const;

 private:
  static Obstacle validated(Obstacle obstacle) {
    obstacle.validate("FclObstacle");
    return obstacle;
  }

  Obstacle obstacle_;
  FclDistanceOptions options_;
  std::shared_ptr<const fcl::CollisionGeometryd> geometry_;
};

/// @brief Distance from a link capsule to an obstacle of any shape at time t (spheres natively,
/// the other shapes through FCL). Builds the FCL geometry on each call: use FclObstacle to reuse
/// it.
/// @param[in] a0, a1       ends of the link axis, base frame, metres.
/// @param[in] link_radius  radius of the link capsule, metres (>= 0).
/// @param[in] obstacle     the obstacle.
/// @param[in] t            time at which the obstacle pose is evaluated, seconds.
/// @param[in] options      FCL query options.
/// @return see LinkObstacleDistance.
VPC_INLINE LinkObstacleDistance capsule_obstacle_distance(const Vec3& a0,
                                                          const Vec3& a1,
                                                          double link_radius,
                                                          const Obstacle& obstacle,
                                                          double t = 0.0,
                                                          const FclDistanceOptions& options = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/fcl_distance.hxx>
#endif
