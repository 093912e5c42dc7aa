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
                                      const FclShapesOptions& options = {}) {
    constexpr const char* kWhere = "FclLinkShapes::from_collision";
    check_options(kWhere, options);
    VPC_CHECK(!link.shapes.empty(), kWhere,
              "link '" + link.link + "' has no shape; expected at least one <collision>");
    VPC_CHECK(link.body_T_link.matrix().allFinite(), kWhere,
              "link '" + link.link + "': body_T_link is not finite; expected a rigid transform");
    FclLinkShapes out(link.link, link.body);
    for (std::size_t i = 0; i < link.shapes.size(); ++i) {
      const CollisionShape& s = link.shapes[i];
      const std::string name = "link '" + link.link + "': shapes[" + std::to_string(i) + "]";
      detail::check_collision_shape(kWhere, name, s);
      FclShape shape;
      shape.body_T_shape = link.body_T_link * s.link_T_shape;
      switch (s.kind) {
        case ShapeKind::Box:
          shape.kind = FclShapeKind::Box;
          shape.geometry = std::make_shared<const fcl::Boxd>(2.0 * s.half_extents);
          shape.radius = s.half_extents.norm();
          shape.polytope = box_polytope(s.half_extents);
          break;
        case ShapeKind::Cylinder:
          shape.kind = FclShapeKind::Cylinder;
          shape.geometry = std::make_shared<const fcl::Cylinderd>(s.radius, s.length);
          shape.radius = std::hypot(s.radius, 0.5 * s.length);
          shape.polytope = prism_polytope(s.radius, s.length, options.cylinder_sides);
          break;
        case ShapeKind::Sphere:
          shape.kind = FclShapeKind::Sphere;
          shape.geometry = std::make_shared<const fcl::Sphered>(s.radius);
          shape.radius = s.radius;
          shape.core_radius = s.radius;
          break;
        case ShapeKind::Mesh:
          check_closed(kWhere, name, *s.mesh);
          set_mesh(shape, s.mesh);
          break;
      }
      if (shape.probes.empty()) shape.probes.push_back(Vec3::Zero());
      out.add(std::move(shape));
    }
    return out;
  }

  /// @brief One convex hull, given in the body frame (e.g. convex_hull() of the link's
  /// polyhedral_points()), for the controller's hull rows.
  /// @param[in] body_hull  the hull, body frame (convex_hull()'s invariant; sizes and indices
  ///                       checked).
  /// @param[in] body       the body it moves with (-1: the base).
  /// @param[in] name       label.
  /// @throws vpc::InvalidArgument if the hull has fewer than 4 vertices or no triangle, an index
  ///         is out of range or a vertex not finite.
  static FclLinkShapes from_hull(const ConvexHull& body_hull, Index body, std::string name) {
    constexpr const char* kWhere = "FclLinkShapes::from_hull";
    VPC_CHECK(body_hull.vertices.size() >= 4 && body_hull.triangles.size() >= 4, kWhere,
              "hull '" + name + "' has " + std::to_string(body_hull.vertices.size()) +
                  " vertices and " + std::to_string(body_hull.triangles.size()) +
                  " triangles; expected a closed convex hull (convex_hull())");
    TriangleMesh as_mesh;
    as_mesh.source = "hull '" + name + "'";
    as_mesh.vertices = body_hull.vertices;
    as_mesh.triangles = body_hull.triangles;
    CollisionShape as_shape;  // the hull's checks are a mesh's
    as_shape.kind = ShapeKind::Mesh;
    as_shape.mesh = std::make_shared<const TriangleMesh>(std::move(as_mesh));
    detail::check_collision_shape(kWhere, "hull '" + name + "'", as_shape);
    FclLinkShapes out(std::move(name), body);
    FclShape shape;
    shape.kind = FclShapeKind::Hull;
    shape.geometry = make_convex(body_hull);
    bounding_sphere(body_hull.vertices, &shape.center, &shape.radius);
    shape.probes.push_back(body_hull.vertices.front());
    shape.polytope = std::make_shared<const ConvexPolytope>(body_hull);
    out.add(std::move(shape));
    return out;
  }

  /// @brief An obstacle as a one-shape "link" in the obstacle's frame: pose it with
  /// Obstacle::pose_at(t). The FCL geometry is make_fcl_geometry()'s (a Sphere for spheres, radius
  /// 0 a point).
  /// @param[in] obstacle  the obstacle (checked with Obstacle::validate()).
  /// @param[in] options   options (cylinder_sides for the prism).
  /// @throws vpc::InvalidArgument as Obstacle::validate().
  static FclLinkShapes from_obstacle(const Obstacle& obstacle,
                                     const FclShapesOptions& options = {}) {
    check_options("FclLinkShapes::from_obstacle", options);
    obstacle.validate("FclLinkShapes::from_obstacle");
    FclLinkShapes out(obstacle.name, -1);
    FclShape shape;
    shape.geometry = detail::make_fcl_geometry(obstacle);
    shape.probes.push_back(Vec3::Zero());
    switch (obstacle.shape) {
      case ObstacleShape::Sphere:
        shape.kind = FclShapeKind::Sphere;
        shape.geometry = std::make_shared<const fcl::Sphered>(obstacle.radius);
        shape.radius = shape.core_radius = obstacle.radius;
        break;
      case ObstacleShape::Box:
        shape.kind = FclShapeKind::Box;
        shape.radius = obstacle.half_extents.norm();
        shape.polytope = box_polytope(obstacle.half_extents);
        break;
      case ObstacleShape::Cylinder:
        shape.kind = FclShapeKind::Cylinder;
        shape.radius = std::hypot(obstacle.radius, 0.5 * obstacle.length);
        shape.polytope = prism_polytope(obstacle.radius, obstacle.length, options.cylinder_sides);
        break;
      case ObstacleShape::Capsule:
        shape.kind = FclShapeKind::Capsule;
        shape.radius = obstacle.radius + 0.5 * obstacle.length;
        shape.core_radius = obstacle.radius;
        shape.core_length = obstacle.length;
        break;
    }
    out.add(std::move(shape));
    return out;
  }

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

  static void check_options(const char* where, const FclShapesOptions& o) {
    VPC_CHECK(std::isfinite(o.distance_tolerance) && o.distance_tolerance > 0.0, where,
              "options.distance_tolerance = " + detail::to_text(o.distance_tolerance) +
                  "; expected a finite value > 0 m (1e-12 by default)");
    VPC_CHECK(
        o.cylinder_sides >= 3, where,
        "options.cylinder_sides = " + std::to_string(o.cylinder_sides) + "; expected at least 3");
  }

  /// Adds a shape, with its bounding sphere moved to the body frame, and updates the link's.
  void add(FclShape shape) {
    shape.center = shape.body_T_shape * shape.center;
    has_hull_ = has_hull_ || shape.kind == FclShapeKind::Hull;
    shapes_.push_back(std::move(shape));
    Vec3 lo = shapes_.front().center, hi = lo;
    for (const FclShape& s : shapes_) {
      lo = lo.cwiseMin(s.center - Vec3::Constant(s.radius));
      hi = hi.cwiseMax(s.center + Vec3::Constant(s.radius));
    }
    center_ = 0.5 * (lo + hi);
    radius_ = 0.0;
    for (const FclShape& s : shapes_)
      radius_ = std::max(radius_, (s.center - center_).norm() + s.radius);
  }

  /// The fcl::Convex of a hull (its triangles as faces).
  static std::shared_ptr<const fcl::Convexd> make_convex(const ConvexHull& hull) {
    auto vertices =
        std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    return std::make_shared<const fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()),
                                                faces);
  }

  /// Centre of the bounding box of the points and the largest distance to it.
  static void bounding_sphere(const std::vector<Vec3>& points, Vec3* center, double* radius) {
    Vec3 lo = points.front(), hi = lo;
    for (const Vec3& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    *center = 0.5 * (lo + hi);
    *radius = 0.0;
    for (const Vec3& p : points) *radius = std::max(*radius, (p - *center).norm());
  }

  static void set_mesh(FclShape& shape, const std::shared_ptr<const TriangleMesh>& mesh) {
    shape.kind = FclShapeKind::Mesh;
    shape.mesh = mesh;
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Vector3d> vertices(mesh->vertices.begin(), mesh->vertices.end());
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(mesh->triangles.size());
    for (const auto& t : mesh->triangles) {
      triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                             static_cast<std::size_t>(t[2]));
    }
    model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
    model->addSubModel(vertices, triangles);
    model->endModel();
    shape.geometry = model;
    shape.mesh_lo = shape.mesh_hi = mesh->vertices.front();
    for (const Vec3& v : mesh->vertices) {
      shape.mesh_lo = shape.mesh_lo.cwiseMin(v);
      shape.mesh_hi = shape.mesh_hi.cwiseMax(v);
    }
    bounding_sphere(mesh->vertices, &shape.center, &shape.radius);
    shape.hull = make_convex(convex_hull(mesh->vertices));
    for (const int v : mesh_component_vertices(*mesh)) {
      shape.probes.push_back(mesh->vertices[static_cast<std::size_t>(v)]);
    }
  }

  /// Throws unless every edge of the mesh is shared by exactly two triangles.
  static void check_closed(const char* where, const std::string& name, const TriangleMesh& m) {
    std::map<std::pair<int, int>, int> uses;
    for (const auto& t : m.triangles) {
      for (std::size_t k = 0; k < 3; ++k) {
        const int i = t[k], j = t[(k + 1) % 3];
        ++uses[{std::min(i, j), std::max(i, j)}];
      }
    }
    for (const auto& [edge, count] : uses) {
      VPC_CHECK(count == 2, where,
                name + " (mesh): mesh '" + m.source + "' is not closed: edge (" +
                    std::to_string(edge.first) + ", " + std::to_string(edge.second) +
                    ") is shared by " + std::to_string(count) +
                    " triangle(s); expected 2 (a closed surface, for containment)");
    }
  }

  static std::shared_ptr<const ConvexPolytope> box_polytope(const Vec3& half) {
    std::vector<Vec3> corners;
    for (int c = 0; c < 8; ++c) {
      corners.push_back(Vec3((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                             (c & 4) ? half.z() : -half.z()));
    }
    return std::make_shared<const ConvexPolytope>(convex_hull(corners));
  }

  static std::shared_ptr<const ConvexPolytope> prism_polytope(double r, double length, int sides) {
    CollisionShape c;
    c.kind = ShapeKind::Cylinder;
    c.radius = r;
    c.length = length;
    PointSet points;
    ShapePointOptions o;
    o.cylinder_sides = sides;
    append_shape_points(c, Pose::Identity(), "cylinder", points, o);
    return std::make_shared<const ConvexPolytope>(convex_hull(points.points));
  }

  std::string name_;
  Index body_ = -1;
  std::vector<FclShape> shapes_;
  Vec3 center_ = Vec3::Zero();
  double radius_ = 0.0;
  bool has_hull_ = false;
};

}  // namespace vpc
