/// @file
/// @brief The definitions of <vpc/geometry/convex_pieces.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/convex_pieces.hpp>

namespace vpc::detail {

VPC_INLINE ConvexPiece make_convex_piece(const LinkCollision& link,
                                         const CollisionShape& s,
                                         const std::string& name,
                                         const FclShapesOptions& options) {
  const Pose body_T_shape = link.body_T_link * s.link_T_shape;
  // The bounding sphere and the enclosing capsule, body frame.
  const auto finish = [&](ConvexPiece p) {
    p.center = p.body_T_piece * p.shapes.bounding_center();
    p.radius = p.shapes.bounding_radius();
    PointSet points;
    append_shape_points(s, body_T_shape, name, points);
    p.bound = fit_capsule(points);
    return p;
  };
  const auto hull_piece = [&](const std::vector<Vec3>& shape_points) {
    std::vector<Vec3> body_points;
    body_points.reserve(shape_points.size());
    for (const Vec3& p : shape_points) body_points.push_back(body_T_shape * p);
    return finish(ConvexPiece{link.link, link.body, Pose::Identity(),
                              FclLinkShapes::from_hull(convex_hull(body_points), link.body, name),
                              Vec3::Zero(), 0.0, Capsule{}});
  };
  const auto primitive_piece = [&](Obstacle o) {
    o.name = name;
    return finish(ConvexPiece{link.link, link.body, body_T_shape,
                              FclLinkShapes::from_obstacle(o, options), Vec3::Zero(), 0.0,
                              Capsule{}});
  };
  switch (s.kind) {
    case ShapeKind::Box: {
      std::vector<Vec3> corners;
      for (int c = 0; c < 8; ++c) {
        corners.push_back(Vec3((c & 1) ? s.half_extents.x() : -s.half_extents.x(),
                               (c & 2) ? s.half_extents.y() : -s.half_extents.y(),
                               (c & 4) ? s.half_extents.z() : -s.half_extents.z()));
      }
      return hull_piece(corners);
    }
    case ShapeKind::Cylinder: {  // its circumscribed prism (PointSet of shape_points.hpp)
      PointSet prism;
      ShapePointOptions o;
      o.cylinder_sides = options.cylinder_sides;
      append_shape_points(s, Pose::Identity(), name, prism, o);
      return hull_piece(prism.points);
    }
    case ShapeKind::Sphere: {
      Obstacle o;
      o.shape = ObstacleShape::Sphere;
      o.radius = s.radius;
      return primitive_piece(o);
    }
    case ShapeKind::Mesh:
      break;
  }
  return hull_piece(s.mesh->vertices);
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE std::vector<ConvexPiece> convex_pieces(const ArmModel<double>& model,
                                                  const FclShapesOptions& options) {
  std::vector<ConvexPiece> out;
  for (const LinkCollision& link : model.chain().links) {
    for (std::size_t i = 0; i < link.shapes.size(); ++i) {
      const std::string name = "link '" + link.link + "': shapes[" + std::to_string(i) + "]";
      detail::check_collision_shape("convex_pieces", name, link.shapes[i]);
      out.push_back(detail::make_convex_piece(link, link.shapes[i], name, options));
    }
  }
  return out;
}

}  // namespace vpc
