/// @file
/// @brief The collision shapes of a robot's links as its URDF describes them: plain data (Eigen
/// and the standard library only), shared by the URDF reader, the controller's collision model
/// and the exact ground truth.
///
/// A link's shapes are given in the link's own frame (the URDF's `<collision><origin>`), and the
/// link is attached to one *body* of the arm: the frame of the last variable joint of the chain
/// that moves it (ArmData::base_T_joint[body]), or the arm's base frame (body = -1) for the base
/// link and the links fixed to it.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// ROS package name -> its folder, to resolve `package://NAME/path` mesh names.
using PackageMap = std::map<std::string, std::string>;

/// Kind of a CollisionShape, as the URDF's `<geometry>` names it.
enum class ShapeKind {
  Box,       ///< `half_extents` along the shape frame's x, y, z (each > 0).
  Cylinder,  ///< `radius` (> 0) and total `length` (> 0) along the shape frame's z axis.
  Sphere,    ///< `radius` (> 0).
  Mesh,      ///< `mesh`: a closed triangle mesh in the shape frame (scaled).
};

/// Human-readable name of a ShapeKind ("box", "cylinder", "sphere", "mesh").
VPC_INLINE const char* to_string(ShapeKind kind);

/// @brief A closed triangle mesh, as read from a mesh file (STL, OBJ, DAE).
///
/// Invariants (checked by the reader): at least one triangle; every index in [0, vertices);
/// coincident vertices merged; every edge shared by exactly two triangles (closed, so that the
/// mesh bounds a volume); coordinates finite, in metres, in the shape frame with the URDF's
/// `scale` applied.
struct TriangleMesh {
  std::string source;                         ///< the file it was read from (for messages).
  std::vector<Vec3> vertices;                 ///< vertex positions, metres, shape frame.
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices, counter-clockwise seen from
                                              ///< outside where the file orients them so.
};

/// @brief One `<collision>` element of a link: a shape and its pose in the link frame.
///
/// Invariant: the dimensions of `kind` are finite and in range, the others are 0 (or null);
/// link_T_shape is a finite rigid transform.
struct CollisionShape {
  ShapeKind kind = ShapeKind::Box;           ///< which fields below are used.
  Vec3 half_extents = Vec3::Zero();          ///< Box: half sizes, metres.
  double radius = 0.0;                       ///< Cylinder, Sphere: radius, metres.
  double length = 0.0;                       ///< Cylinder: total length along z, metres.
  std::shared_ptr<const TriangleMesh> mesh;  ///< Mesh: the loaded mesh (shared, immutable).
  Pose link_T_shape = Pose::Identity();      ///< the element's `<origin>`.
};

/// @brief One URDF link that moves with the arm (or with its base), with its collision shapes.
///
/// Invariant: -1 <= body < dof of the chain; body_T_link is a finite rigid transform. `shapes`
/// is empty for a link without `<collision>`.
struct LinkCollision {
  std::string link;                     ///< URDF link name.
  Index body = -1;                      ///< last variable joint moving it; -1: the base.
  Pose body_T_link = Pose::Identity();  ///< body frame (joint `body` after its motion, or
                                        ///< the base link's frame) to the link frame.
  std::vector<CollisionShape> shapes;   ///< its `<collision>` elements, in file order.
};

/// @brief A pair of links of one robot that is never checked for self-collision (an SRDF's
/// `<disable_collisions link1="..." link2="..." reason="..."/>`).
struct DisabledPair {
  std::string link1;   ///< a URDF link name.
  std::string link2;   ///< another URDF link name of the same robot.
  std::string reason;  ///< why: "Adjacent", "Always" (in contact at every sampled configuration),
                       ///< "Never" (at none), "User", or free text.
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/core/shape.hxx>
#endif
