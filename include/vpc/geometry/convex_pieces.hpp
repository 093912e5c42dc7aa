/// @file
/// @brief The convex pieces of an arm's URDF collision shapes, in their body frames, for the
/// exact distance rows of CollisionModel::Mixed (constraints/exact_rows.hpp).
///
/// One piece per `<collision>` element:
/// - a box: the convex hull of its 8 corners (fcl::Convex; the box itself, and a polytope for the
///   signed distance of an overlap, polytope_penetration.hpp);
/// - a cylinder: the hull of its circumscribed prism of FclShapesOptions::cylinder_sides sides
///   (0.48 % of the radius wider at most, for 32: GJK on a polytope converges in a few steps, where
///   libccd's on a curved shape takes up to 7 us to reach 1e-10 m, and an overlap has a signed
///   depth);
/// - a sphere: fcl::Sphere;
/// - a mesh: the convex hull of its vertices (it contains the mesh, so a distance to it is a lower
///   bound on the mesh's).
///
/// Each piece also carries a capsule that encloses it (fit_capsule() on its shape's point set):
/// the rows' lower bound per pair of pieces, 50 ns against the 1-4 us of a GJK call.
///
/// Each piece contains its shape, so the least distance over the pieces of two links is at most
/// the true distance between their shapes: the guarantee of the capsules, without their volume.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/capsule_fit.hpp>
#include <vpc/geometry/convex_hull.hpp>
#include <vpc/geometry/fcl_shapes.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// @brief One convex piece of a link: an FclLinkShapes of one convex shape, posed in the body
/// frame by body_T_piece.
///
/// Invariant: `shapes` has one shape (a hull, cylinder or sphere), in the piece frame; its
/// bounding sphere (body frame: center, radius) and `bound` (body frame) contain it.
struct ConvexPiece {
  std::string link;                      ///< the URDF link it belongs to (rules name it).
  Index body = -1;                       ///< the body frame it moves with (-1: the base).
  Pose body_T_piece = Pose::Identity();  ///< pose of the piece frame in the body frame.
  FclLinkShapes shapes;                  ///< the FCL geometry, piece frame.
  Vec3 center = Vec3::Zero();            ///< bounding sphere centre, body frame.
  double radius = 0.0;                   ///< bounding sphere radius, metres.
  Capsule bound;                         ///< an enclosing capsule, body frame.
};

namespace detail {

/// The piece of one collision shape of `link` (body frame: body_T_link * link_T_shape).
VPC_INLINE ConvexPiece make_convex_piece(const LinkCollision& link,
                                         const CollisionShape& s,
                                         const std::string& name,
                                         const FclShapesOptions& options);

}  // namespace detail

/// @brief The convex pieces of every link of `model` that has collision shapes, in chain order.
/// @param[in] model    the arm, with its links' collision shapes (ChainDescription::links).
/// @param[in] options  FCL options (cylinder_sides of the prisms used in overlaps).
/// @throws vpc::InvalidArgument naming the link and the shape if a shape is out of range (a
///         dimension, a null or empty mesh, a non-finite vertex).
VPC_INLINE std::vector<ConvexPiece> convex_pieces(const ArmModel<double>& model,
                                                  const FclShapesOptions& options = {});

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/convex_pieces.hxx>
#endif
