/// @file
/// @brief Obstacles of the shared workspace (spheres, boxes, cylinders, capsules, possibly moving),
/// and the native, FCL-free distance between a link capsule and a sphere obstacle.
///
/// The paper's obstacle is a point (Fig. 13, 16: a sphere of radius 0 here). Boxes, cylinders and
/// capsules are measured by FCL in vpc/geometry/fcl_distance.hpp (FCL is included only by the
/// geometry/fcl_*.hpp headers); this header describes them without FCL.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/segment_distance.hpp>

namespace vpc {

/// Shape of an Obstacle. Every shape is centred on the origin of its frame.
enum class ObstacleShape {
  Sphere,    ///< `radius` (>= 0; 0 is the paper's point obstacle).
  Box,       ///< `half_extents` along the local x, y, z axes (each > 0).
  Cylinder,  ///< `radius` (> 0) and total `length` (> 0) along the local z axis.
  Capsule,   ///< `radius` (> 0) and `length` (>= 0) of its axis segment along local z, caps
             ///< excluded.
};

/// Human-readable name of an ObstacleShape.
VPC_INLINE const char* to_string(ObstacleShape shape);

/// @brief A convex obstacle of the workspace, possibly moving, in the common base frame of the
/// arms.
///
/// Invariant when built by the factories: the dimensions of `shape` are finite and in the ranges
/// of ObstacleShape, the other dimensions are 0, and base_T_obstacle is a finite rigid transform.
/// `motion`, when set, gives base_T_obstacle at time t (seconds, the controller's clock) and
/// replaces the static pose; the controller evaluates it at the times of its prediction horizon.
struct Obstacle {
  std::string name;                             ///< label used in the distance set and logs.
  ObstacleShape shape = ObstacleShape::Sphere;  ///< which of the dimensions below are used.
  double radius = 0.0;                          ///< sphere, cylinder, capsule radius, metres.
  Vec3 half_extents = Vec3::Zero();             ///< box half sizes along local x, y, z, metres.
  double length = 0.0;                          ///< cylinder or capsule-axis length along z, m.
  Pose base_T_obstacle = Pose::Identity();      ///< static pose of the obstacle frame in the base.
  std::function<Pose(double)> motion;           ///< optional base_T_obstacle(t); empty = static.

  /// @brief Pose of the obstacle frame in the base frame at time t: motion(t) if set, else the
  /// static base_T_obstacle.
  /// @param[in] t  time, seconds (finite when the obstacle moves).
  /// @throws vpc::InvalidArgument if the obstacle moves and t is not finite, or motion(t) returns
  ///         a non-finite pose (checked on every call: 16 comparisons).
  Pose pose_at(double t) const;

  /// @brief Checks what the factories guarantee, for an Obstacle whose fields were set by hand:
  /// the dimensions of its shape in range, a finite rigid base_T_obstacle.
  /// @param[in] where  the public function, for the message.
  /// @throws vpc::InvalidArgument naming the bad field and its expected range.
  void validate(const char* where) const;

  /// @brief A sphere (radius 0: a point obstacle, as in the paper).
  /// @param[in] base_center  centre in the base frame, metres (finite).
  /// @param[in] radius       radius, metres, finite and >= 0.
  /// @param[in] name         label.
  /// @throws vpc::InvalidArgument naming the bad field and its expected range.
  static Obstacle sphere(const Vec3& base_center, double radius, std::string name = "sphere");

  /// @brief A box centred on the origin of base_T_box, with the given half sizes along its axes.
  /// @param[in] base_T_box    pose of the box frame in the base frame (finite rigid transform).
  /// @param[in] half_extents  half sizes along local x, y, z, metres, each finite and > 0.
  /// @param[in] name          label.
  /// @throws vpc::InvalidArgument naming the bad field and its expected range.
  static Obstacle box(const Pose& base_T_box, const Vec3& half_extents, std::string name = "box");

  /// @brief A cylinder centred on the origin of base_T_cylinder, axis along its local z.
  /// @param[in] base_T_cylinder  pose of the cylinder frame in the base frame.
  /// @param[in] radius           radius, metres, finite and > 0.
  /// @param[in] length           total length along z, metres, finite and > 0.
  /// @param[in] name             label.
  /// @throws vpc::InvalidArgument naming the bad field and its expected range.
  static Obstacle cylinder(const Pose& base_T_cylinder,
                           double radius,
                           double length,
                           std::string name = "cylinder");

  /// @brief A capsule: the points within `radius` of the segment from (0, 0, -length/2) to
  /// (0, 0, length/2) of the frame base_T_capsule (the FCL convention).
  /// @param[in] base_T_capsule  pose of the capsule frame in the base frame.
  /// @param[in] radius          radius, metres, finite and > 0.
  /// @param[in] length          length of the axis segment, metres, finite and >= 0.
  /// @param[in] name            label.
  /// @throws vpc::InvalidArgument naming the bad field and its expected range.
  static Obstacle capsule(const Pose& base_T_capsule,
                          double radius,
                          double length,
                          std::string name = "capsule");

  /// @brief A copy of this obstacle that moves: pose_at(t) = base_T_obstacle_of_t(t).
  /// @param[in] base_T_obstacle_of_t  pose of the obstacle frame in the base at time t; must be
  ///                                   callable (non-empty).
  /// @throws vpc::InvalidArgument if the function is empty.
  Obstacle with_motion(std::function<Pose(double)> base_T_obstacle_of_t) const;

 private:
  static void check_dimension(const char* where, const char* field, double value, bool zero_ok);
  static void check_finite_vector(const char* where, const char* field, const Vec3& v);
  static void check_pose(const char* where, const Pose& pose, const std::string& prefix = "");
};

namespace detail {
/// Radius check of the distance functions: finite and >= 0 metres. O(1).
VPC_INLINE void check_radius(const char* where, const char* field, double radius);
}  // namespace detail

/// @brief Distance between a link (a capsule: a segment with a radius) and an obstacle, with the
/// closest points in the base frame and the derivative of the distance.
///
/// Invariant: `distance` = |link_p - obstacle_p| - link_radius while the link axis is outside the
/// obstacle; negative distances mean overlap. When the axis itself enters the obstacle, distance =
/// -(penetration depth) - link_radius, and obstacle_p is the surface point that the axis must reach
/// to leave (for boxes and cylinders, FCL's EPA estimate).
struct LinkObstacleDistance {
  double distance = 0.0;           ///< signed surface-to-surface distance, metres.
  double t = 0.0;                  ///< parameter of link_p on the link segment, in [0, 1].
  Vec3 link_p = Vec3::Zero();      ///< closest point on the link *axis*, base frame.
  Vec3 obstacle_p = Vec3::Zero();  ///< closest point on the obstacle surface, base frame.
  /// d(distance)/d(link_p) = normal^T (the obstacle held still), so that the gradient with respect
  /// to the link ends is [(1 - t) normal^T, t normal^T]. A unit vector from obstacle_p to link_p
  /// outside, the opposite way inside; for an axis deep in a box or cylinder whose deepest point
  /// sits where two faces are equally near, the (non-unit) combination of the two face normals
  /// that is the derivative there. Zero when undefined (axis on the surface, on a cylinder axis,
  /// or through the centre of a sphere).
  Vec3 normal = Vec3::Zero();
  bool normal_defined = false;  ///< false when `normal` is undefined and set to zero.
};

/// @brief Native (FCL-free) distance between a link capsule and a sphere: the closed-form
/// point–segment distance minus both radii.
/// @param[in] a0, a1         ends of the link axis, base frame, metres.
/// @param[in] link_radius    radius of the link capsule, metres (>= 0, 0 = a bare segment).
/// @param[in] base_center    centre of the sphere, base frame, metres.
/// @param[in] sphere_radius  radius of the sphere, metres (>= 0, 0 = the paper's point obstacle).
/// @return the signed distance, closest points and normal; see LinkObstacleDistance. Non-finite
///         ends or centre give a non-finite distance (hot path: not scanned, no exception).
/// @throws vpc::InvalidArgument if a radius is negative or not finite (O(1) checks).
/// @note Paper Fig. 13 and 16: distance of the right arm links to the point obstacle.
VPC_INLINE LinkObstacleDistance capsule_sphere_distance(const Vec3& a0,
                                                        const Vec3& a1,
                                                        double link_radius,
                                                        const Vec3& base_center,
                                                        double sphere_radius);

/// @brief Native distance between a link capsule and a sphere Obstacle at time t.
/// @param[in] a0, a1       ends of the link axis, base frame, metres.
/// @param[in] link_radius  radius of the link capsule, metres.
/// @param[in] sphere       an obstacle of shape Sphere.
/// @param[in] t            time at which the obstacle pose is evaluated, seconds.
/// @throws vpc::InvalidArgument if the obstacle is not a sphere (use capsule_obstacle_distance()
///         of vpc/geometry/fcl_distance.hpp for the other shapes), for a bad radius, or as
///         Obstacle::pose_at().
VPC_INLINE LinkObstacleDistance capsule_sphere_distance(
    const Vec3& a0, const Vec3& a1, double link_radius, const Obstacle& sphere, double t = 0.0);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/obstacle.hxx>
#endif
