/// @file
/// @brief A link's collision shapes (core/shape.hpp) as a set of points with a radius each, in
/// the link's body frame: the one enumeration from which both the enclosing capsules
/// (capsule_fit.hpp) and the convex hulls (convex_hull.hpp) are built.
///
/// The enumeration is exact for enclosure by a convex set K (a capsule, a hull): K contains the
/// shape if it contains every ball B(points[i], radii[i]) of the set.
/// - mesh → its vertices (radius 0): a convex set contains a mesh iff it contains its vertices;
/// - box → its 8 corners (radius 0);
/// - sphere → its centre with the sphere's radius;
/// - cylinder → the vertices of the two regular N-gons CIRCUMSCRIBED about its rim circles
///   (vertex radius r / cos(pi / N)): the prism they span contains the cylinder, so a convex set
///   containing them contains the cylinder. N = ShapePointOptions::cylinder_sides; the prism is
///   r (1 / cos(pi / N) - 1) wider than the cylinder at most (0.48 % of r for N = 32).
///
/// polyhedral_points() replaces each ball by the vertices of a polyhedron circumscribed about it
/// (a geodesic sphere), for the hull, which takes points only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// @brief A union of balls: points[i] with radius radii[i] (0: the point itself), one frame.
///
/// Invariant (checked by validate_point_set()): points.size() == radii.size(); every coordinate
/// finite; every radius finite and >= 0.
struct PointSet {
  std::vector<Vec3> points;   ///< centres, metres.
  std::vector<double> radii;  ///< radius of each point, metres (0 for vertices).
  /// Per point, the shape it comes from: fit_capsules() never splits one shape between two
  /// capsules, since a capsule that encloses a solid's vertices encloses the solid, but two that
  /// share them need not (a cylinder's rims in two capsules leave its middle out). Empty: each
  /// point is a piece of its own.
  std::vector<int> pieces;

  /// Appends point p with radius `radius` (0 by default), a piece of its own.
  void add(const Vec3& p, double radius = 0.0) { add_to_piece(p, radius, new_piece()); }
  /// Appends point p with radius `radius` to piece `piece` (an id from new_piece()).
  void add_to_piece(const Vec3& p, double radius, int piece);
  /// A new piece id.
  int new_piece();
  /// The piece of point i.
  int piece(std::size_t i) const { return pieces.empty() ? static_cast<int>(i) : pieces[i]; }
  /// Appends every ball of `other`, its pieces kept apart from this set's.
  void append(const PointSet& other);
  /// Number of balls.
  std::size_t size() const { return points.size(); }
  /// True when there is no ball.
  bool empty() const { return points.empty(); }

 private:
  // Gives every point a piece id where none was given (points and radii filled by hand).
  void own_pieces() {
    for (std::size_t i = pieces.size(); i < points.size(); ++i)
      pieces.push_back(static_cast<int>(i));
  }
};

/// Options of the enumeration.
struct ShapePointOptions {
  /// Sides N of the polygon circumscribed about each rim circle of a cylinder (>= 3).
  int cylinder_sides = 32;
};

/// @brief Checks the invariant of PointSet, and that it is not empty.
/// @param[in] where  the public function, for the message.
/// @param[in] set    the set.
/// @throws vpc::InvalidArgument naming the first bad element ("points[3] = (nan, 0, 0)",
///         "radii[2] = -1"), or a size mismatch, or an empty set.
VPC_INLINE void validate_point_set(const char* where, const PointSet& set);

namespace detail {

/// Checks one collision shape (the reader guarantees this; shapes may also be filled by hand).
VPC_INLINE void check_collision_shape(const char* where,
                                      const std::string& name,
                                      const CollisionShape& s);

/// Unit directions of the frequency-2 geodesic sphere (the icosahedron with each face split in
/// four, 42 vertices), and its 80 triangles, counter-clockwise seen from outside.
struct GeodesicSphere {
  std::vector<Vec3> directions;
  std::vector<std::array<int, 3>> triangles;
  double inradius = 0.0;  ///< smallest distance from the centre to a triangle's plane.
};

VPC_INLINE GeodesicSphere make_geodesic_sphere();

}  // namespace detail

/// @brief The frequency-2 geodesic sphere of unit circumradius (42 directions, 80 triangles),
/// built once; polyhedral_points() scales it by 1 / inradius to circumscribe a ball.
inline const detail::GeodesicSphere& geodesic_sphere() {
  static const detail::GeodesicSphere g = detail::make_geodesic_sphere();
  return g;
}

/// @brief Appends the point set of one collision shape, expressed in a frame F.
/// @param[in]  shape           the shape (its dimensions are checked).
/// @param[in]  frame_T_shape   pose of the shape frame in F (e.g. body_T_link * link_T_shape).
/// @param[in]  name            label of the shape for messages ("link 'forearm': shapes[0]").
/// @param[out] out             the set the balls are appended to.
/// @param[in]  options         enumeration options.
/// @throws vpc::InvalidArgument if a dimension of the shape is out of range, its mesh is null or
///         empty or has a bad index or a non-finite vertex, or options.cylinder_sides < 3.
VPC_INLINE void append_shape_points(const CollisionShape& shape,
                                    const Pose& frame_T_shape,
                                    const std::string& name,
                                    PointSet& out,
                                    const ShapePointOptions& options = {});

/// @brief Appends the point set of every shape of a link, in the link's body frame (the frame of
/// joint `link.body`, or the base): body_T_link * link_T_shape maps each shape.
/// @param[in]  link     the link and its shapes (a link without shapes appends nothing).
/// @param[out] out      the set the balls are appended to.
/// @param[in]  options  enumeration options.
/// @throws vpc::InvalidArgument as append_shape_points(), naming the link and the shape index,
///         or if body_T_link is not finite.
VPC_INLINE void append_link_points(const LinkCollision& link,
                                   PointSet& out,
                                   const ShapePointOptions& options = {});

/// @brief The point set of a link's shapes in its body frame (see append_link_points()).
/// @param[in] link     the link.
/// @param[in] options  enumeration options.
/// @return the balls; empty for a link without shapes.
VPC_INLINE PointSet link_points(const LinkCollision& link, const ShapePointOptions& options = {});

/// @brief Points whose convex hull contains every ball of `set`: the points of radius 0 as they
/// are, each ball of radius r > 0 replaced by the 42 vertices of a geodesic sphere scaled to
/// circumradius r / geodesic_sphere().inradius, whose hull contains the ball (and lies within
/// r (1 / inradius - 1) = 7.05 % of r of it).
/// @param[in] set  the balls (validated).
/// @return the points, same frame.
/// @throws vpc::InvalidArgument as validate_point_set().
VPC_INLINE std::vector<Vec3> polyhedral_points(const PointSet& set);

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/shape_points.hxx>
#endif
