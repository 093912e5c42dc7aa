/// @file
/// @brief The definitions of <vpc/geometry/fcl_distance.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/fcl_distance.hpp>

namespace vpc {

VPC_INLINE FclObstacle::FclObstacle(Obstacle obstacle, FclDistanceOptions options)
    : obstacle_(validated(std::move(obstacle))),
      options_(options),
      geometry_(detail::make_fcl_geometry(obstacle_)) {
  VPC_CHECK(std::isfinite(options_.distance_tolerance) && options_.distance_tolerance > 0.0,
            "FclObstacle",
            "options.distance_tolerance = " + detail::to_text(options_.distance_tolerance) +
                "; expected a finite value > 0 m (1e-12 by default)");
  VPC_CHECK(std::isfinite(options_.point_link_length) && options_.point_link_length >= 0.0,
            "FclObstacle",
            "options.point_link_length = " + detail::to_text(options_.point_link_length) +
                "; expected a finite value >= 0 m (1e-10 by default)");
}

VPC_INLINE LinkObstacleDistance FclObstacle::distance(const Vec3& a0,
                                                      const Vec3& a1,
                                                      double link_radius,
                                                      double t) const {
  if (obstacle_.shape == ObstacleShape::Sphere) {
    return capsule_sphere_distance(a0, a1, link_radius, obstacle_, t);
  }
  detail::check_radius("FclObstacle::distance", "link_radius", link_radius);
  const Pose base_T_obstacle = obstacle_.pose_at(t);
  if (!a0.allFinite() || !a1.allFinite()) {
    LinkObstacleDistance out;
    out.distance = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  const fcl::Transform3d tf_obstacle(base_T_obstacle.matrix());
  double length = 0.0;
  const fcl::Transform3d base_T_link = detail::fcl_segment_frame(a0, a1, &length);
  Vec3 p_link, p_obstacle;
  double axis_distance = 0.0;
  // Capsule obstacles keep the zero-length capsule: the closed form handles it (and is signed),
  // while FCL's sphere–capsule returns -1 when the point is inside.
  const bool as_point =
      length <= options_.point_link_length && obstacle_.shape != ObstacleShape::Capsule;
  if (as_point) {
    fcl::Transform3d base_T_point = fcl::Transform3d::Identity();
    base_T_point.translation() = a0;
    const fcl::Sphered point(0.0);
    axis_distance = detail::fcl_query(point, base_T_point, *geometry_, tf_obstacle, options_, false,
                                      &p_link, &p_obstacle);
  } else {
    const fcl::Capsuled axis(0.0, length);
    axis_distance = detail::fcl_query(axis, base_T_link, *geometry_, tf_obstacle, options_, false,
                                      &p_link, &p_obstacle);
  }
  // Snap FCL's axis point (off by ~1e-14) onto the segment so that t and link_p agree.
  const PointSegmentDistance<double> on_axis = point_segment_distance(p_link, a0, a1);
  if (obstacle_.shape != ObstacleShape::Capsule) {
    if (axis_distance < 0.0) {
      // FCL reports -1 for overlapping boxes and cylinders; its signed (EPA) path is not used
      // because libfcl 0.7.0 aborts on an assertion there for degenerate (segment) shapes.
      return detail::native_axis_distance(obstacle_, base_T_obstacle, a0, a1, link_radius);
    }
    // FCL's distance and axis point are right, but its witness on a box or cylinder can be off
    // by centimetres for links parallel to a face: polish the axis point and recompute the
    // surface point exactly.
    const double u =
        as_point ? 0.0
                 : detail::separated_axis_parameter(obstacle_, base_T_obstacle, a0, a1, on_axis.t);
    LinkObstacleDistance out =
        detail::box_cylinder_result(obstacle_, base_T_obstacle, a0, a1, link_radius, u);
    const double slack = 1e-9 + 1e3 * options_.distance_tolerance;
    if (out.distance + link_radius > axis_distance + slack) {  // FCL's axis point is not optimal
      return detail::native_axis_distance(obstacle_, base_T_obstacle, a0, a1, link_radius);
    }
    return out;
  }
  LinkObstacleDistance out;
  out.t = as_point ? 0.0 : on_axis.t;
  out.link_p = as_point ? a0 : on_axis.closest;
  out.obstacle_p = p_obstacle;
  out.distance = axis_distance - link_radius;
  if (axis_distance >= 0.0) {
    out.normal_defined = distance_normal(out.link_p, out.obstacle_p, &out.normal);
  } else {  // the axis inside the capsule obstacle: the surface point is beyond link_p
    out.normal_defined = distance_normal(out.obstacle_p, out.link_p, &out.normal);
  }
  return out;
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE fcl::Transform3d fcl_segment_frame(const Vec3& a0, const Vec3& a1, double* length) {
  const Vec3 d = a1 - a0;
  *length = d.norm();
  fcl::Transform3d world_T_segment = fcl::Transform3d::Identity();
  if (*length > 0.0) {
    // Any right-handed frame with z along d: the capsule and the cylinder are symmetric about
    // their axis.
    const Vec3 z = d / *length;
    const Vec3 x = z.unitOrthogonal();
    world_T_segment.linear().col(0) = x;
    world_T_segment.linear().col(1) = z.cross(x);
    world_T_segment.linear().col(2) = z;
  }
  world_T_segment.translation() = 0.5 * (a0 + a1);
  return world_T_segment;
}

VPC_INLINE double fcl_query(const fcl::CollisionGeometryd& g1,
                            const fcl::Transform3d& tf1,
                            const fcl::CollisionGeometryd& g2,
                            const fcl::Transform3d& tf2,
                            const FclDistanceOptions& options,
                            bool signed_distance,
                            Vec3* p1,
                            Vec3* p2) {
  fcl::DistanceRequestd request(true, signed_distance);
  request.gjk_solver_type = options.solver;
  request.distance_tolerance = options.distance_tolerance;
  fcl::DistanceResultd result;
  const double d = fcl::distance(&g1, tf1, &g2, tf2, request, result);
  *p1 = result.nearest_points[0];
  *p2 = result.nearest_points[1];
  return d;
}

VPC_INLINE std::shared_ptr<const fcl::CollisionGeometryd> make_fcl_geometry(const Obstacle& o) {
  switch (o.shape) {
    case ObstacleShape::Sphere:
      return nullptr;
    case ObstacleShape::Box:
      return std::make_shared<const fcl::Boxd>(2.0 * o.half_extents);
    case ObstacleShape::Cylinder:
      return std::make_shared<const fcl::Cylinderd>(o.radius, o.length);
    case ObstacleShape::Capsule:
      return std::make_shared<const fcl::Capsuled>(o.radius, o.length);
  }
  return nullptr;
}

VPC_INLINE bool box_cylinder_signed_distance(
    const Obstacle& o, const Vec3& p, double* sd, Vec3* surface_p, Vec3* normal) {
  if (o.shape == ObstacleShape::Box) {
    const Vec3 q = p.cwiseAbs() - o.half_extents;
    if ((q.array() > 0.0).any()) {
      *surface_p = p.cwiseMax(-o.half_extents).cwiseMin(o.half_extents);
      *sd = (p - *surface_p).norm();
      *normal = (p - *surface_p) / *sd;
      return true;
    }
    Index axis = 0;
    *sd = q.maxCoeff(&axis);  // the face of least depth
    const double side = p(axis) < 0.0 ? -1.0 : 1.0;
    *surface_p = p;
    (*surface_p)(axis) = side * o.half_extents(axis);
    *normal = side * Vec3::Unit(axis);
    return true;
  }
  // Cylinder along z, total length o.length.
  const double half = 0.5 * o.length;
  const double rho = std::hypot(p.x(), p.y());
  const bool on_axis = !(rho > 0.0);
  const Vec3 radial = on_axis ? Vec3::UnitX() : Vec3(p.x() / rho, p.y() / rho, 0.0);
  const double dr = rho - o.radius, dz = std::abs(p.z()) - half;
  const double side = p.z() < 0.0 ? -1.0 : 1.0;
  if (dr > 0.0 || dz > 0.0) {
    *surface_p = std::min(rho, o.radius) * radial + Vec3(0, 0, std::clamp(p.z(), -half, half));
    *sd = (p - *surface_p).norm();
    *normal = (p - *surface_p) / *sd;
    return true;
  }
  if (dr >= dz) {  // nearer to the side
    *sd = dr;
    *surface_p = o.radius * radial + Vec3(0, 0, p.z());
    *normal = radial;
    return !on_axis;
  }
  *sd = dz;
  *surface_p = Vec3(p.x(), p.y(), side * half);
  *normal = Vec3(0, 0, side);
  return true;
}

VPC_INLINE LinkObstacleDistance box_cylinder_result(const Obstacle& o,
                                                    const Pose& base_T_obstacle,
                                                    const Vec3& a0,
                                                    const Vec3& a1,
                                                    double link_radius,
                                                    double u) {
  LinkObstacleDistance out;
  out.t = u;
  out.link_p = lerp(a0, a1, u);
  double sd = 0.0;
  Vec3 surface_p, normal;
  out.normal_defined = box_cylinder_signed_distance(o, base_T_obstacle.inverse() * out.link_p, &sd,
                                                    &surface_p, &normal);
  out.distance = sd - link_radius;
  out.obstacle_p = base_T_obstacle * surface_p;
  out.normal = out.normal_defined ? Vec3(base_T_obstacle.linear() * normal) : Vec3::Zero();
  return out;
}

VPC_INLINE double separated_axis_parameter(
    const Obstacle& o, const Pose& base_T_obstacle, const Vec3& a0, const Vec3& a1, double u) {
  const Pose obstacle_T_base = base_T_obstacle.inverse();
  const Vec3 p0 = obstacle_T_base * a0, p1 = obstacle_T_base * a1;
  const auto slope = [&](double v) {
    double sd = 0.0;
    Vec3 surface_p, normal;
    box_cylinder_signed_distance(o, lerp(p0, p1, v), &sd, &surface_p, &normal);
    return normal.dot(p1 - p0);
  };
  const double tol = 1e-12 * (p1 - p0).norm();
  double lo = std::max(0.0, u - 1e-4), hi = std::min(1.0, u + 1e-4);
  if (slope(lo) < -tol && slope(hi) > tol) {
    for (int i = 0; i < 50; ++i) {  // 2e-4 / 2^50 < 1e-19
      const double mid = 0.5 * (lo + hi);
      (slope(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  const double g0 = slope(0.0), g1 = slope(1.0);
  if (g0 > tol) return 0.0;   // increasing from a0: a0 is closest
  if (g1 < -tol) return 1.0;  // decreasing up to a1
  // Minimisers: [left, right] with left = end of {slope < -tol}, right = start of {slope > tol}.
  double left = 0.0, right = 1.0;
  if (g0 < -tol) {
    double a = 0.0, b = 1.0;  // slope(a) < -tol <= slope(b)
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (a + b);
      (slope(mid) < -tol ? a : b) = mid;
    }
    left = b;
  }
  if (g1 > tol) {
    double a = left, b = 1.0;  // slope(a) <= tol < slope(b)
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (a + b);
      (slope(mid) > tol ? b : a) = mid;
    }
    right = a;
  }
  return 0.5 * (left + right);
}

VPC_INLINE LinkObstacleDistance native_axis_distance(const Obstacle& o,
                                                     const Pose& base_T_obstacle,
                                                     const Vec3& a0,
                                                     const Vec3& a1,
                                                     double link_radius) {
  const Pose obstacle_T_base = base_T_obstacle.inverse();
  const Vec3 p0 = obstacle_T_base * a0, p1 = obstacle_T_base * a1;
  const auto f = [&](double u) {
    double sd = 0.0;
    Vec3 surface_p, normal;
    box_cylinder_signed_distance(o, lerp(p0, p1, u), &sd, &surface_p, &normal);
    return sd;
  };
  const double inv_phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double x1 = hi - inv_phi * (hi - lo), x2 = lo + inv_phi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 80; ++i) {  // 0.618^80 < 1e-16
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - inv_phi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + inv_phi * (hi - lo);
      f2 = f(x2);
    }
  }
  double u = 0.5 * (lo + hi);
  double best = f(u);
  for (const double end : {0.0, 1.0}) {
    const double fe = f(end);
    if (fe < best) {
      best = fe;
      u = end;
    }
  }
  // The sublevel set {f <= best + tol} is an interval (convexity): bisect for its two ends.
  const double tol = 1e-12 * (1.0 + std::abs(best));
  double left_in = u, left_out = 0.0, right_in = u, right_out = 1.0;
  if (f(0.0) <= best + tol) left_in = 0.0;
  if (f(1.0) <= best + tol) right_in = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double ml = 0.5 * (left_in + left_out), mr = 0.5 * (right_in + right_out);
    (f(ml) <= best + tol ? left_in : left_out) = ml;
    (f(mr) <= best + tol ? right_in : right_out) = mr;
  }
  u = 0.5 * (left_in + right_in);
  LinkObstacleDistance out = box_cylinder_result(o, base_T_obstacle, a0, a1, link_radius, u);
  // Inside, the signed distance is only piecewise smooth (faces of a box, side and cap of a
  // cylinder), and the deepest point of the axis usually sits on a kink between two pieces. The
  // derivative of the minimum is then the combination lambda n_left + (1 - lambda) n_right that
  // makes the slope along the axis vanish (envelope theorem for a max of smooth pieces).
  if (best < 0.0 && u > 0.0 && u < 1.0) {
    const double delta = 1e-7;
    double sd_l = 0.0, sd_r = 0.0;
    Vec3 s_l, s_r, n_l, n_r;
    const bool ok_l =
        box_cylinder_signed_distance(o, lerp(p0, p1, std::max(0.0, u - delta)), &sd_l, &s_l, &n_l);
    const bool ok_r =
        box_cylinder_signed_distance(o, lerp(p0, p1, std::min(1.0, u + delta)), &sd_r, &s_r, &n_r);
    // The samples at u -+ delta tell which pieces meet; their normals are taken at u itself (the
    // side normal of a cylinder turns along the axis, and the weights are sensitive to it).
    const Vec3 p_u = lerp(p0, p1, u);
    const double rho_u = std::hypot(p_u.x(), p_u.y());
    const auto at_u = [&](const Vec3& n) {
      if (o.shape == ObstacleShape::Cylinder && n.z() == 0.0 && rho_u > 0.0) {
        return Vec3(p_u.x() / rho_u, p_u.y() / rho_u, 0.0);
      }
      return n;
    };
    n_l = at_u(n_l);
    n_r = at_u(n_r);
    const double g_l = n_l.dot(p1 - p0), g_r = n_r.dot(p1 - p0);
    if (ok_l && ok_r && (n_l - n_r).norm() > 1e-6 && g_l < 0.0 && g_r > 0.0) {
      const double lambda = g_r / (g_r - g_l);
      out.normal = base_T_obstacle.linear() * (lambda * n_l + (1.0 - lambda) * n_r);
      out.normal_defined = true;
    }
  }
  return out;
}

}  // namespace vpc::detail

namespace vpc {

VPC_INLINE FclCapsuleDistance fcl_capsule_capsule_distance(const Vec3& a0,
                                                           const Vec3& a1,
                                                           double ra,
                                                           const Vec3& b0,
                                                           const Vec3& b1,
                                                           double rb,
                                                           fcl::GJKSolverType solver) {
  constexpr const char* kWhere = "fcl_capsule_capsule_distance";
  const char* kEnds = "finite coordinates in metres";
  VPC_CHECK_FINITE(a0, kWhere, "a0", kEnds);
  VPC_CHECK_FINITE(a1, kWhere, "a1", kEnds);
  VPC_CHECK_FINITE(b0, kWhere, "b0", kEnds);
  VPC_CHECK_FINITE(b1, kWhere, "b1", kEnds);
  detail::check_radius(kWhere, "ra", ra);
  detail::check_radius(kWhere, "rb", rb);
  double la = 0.0, lb = 0.0;
  const fcl::Transform3d world_T_a = detail::fcl_segment_frame(a0, a1, &la);
  const fcl::Transform3d world_T_b = detail::fcl_segment_frame(b0, b1, &lb);
  const fcl::Capsuled capsule_a(ra, la);
  const fcl::Capsuled capsule_b(rb, lb);
  FclDistanceOptions options;
  options.solver = solver;
  FclCapsuleDistance out;
  out.distance = detail::fcl_query(capsule_a, world_T_a, capsule_b, world_T_b, options, false,
                                   &out.nearest_a, &out.nearest_b);
  return out;
}

VPC_INLINE LinkObstacleDistance capsule_obstacle_distance(const Vec3& a0,
                                                          const Vec3& a1,
                                                          double link_radius,
                                                          const Obstacle& obstacle,
                                                          double t,
                                                          const FclDistanceOptions& options) {
  if (obstacle.shape == ObstacleShape::Sphere) {
    return capsule_sphere_distance(a0, a1, link_radius, obstacle, t);
  }
  return FclObstacle(obstacle, options).distance(a0, a1, link_radius, t);
}

}  // namespace vpc
