/// @file
/// @brief Distances between link capsules and box, cylinder and capsule obstacles through FCL 0.7,
/// and FCL's capsule–capsule distance for cross-checking segment_segment_distance(). FCL is
/// included only by the geometry/fcl_*.hpp headers (the URDF's own shapes: fcl_shapes.hpp).
///
/// FCL 0.7.0 behaviour this wrapper relies on or works around (each checked by
/// tests/geometry/test_fcl_distance.cpp):
/// - Capsule–capsule is closed form (detail::capsuleCapsuleDistance) with both solver types, but
///   only with enable_signed_distance = false: the signed path goes to the generic GJK/EPA.
/// - Segment–box with GST_INDEP is wrong by centimetres; GST_LIBCCD is exact there, hence the
///   default solver.
/// - libccd's GJK stops when one iteration improves by less than distance_tolerance, which is not
///   a bound on the error: against a cylinder, 1e-6 gives errors of 3e-4 m, 1e-12 gives 2e-10 m.
/// - A zero-length Capsule makes libccd's GJK return wrong distances (1.66 for 1.5): a point-like
///   link is sent as a Sphere of radius 0 (closed-form sphere–box and sphere–cylinder), except
///   against capsules, whose closed form handles zero length.
/// - Without enable_signed_distance, overlapping shapes return -1 and zero nearest points. The
///   signed path (libccd EPA) is not an option: the Debian libfcl 0.7.0 is built with assertions
///   and aborts the process (`ComputeVisiblePatch: Assertion isOutsidePolytopeFace failed`) on
///   segment-vs-box overlaps. A link axis entering a box or cylinder is measured natively instead
///   (signed distance of the deepest point of the axis, exact point–box/cylinder formulas).
/// - Nearly parallel capsules: FCL's normal-equation form loses accuracy below ~1e-6 rad (errors
///   of ~1e-8 m at 1e-10 rad), where segment_segment_distance() stays at rounding level.
/// - A DistanceResult keeps the minimum over calls: reusing one returns stale distances, so each
///   query uses a fresh one.
/// - Nearest points are in the world frame (the frame of the transforms passed) in 0.7.0 for
///   every pair used here, both solvers. But libccd's witness point on a box (or cylinder) is
///   wrong by up to 0.11 m for a segment parallel to a face (2.5% of such queries), while the
///   distance and the point on the segment are right: the surface point is recomputed exactly
///   from FCL's point on the axis (point–box/cylinder closed forms), and checked against FCL's
///   distance (a native search takes over if they disagree).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/geometry/segment_distance.hpp>

namespace vpc {

/// Options of the FCL queries, in the style of fcl::DistanceRequest.
struct FclDistanceOptions {
  /// Narrow-phase solver. GST_LIBCCD: GST_INDEP errs by centimetres on segment–box in FCL 0.7.0.
  fcl::GJKSolverType solver = fcl::GST_LIBCCD;
  /// GJK stopping tolerance (per-iteration improvement), metres. 1e-12 gives about 2e-10 m of
  /// error against cylinders (FCL's default 1e-6 gives 3e-4 m); boxes are exact either way.
  double distance_tolerance = 1e-12;
  /// Links shorter than this (metres) are sent to FCL as a point at a0 (see the file comment).
  double point_link_length = 1e-10;
};

/// Raw result of an FCL capsule–capsule query: points on the capsule *surfaces*, world frame.
struct FclCapsuleDistance {
  double distance = 0.0;          ///< FCL's distance, segment distance - ra - rb (signed).
  Vec3 nearest_a = Vec3::Zero();  ///< FCL's nearest point on capsule a.
  Vec3 nearest_b = Vec3::Zero();  ///< FCL's nearest point on capsule b.
};

namespace detail {

/// Frame of an FCL capsule whose axis is the segment a0 → a1: origin at the midpoint, z along the
/// segment (FCL capsules and cylinders are centred, along local z).
inline fcl::Transform3d fcl_segment_frame(const Vec3& a0, const Vec3& a1, double* length) {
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

/// One FCL query with a fresh result (FCL keeps the minimum over calls on a reused result).
inline double fcl_query(const fcl::CollisionGeometryd& g1,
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

/// The FCL shape of an obstacle (null for spheres, which are measured natively).
inline std::shared_ptr<const fcl::CollisionGeometryd> make_fcl_geometry(const Obstacle& o) {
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

/// Signed distance from a point of the obstacle frame to the surface of a box or cylinder, with
/// the nearest surface point and the outward normal (the gradient), obstacle frame.
/// @return false when the normal is not unique (a point on the axis of a cylinder, nearest to
///         its side); a valid direction is still written.
inline bool box_cylinder_signed_distance(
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

/// The link result at parameter u of the axis: exact signed distance of that axis point to a box
/// or cylinder, nearest surface point and normal, in the base frame.
inline LinkObstacleDistance box_cylinder_result(const Obstacle& o,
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

/// Parameter of the closest axis point to a box or cylinder that the axis does not enter, from
/// FCL's estimate: the signed distance along the axis is convex and C1 there, so its minimisers are
/// where its slope changes sign. First a bisection in +-1e-4 around the estimate (libccd leaves
/// ~1e-10 m of error on curved cylinders, visible in finite-difference gradients); when that
/// bracket does not hold the sign change, the whole set of minimisers is bracketed and its middle
/// returned, which is deterministic for a link parallel to a face (as segment_segment_distance()
/// returns the middle of a parallel overlap).
inline double separated_axis_parameter(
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

/// Native distance from a link axis to a box or cylinder, overlapping or not: the signed distance
/// of the axis point that minimises it (a convex function along the segment: golden-section
/// search). Where the minimum is flat (an axis parallel to a face inside the obstacle), the middle
/// of the flat part is returned, whose normal is the gradient of the minimum. Continuous at 0.
inline LinkObstacleDistance native_axis_distance(const Obstacle& o,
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

}  // namespace detail

/// @brief FCL's distance between two capsules given by their axis segments and radii, for the
/// cross-check of segment_segment_distance(). Closed form in FCL 0.7 (both solver types) because
/// the request is unsigned.
/// @param[in] a0, a1  axis of capsule a, metres; ra its radius (>= 0).
/// @param[in] b0, b1  axis of capsule b, metres; rb its radius (>= 0).
/// @param[in] solver  FCL solver type; both give the closed form for this pair.
/// @return FCL's signed distance and its nearest points on the two surfaces (world frame).
/// @throws vpc::InvalidArgument if an end is not finite or a radius is negative or not finite.
inline FclCapsuleDistance fcl_capsule_capsule_distance(
    const Vec3& a0,
    const Vec3& a1,
    double ra,
    const Vec3& b0,
    const Vec3& b1,
    double rb,
    fcl::GJKSolverType solver = fcl::GST_LIBCCD) {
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

/// @brief An Obstacle with its FCL geometry built once, for repeated distance queries.
///
/// Invariant: the geometry matches obstacle().shape and dimensions; spheres have none and are
/// measured natively. Copies share the (immutable) geometry.
class FclObstacle {
 public:
  /// @param[in] obstacle  the obstacle (checked again with Obstacle::validate(), for obstacles
  ///                      filled in by hand).
  /// @param[in] options   FCL query options.
  /// @throws vpc::InvalidArgument if the obstacle's dimensions or pose are out of range, or the
  ///         options are (tolerance not > 0 and finite, point_link_length < 0).
  explicit FclObstacle(Obstacle obstacle, FclDistanceOptions options = {})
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

  /// The obstacle description.
  const Obstacle& obstacle() const { return obstacle_; }
  /// The query options.
  const FclDistanceOptions& options() const { return options_; }

  /// @brief Distance from a link capsule to this obstacle at time t.
  /// @param[in] a0, a1       ends of the link axis, base frame, metres.
  /// @param[in] link_radius  radius of the link capsule, metres (>= 0).
  /// @param[in] t            time at which the obstacle pose is evaluated, seconds.
  /// @return signed distance, closest point on the link axis and on the obstacle surface, normal;
  ///         see LinkObstacleDistance. Spheres use capsule_sphere_distance() (no FCL); a link axis
  ///         that enters a box or cylinder is measured natively (deepest point of the axis).
  ///         Non-finite ends give a NaN distance with normal_defined = false (FCL is not called
  ///         with them).
  /// @throws vpc::InvalidArgument if link_radius is negative or not finite, or as
  ///         Obstacle::pose_at() (O(1) checks).
  /// @note FCL allocates a few bytes per query for its libccd shape wrappers (boxes, cylinders).
  LinkObstacleDistance distance(const Vec3& a0,
                                const Vec3& a1,
                                double link_radius,
                                double t = 0.0) const {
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
      axis_distance = detail::fcl_query(point, base_T_point, *geometry_, tf_obstacle, options_,
                                        false, &p_link, &p_obstacle);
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
      const double u = as_point ? 0.0
                                : detail::separated_axis_parameter(obstacle_, base_T_obstacle, a0,
                                                                   a1, on_axis.t);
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

 private:
  static Obstacle validated(Obstacle obstacle) {
    obstacle.validate("FclObstacle");
    return obstacle;
  }

  Obstacle obstacle_;
  FclDistanceOptions options_;
  std::shared_ptr<const fcl::CollisionGeometryd> geometry_;
};

/// @brief Distance from a link capsule to an obstacle of any shape at time t (spheres natively,
/// the other shapes through FCL). Builds the FCL geometry on each call: use FclObstacle to reuse
/// it.
/// @param[in] a0, a1       ends of the link axis, base frame, metres.
/// @param[in] link_radius  radius of the link capsule, metres (>= 0).
/// @param[in] obstacle     the obstacle.
/// @param[in] t            time at which the obstacle pose is evaluated, seconds.
/// @param[in] options      FCL query options.
/// @return see LinkObstacleDistance.
inline LinkObstacleDistance capsule_obstacle_distance(const Vec3& a0,
                                                      const Vec3& a1,
                                                      double link_radius,
                                                      const Obstacle& obstacle,
                                                      double t = 0.0,
                                                      const FclDistanceOptions& options = {}) {
  if (obstacle.shape == ObstacleShape::Sphere) {
    return capsule_sphere_distance(a0, a1, link_radius, obstacle, t);
  }
  return FclObstacle(obstacle, options).distance(a0, a1, link_radius, t);
}

}  // namespace vpc
