/// @file
/// @brief The definitions of <vpc/geometry/fcl_shapes.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/fcl_shapes.hpp>

namespace vpc {

VPC_INLINE FclLinkShapes FclLinkShapes::from_collision(const LinkCollision& link,
                                                       const FclShapesOptions& options) {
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

VPC_INLINE FclLinkShapes FclLinkShapes::from_hull(const ConvexHull& body_hull,
                                                  Index body,
                                                  std::string name) {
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

VPC_INLINE FclLinkShapes FclLinkShapes::from_obstacle(const Obstacle& obstacle,
                                                      const FclShapesOptions& options) {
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

VPC_INLINE void FclLinkShapes::check_options(const char* where, const FclShapesOptions& o) {
  VPC_CHECK(std::isfinite(o.distance_tolerance) && o.distance_tolerance > 0.0, where,
            "options.distance_tolerance = " + detail::to_text(o.distance_tolerance) +
                "; expected a finite value > 0 m (1e-12 by default)");
  VPC_CHECK(
      o.cylinder_sides >= 3, where,
      "options.cylinder_sides = " + std::to_string(o.cylinder_sides) + "; expected at least 3");
}

VPC_INLINE void FclLinkShapes::add(FclShape shape) {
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

VPC_INLINE std::shared_ptr<const fcl::Convexd> FclLinkShapes::make_convex(const ConvexHull& hull) {
  auto vertices =
      std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<const fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()),
                                              faces);
}

VPC_INLINE void FclLinkShapes::bounding_sphere(const std::vector<Vec3>& points,
                                               Vec3* center,
                                               double* radius) {
  Vec3 lo = points.front(), hi = lo;
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  *center = 0.5 * (lo + hi);
  *radius = 0.0;
  for (const Vec3& p : points) *radius = std::max(*radius, (p - *center).norm());
}

VPC_INLINE void FclLinkShapes::set_mesh(FclShape& shape,
                                        const std::shared_ptr<const TriangleMesh>& mesh) {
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

VPC_INLINE void FclLinkShapes::check_closed(const char* where,
                                            const std::string& name,
                                            const TriangleMesh& m) {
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

VPC_INLINE std::shared_ptr<const ConvexPolytope> FclLinkShapes::box_polytope(const Vec3& half) {
  std::vector<Vec3> corners;
  for (int c = 0; c < 8; ++c) {
    corners.push_back(Vec3((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                           (c & 4) ? half.z() : -half.z()));
  }
  return std::make_shared<const ConvexPolytope>(convex_hull(corners));
}

VPC_INLINE std::shared_ptr<const ConvexPolytope> FclLinkShapes::prism_polytope(double r,
                                                                               double length,
                                                                               int sides) {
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

}  // namespace vpc
