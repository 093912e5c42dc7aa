/// @file
/// @brief The capsules the distance rows keep apart, built from an arm's model: the paper's
/// segments, or capsules fitted to enclose the URDF's collision shapes of each link.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include <vpc/core/error.hpp>
#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/geometry/segment_distance.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

namespace detail {

/// A point of a shape with the radius around it that an enclosing capsule must also contain.
struct BallPoint {
  Vec3 p;
  double radius;
};

/// Points whose enclosing capsule encloses the shape (body frame): a box's corners, a sphere's
/// centre with its radius, the vertices of polygons circumscribed about a cylinder's rims, a
/// mesh's vertices (a capsule is convex: it contains a solid iff it contains its vertices).
inline void append_shape_points(const CollisionShape& shape,
                                const Pose& body_T_shape,
                                std::vector<BallPoint>& out) {
  constexpr int kRimSides = 32;
  constexpr double kPi = 3.14159265358979323846;
  switch (shape.kind) {
    case ShapeKind::Box:
      for (int k = 0; k < 8; ++k) {
        const Vec3 c((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
        out.push_back({body_T_shape * c.cwiseProduct(shape.half_extents), 0.0});
      }
      break;
    case ShapeKind::Sphere:
      out.push_back({body_T_shape.translation(), shape.radius});
      break;
    case ShapeKind::Cylinder: {
      const double r = shape.radius / std::cos(kPi / kRimSides);  // circumscribed polygon
      for (int k = 0; k < kRimSides; ++k) {
        const double a = 2.0 * kPi * k / kRimSides;
        for (const double z : {-0.5 * shape.length, 0.5 * shape.length}) {
          out.push_back({body_T_shape * Vec3(r * std::cos(a), r * std::sin(a), z), 0.0});
        }
      }
      break;
    }
    case ShapeKind::Mesh:
      if (shape.mesh) {
        for (const Vec3& v : shape.mesh->vertices) out.push_back({body_T_shape * v, 0.0});
      }
      break;
  }
}

/// @brief An enclosing capsule of the points: the principal axis through their centroid, the
/// ends at the extreme projections, the radius the largest distance to that segment (every point
/// inside by construction).
inline void enclosing_capsule(const std::vector<BallPoint>& pts, Vec3* a, Vec3* b, double* r) {
  Vec3 mean = Vec3::Zero();
  for (const BallPoint& p : pts) mean += p.p;
  mean /= static_cast<double>(pts.size());
  Mat3 C = Mat3::Zero();
  for (const BallPoint& p : pts) C += (p.p - mean) * (p.p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(C);
  const Vec3 axis = eig.eigenvectors().col(2);
  double lo = 0.0, hi = 0.0;
  for (const BallPoint& p : pts) {
    const double s = axis.dot(p.p - mean);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  // The ends move in by the radius the caps give, then the radius covers every point.
  double radius = 0.0;
  for (const BallPoint& p : pts) {
    const Vec3 d = p.p - mean;
    radius = std::max(radius, (d - axis.dot(d) * axis).norm() + p.radius);
  }
  lo = std::min(lo + radius, 0.5 * (lo + hi));
  hi = std::max(hi - radius, lo);
  *a = mean + lo * axis;
  *b = mean + hi * axis;
  double reach = 0.0;
  for (const BallPoint& p : pts) {
    reach = std::max(reach, point_segment_distance(p.p, *a, *b).distance + p.radius);
  }
  *r = reach;
}

}  // namespace detail

/// @brief The capsules of `model` that the distance rows keep apart.
/// @param[in] model         the arm, with its links' collision shapes (ChainDescription::links).
/// @param[in] kind          CollisionModel::PaperSegments: the paper's segments; Capsules: per
///                          URDF link with `<collision>` shapes, a capsule that encloses them all,
///                          in its body frame; the bodies none of whose links has a shape keep
///                          their paper segments.
/// @param[in] paper_radius  radius of the paper's segments, metres (finite, >= 0).
/// @throws vpc::InvalidArgument for a bad radius.
inline LinkGeometry<double> link_capsules(const ArmModel<double>& model,
                                          CollisionModel kind,
                                          double paper_radius) {
  if (kind == CollisionModel::PaperSegments) return LinkGeometry<double>(model, paper_radius);
  LinkGeometry<double> out = LinkGeometry<double>::empty(model);
  std::vector<char> shaped(static_cast<std::size_t>(model.dof() + 1), 0);  // per body, base first
  std::vector<detail::BallPoint> points;
  for (const LinkCollision& link : model.chain().links) {
    if (link.shapes.empty()) continue;
    points.clear();
    for (const CollisionShape& shape : link.shapes) {
      detail::append_shape_points(shape, link.body_T_link * shape.link_T_shape, points);
    }
    if (points.empty()) continue;
    Vec3 a, b;
    double r = 0.0;
    detail::enclosing_capsule(points, &a, &b, &r);
    out.add_capsule(link.link, link.body, a, b, r);
    shaped[static_cast<std::size_t>(link.body + 1)] = 1;
  }
  for (Index body = 0; body < model.dof(); ++body) {
    if (!shaped[static_cast<std::size_t>(body + 1)])
      out.add_paper_segments(model, body, paper_radius);
  }
  return out;
}

}  // namespace vpc
