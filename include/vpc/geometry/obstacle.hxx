/// @file
/// @brief The definitions of <vpc/geometry/obstacle.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/obstacle.hpp>

namespace vpc {

VPC_INLINE Pose Obstacle::pose_at(double t) const {
  if (!motion) return base_T_obstacle;
  VPC_CHECK(std::isfinite(t), "Obstacle::pose_at",
            "obstacle '" + name + "': t = " + detail::to_text(t) + "; expected a finite time in s");
  const Pose pose = motion(t);
  VPC_CHECK(pose.matrix().allFinite(), "Obstacle::pose_at",
            "obstacle '" + name + "': motion(t = " + detail::to_text(t) +
                ") is not finite; expected a finite rigid transform (check the motion "
                "function)");
  return pose;
}

VPC_INLINE void Obstacle::validate(const char* where) const {
  const std::string prefix = "obstacle '" + name + "' (" + to_string(shape) + "): ";
  check_pose(where, base_T_obstacle, prefix);
  switch (shape) {
    case ObstacleShape::Sphere:
      check_dimension(where, (prefix + "radius").c_str(), radius, true);
      break;
    case ObstacleShape::Box:
      check_dimension(where, (prefix + "half_extents.x").c_str(), half_extents.x(), false);
      check_dimension(where, (prefix + "half_extents.y").c_str(), half_extents.y(), false);
      check_dimension(where, (prefix + "half_extents.z").c_str(), half_extents.z(), false);
      break;
    case ObstacleShape::Cylinder:
      check_dimension(where, (prefix + "radius").c_str(), radius, false);
      check_dimension(where, (prefix + "length").c_str(), length, false);
      break;
    case ObstacleShape::Capsule:
      check_dimension(where, (prefix + "radius").c_str(), radius, false);
      check_dimension(where, (prefix + "length").c_str(), length, true);
      break;
  }
}

VPC_INLINE Obstacle Obstacle::sphere(const Vec3& base_center, double radius, std::string name) {
  check_finite_vector("Obstacle::sphere", "center", base_center);
  check_dimension("Obstacle::sphere", "radius", radius, true);
  Obstacle o;
  o.name = std::move(name);
  o.shape = ObstacleShape::Sphere;
  o.radius = radius;
  o.base_T_obstacle.translation() = base_center;
  return o;
}

VPC_INLINE Obstacle Obstacle::box(const Pose& base_T_box,
                                  const Vec3& half_extents,
                                  std::string name) {
  check_pose("Obstacle::box", base_T_box);
  check_dimension("Obstacle::box", "half_extents.x", half_extents.x(), false);
  check_dimension("Obstacle::box", "half_extents.y", half_extents.y(), false);
  check_dimension("Obstacle::box", "half_extents.z", half_extents.z(), false);
  Obstacle o;
  o.name = std::move(name);
  o.shape = ObstacleShape::Box;
  o.half_extents = half_extents;
  o.base_T_obstacle = base_T_box;
  return o;
}

VPC_INLINE Obstacle Obstacle::cylinder(const Pose& base_T_cylinder,
                                       double radius,
                                       double length,
                                       std::string name) {
  check_pose("Obstacle::cylinder", base_T_cylinder);
  check_dimension("Obstacle::cylinder", "radius", radius, false);
  check_dimension("Obstacle::cylinder", "length", length, false);
  Obstacle o;
  o.name = std::move(name);
  o.shape = ObstacleShape::Cylinder;
  o.radius = radius;
  o.length = length;
  o.base_T_obstacle = base_T_cylinder;
  return o;
}

VPC_INLINE Obstacle Obstacle::capsule(const Pose& base_T_capsule,
                                      double radius,
                                      double length,
                                      std::string name) {
  check_pose("Obstacle::capsule", base_T_capsule);
  check_dimension("Obstacle::capsule", "radius", radius, false);
  check_dimension("Obstacle::capsule", "length", length, true);
  Obstacle o;
  o.name = std::move(name);
  o.shape = ObstacleShape::Capsule;
  o.radius = radius;
  o.length = length;
  o.base_T_obstacle = base_T_capsule;
  return o;
}

VPC_INLINE Obstacle Obstacle::with_motion(std::function<Pose(double)> base_T_obstacle_of_t) const {
  VPC_CHECK(static_cast<bool>(base_T_obstacle_of_t), "Obstacle::with_motion",
            "motion is empty; expected a callable returning base_T_obstacle(t)");
  Obstacle o = *this;
  o.motion = std::move(base_T_obstacle_of_t);
  return o;
}

VPC_INLINE void Obstacle::check_dimension(const char* where,
                                          const char* field,
                                          double value,
                                          bool zero_ok) {
  VPC_CHECK(std::isfinite(value) && (zero_ok ? value >= 0.0 : value > 0.0), where,
            std::string(field) + " = " + detail::to_text(value) + "; expected a finite value " +
                (zero_ok ? ">= 0 m" : "> 0 m"));
}

VPC_INLINE void Obstacle::check_finite_vector(const char* where, const char* field, const Vec3& v) {
  VPC_CHECK(v.allFinite(), where,
            std::string(field) + " = " + detail::vector_text(v) +
                "; expected finite coordinates in metres (base frame)");
}

VPC_INLINE void Obstacle::check_pose(const char* where,
                                     const Pose& pose,
                                     const std::string& prefix) {
  VPC_CHECK(pose.matrix().allFinite(), where,
            prefix + "base_T_obstacle is not finite; expected a finite rigid transform");
  const double orthonormality =
      (pose.linear().transpose() * pose.linear() - Mat3::Identity()).cwiseAbs().maxCoeff();
  VPC_CHECK(orthonormality <= 1e-6 && pose.linear().determinant() > 0.0, where,
            prefix + "base_T_obstacle rotation is not a rotation (|R^T R - I| = " +
                detail::to_text(orthonormality) +
                "); expected an orthonormal R with det R = +1 (build it from a quaternion or "
                "an angle-axis)");
}

VPC_INLINE const char* to_string(ObstacleShape shape) {
  switch (shape) {
    case ObstacleShape::Sphere:
      return "sphere";
    case ObstacleShape::Box:
      return "box";
    case ObstacleShape::Cylinder:
      return "cylinder";
    case ObstacleShape::Capsule:
      return "capsule";
  }
  return "unknown";
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE void check_radius(const char* where, const char* field, double radius) {
  VPC_CHECK(std::isfinite(radius) && radius >= 0.0, where,
            std::string(field) + " = " + to_text(radius) +
                "; expected a finite radius >= 0 m (0 for a bare segment or a point)");
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE LinkObstacleDistance capsule_sphere_distance(const Vec3& a0,
                                                        const Vec3& a1,
                                                        double link_radius,
                                                        const Vec3& base_center,
                                                        double sphere_radius) {
  detail::check_radius("capsule_sphere_distance", "link_radius", link_radius);
  detail::check_radius("capsule_sphere_distance", "sphere_radius", sphere_radius);
  const PointSegmentDistance<double> ps = point_segment_distance(base_center, a0, a1);
  LinkObstacleDistance out;
  out.t = ps.t;
  out.link_p = ps.closest;
  out.distance = ps.distance - sphere_radius - link_radius;
  // d|link_p - c|/d(link_p) is the outward radial direction, inside the sphere as well.
  out.normal_defined = distance_normal(out.link_p, base_center, &out.normal);
  out.obstacle_p = base_center + sphere_radius * out.normal;
  return out;
}

VPC_INLINE LinkObstacleDistance capsule_sphere_distance(
    const Vec3& a0, const Vec3& a1, double link_radius, const Obstacle& sphere, double t) {
  VPC_CHECK(sphere.shape == ObstacleShape::Sphere, "capsule_sphere_distance",
            "obstacle '" + sphere.name + "' is a " + to_string(sphere.shape) +
                "; expected a sphere (other shapes need vpc/geometry/fcl_distance.hpp)");
  return capsule_sphere_distance(a0, a1, link_radius, sphere.pose_at(t).translation(),
                                 sphere.radius);
}

}  // namespace vpc
