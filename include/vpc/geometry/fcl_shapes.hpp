/// @file
/// @brief A link's collision shapes as FCL 0.7 geometry, built once and posed per query: the URDF's
/// own shapes (meshes as fcl::BVHModel<OBBRSS>, boxes, cylinders, spheres) for the exact ground
/// truth, a convex hull (fcl::Convex) for the controller's hull rows, or an obstacle. The queries
/// are in fcl_shape_distance.hpp.
///
/// Each shape also keeps what FCL lacks: a bounding sphere (broad phase), the points that reveal
/// containment in a mesh, and for convex shapes the polytope (or segment core) of the native
/// separating-axis test that measures hull penetrations (polytope_penetration.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/convex_hull.hpp>
#include <vpc/geometry/fcl_distance.hpp>
#include <vpc/geometry/mesh_containment.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/polytope_penetration.hpp>
#include <vpc/geometry/shape_points.hpp>

namespace vpc {

/// Kind of an FclShape.
enum class FclShapeKind {
  Box,       ///< fcl::Box; a polytope for hull penetrations.
  Cylinder,  ///< fcl::Cylinder (along z); its circumscribed prism for hull penetrations.
  Sphere,    ///< fcl::Sphere (radius >= 0 for obstacles); a point core.
  Capsule,   ///< fcl::Capsule (obstacles only, along z); a segment core.
  Mesh,      ///< fcl::BVHModel<OBBRSS> of a closed TriangleMesh; containment by parity.
  Hull,      ///< fcl::Convex of a ConvexHull; a polytope.
};

/// Options of the FCL shapes and their queries.
struct FclShapesOptions {
  /// libccd GJK stopping tolerance, metres (see FclDistanceOptions::distance_tolerance: 1e-12
  /// keeps the error of curved shapes near 1e-10 m).
  double distance_tolerance = 1e-12;
  /// Sides of the prism circumscribed about a cylinder, measured in its place when it overlaps a
  /// hull (>= 3): the depth is then over-estimated by at most r (1 / cos(pi / N) - 1).
  int cylinder_sides = 32;
};

/// @brief One shape of an FclLinkShapes.
///
/// Invariant: `geometry` matches `kind`; body_T_shape finite and rigid; the bounding sphere
/// (center, radius; body frame) contains the shape; `mesh` and `hull` are set iff kind == Mesh
/// (`hull` contains the mesh), `polytope`
/// iff kind is Box, Cylinder or Hull; `probes` (shape frame) holds a point of each connected
/// component of the shape.
struct FclShape {
  FclShapeKind kind = FclShapeKind::Box;                    ///< which fields below are used.
  std::shared_ptr<const fcl::CollisionGeometryd> geometry;  ///< FCL's geometry, shape frame.
  Pose body_T_shape = Pose::Identity();                     ///< shape frame in the body frame.
  Vec3 center = Vec3::Zero();                               ///< bounding sphere, body frame.
  double radius = 0.0;                                      ///< bounding sphere radius, m.
  std::shared_ptr<const TriangleMesh> mesh;                 ///< Mesh: for containment.
  /// Mesh: the convex hull of its vertices (fcl::Convex), whose GJK distance bounds the mesh's
  /// from below (the middle phase); null for the other kinds, which are convex themselves.
  std::shared_ptr<const fcl::CollisionGeometryd> hull;
  Vec3 mesh_lo = Vec3::Zero(), mesh_hi = Vec3::Zero();  ///< Mesh: bounding box, shape frame.
  std::vector<Vec3> probes;                             ///< containment probes, shape frame.
  std::shared_ptr<const ConvexPolytope> polytope;       ///< Box, Cylinder, Hull.
  double core_length = 0.0;  ///< Sphere (0), Capsule: core segment along z, metres.
  double core_radius = 0.0;  ///< Sphere, Capsule: radius about the core, metres.
};

/// @brief The collision shapes of one link (or one obstacle), in the frame of its body, as FCL
/// geometry built once; copies share the geometry (immutable).
///
/// Invariant: at least one shape; the bounding sphere (bounding_center(), bounding_radius(); body
/// frame) contains every shape's bounding sphere.
class FclLinkShapes {
 public:
  /// @brief The URDF's own shapes of a link (the exact ground truth).
  /// @param[in] link     the link: its body, body_T_link and shapes (each checked: dimensions,
  ///                     non-null, closed mesh with indices in range and finite vertices).
  /// @param[in] options  options (cylinder_sides for the prisms).
  /// @throws vpc::InvalidArgument naming the link and the shape if a shape is out of range, a
  ///         mesh is not closed (an edge not shared by exactly two triangles), or the link has no
  ///         shape.
  static FclLinkShapes from_collision(const LinkCollision& link,
                                      const FclShapesOptions& options = {});

  /// @brief One convex hull, given in the body frame (e.g. convex_hull() of the link's
  /// polyhedral_points()), for the controller's hull rows.
  /// @param[in] body_hull  the hull, body frame (convex_hull()'s invariant; sizes and indices
  ///                       checked).
  /// @param[in] body       the body it moves with (-1: the base).
  /// @param[in] name       label.
  /// @throws vpc::InvalidArgument if the hull has fewer than 4 vertices or no triangle, an index
  ///         is out of range or a vertex not finite.
  static FclLinkShapes from_hull(const ConvexHull& body_hull, Index body, std::string name);

  /// @brief An obstacle as a one-shape "link" in the obstacle's frame: pose it with
  /// Obstacle::pose_at(t). The FCL geometry is make_fcl_geometry()'s (a Sphere for spheres, radius
  /// 0 a point).
  /// @param[in] obstacle  the obstacle (checked with Obstacle::validate()).
  /// @param[in] options   options (cylinder_sides for the prism).
  /// @throws vpc::InvalidArgument as Obstacle::validate().
  static FclLinkShapes from_obstacle(const Obstacle& obstacle,
                                     const FclShapesOptions& options = {});

  /// Label: the URDF link name, the hull's or the obstacle's name.
  const std::string& name() const { return name_; }
  /// The body the shapes move with (-1: the base, or an obstacle).
  Index body() const { return body_; }
  /// The shapes.
  const std::vector<FclShape>& shapes() const { return shapes_; }
  /// Centre of a sphere containing every shape, body frame.
  const Vec3& bounding_center() const { return center_; }
  /// Radius of that sphere, metres.
  double bounding_radius() const { return radius_; }
  /// True if a shape is a hull (the only shapes whose distance can be negative).
  bool has_hull() const { return has_hull_; }

 private:
  FclLinkShapes(std::string name, Index body) : name_(std::move(name)), body_(body) {}

  static void check_options(const char* where, const FclShapesOptions& o);

  /// Adds a shape, with its bounding sphere moved to the body frame, and updates the link's.
  void add(FclShape shape);

  /// The fcl::Convex of a hull (its triangles as faces).
  static std::shared_ptr<const fcl::Convexd> make_convex(const ConvexHull& hull);

  /// Centre of the bounding box of the points and the largest distance to it.
  static void bounding_sphere(const std::vector<Vec3>& points, Vec3* center, double* radius);

  static void set_mesh(FclShape& shape, const std::shared_ptr<const TriangleMesh>& mesh);

  /// Throws unless every edge of the mesh is shared by exactly two triangles.
  static void check_closed(const char* where, const std::string& name, const TriangleMesh& m);

  static std::shared_ptr<const ConvexPolytope> box_polytope(const Vec3& half);

  static std::shared_ptr<const ConvexPolytope> prism_polytope(double r, double length, int sides);

  std::string name_;
  Index body_ = -1;
  std::vector<FclShape> shapes_;
  Vec3 center_ = Vec3::Zero();
  double radius_ = 0.0;
  bool has_hull_ = false;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/geometry/fcl_shapes.hxx>
#endif
