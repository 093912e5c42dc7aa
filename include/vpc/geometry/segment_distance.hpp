/// @file
/// @brief Closed-form shortest distance between two line segments (the links of Fig. 1) and between
/// a point and a segment, with the closest points and the derivatives of the distance.
///
/// These are the distances d_{i,j|i',j'} that the overlapping-workspace constraint bounds from
/// below, paper eq. (16): "the norm of the segment perpendicular to both assessed links" (Fig. 1),
/// clamped to the links' extent. A link with a radius (a capsule) is at distance d - r_a - r_b.
///
/// Robustness (why the code looks the way it does):
/// - The line-line parameter is computed from cross products, not from the normal equations
///   (a e - b^2), so that nearly parallel links keep a distance accurate to rounding: the closest
///   *points* of nearly parallel links are ill-conditioned, their *distance* is not.
/// - Zero-length (point-like) segments and parallel segments have their own branches. Parallel
///   overlapping segments have infinitely many closest pairs: the midpoint of the overlap is
///   returned, deterministically, with `unique == false`.
/// - No allocation, no exception, no branch on NaN: non-finite input gives a non-finite distance.
#pragma once

#include <limits>

#include <Eigen/Core>

#include <vpc/core/types.hpp>

namespace vpc {

/// @brief Result of segment_segment_distance().
///
/// Invariant: s, t in [0, 1]; closest_a = (1 - s) a0 + s a1, closest_b = (1 - t) b0 + t b1 (up to
/// rounding); distance = |closest_a - closest_b| >= 0.
template <typename Scalar = double>
struct SegmentDistance {
  Scalar distance = Scalar(0);  ///< shortest distance between the segments, metres.
  Scalar s = Scalar(0);         ///< parameter of closest_a on segment a, in [0, 1].
  Scalar t = Scalar(0);         ///< parameter of closest_b on segment b, in [0, 1].
  Vector3<Scalar> closest_a = Vector3<Scalar>::Zero();  ///< closest point on segment a.
  Vector3<Scalar> closest_b = Vector3<Scalar>::Zero();  ///< closest point on segment b.
  /// false when the closest pair is not unique (parallel segments whose projections overlap over
  /// a positive length); the pair returned is then the one at the middle of the overlap.
  bool unique = true;
};

/// @brief Result of point_segment_distance().
///
/// Invariant: t in [0, 1]; closest = (1 - t) a0 + t a1; distance = |p - closest| >= 0.
template <typename Scalar = double>
struct PointSegmentDistance {
  Scalar distance = Scalar(0);                        ///< shortest distance, metres.
  Scalar t = Scalar(0);                               ///< parameter of `closest`, in [0, 1].
  Vector3<Scalar> closest = Vector3<Scalar>::Zero();  ///< closest point on the segment.
};

namespace detail {

/// Clamps x to [0, 1]; NaN passes through (so that bad input stays visible).
template <typename Scalar>
Scalar clamp_unit(const Scalar& x) {
  if (x < Scalar(0)) return Scalar(0);
  if (x > Scalar(1)) return Scalar(1);
  return x;
}

/// (1 - u) p0 + u p1: exact at u = 0 and u = 1, so touching endpoints give a distance of exactly 0.
template <typename Scalar>
Vector3<Scalar> lerp(const Vector3<Scalar>& p0, const Vector3<Scalar>& p1, const Scalar& u) {
  return (Scalar(1) - u) * p0 + u * p1;
}

/// Squared length below which a segment counts as a point, relative to the squared scale of the
/// problem: a segment shorter than eps * scale is indistinguishable from rounding noise.
template <typename Scalar>
Scalar point_like_tolerance(const Scalar& scale2) {
  const Scalar eps = Eigen::NumTraits<Scalar>::epsilon();
  return eps * eps * scale2;
}

/// Segments count as parallel when |da x db| <= kParallelSin * eps * |coordinates| * min(|da|,
/// |db|), i.e. sin(angle) * max(|da|, |db|) <= kParallelSin * eps * |coordinates|: treating them as
/// parallel then costs at most that much distance, the rounding level of the coordinates. The
/// rounding of the end coordinates alone tilts segments that are parallel by construction by about
/// eps * |coordinates| / length, which the margin covers for segments of similar lengths.
constexpr double kParallelSin = 16.0;

}  // namespace detail

/// @brief Shortest distance between point p and segment [a0, a1], with its closest point.
/// @param[in] p   the point.
/// @param[in] a0  first end of the segment (t = 0).
/// @param[in] a1  second end of the segment (t = 1).
/// @return distance, parameter t in [0, 1] and closest point. A zero-length (or rounding-level)
///         segment returns t = 0, closest = a0.
/// @note Used for point obstacles (a sphere is this distance minus its radius), paper Fig. 13/16.
template <typename Scalar>
PointSegmentDistance<Scalar> point_segment_distance(const Vector3<Scalar>& p,
                                                    const Vector3<Scalar>& a0,
                                                    const Vector3<Scalar>& a1) {
  PointSegmentDistance<Scalar> out;
  const Vector3<Scalar> d = a1 - a0;
  const Vector3<Scalar> w = p - a0;
  const Scalar dd = d.squaredNorm();
  if (dd > detail::point_like_tolerance<Scalar>(dd + w.squaredNorm())) {
    out.t = detail::clamp_unit<Scalar>(w.dot(d) / dd);
  } else {
    out.t = Scalar(0);
  }
  out.closest = detail::lerp(a0, a1, out.t);
  out.distance = (p - out.closest).norm();
  return out;
}

/// @brief Shortest distance between segments [a0, a1] and [b0, b1], with the closest points.
///
/// Cases: both point-like → the two points; one point-like → point_segment_distance(); parallel
/// (sin angle * longer length <= 16 eps |coordinates|) → overlap of the
/// projections: its midpoint if it is not empty (unique only if the overlap is a single point),
/// otherwise the nearest pair of endpoints; general → line-line parameter of segment a clamped to
/// [0, 1], the parameter on b by projection, and if that leaves [0, 1], clamped and the parameter
/// on a projected again (Lumelsky; Ericson, Real-Time Collision Detection §5.1.9), which is exact
/// for non-parallel segments.
///
/// @param[in] a0, a1  ends of segment a (s = 0 and s = 1), any frame, metres.
/// @param[in] b0, b1  ends of segment b (t = 0 and t = 1), same frame.
/// @return distance, parameters, closest points and the uniqueness flag, see SegmentDistance.
/// @note Paper eq. (16) and Fig. 1: d_{i,j|i',j'} between links L_{ij} and L_{i'j'}.
template <typename Scalar>
SegmentDistance<Scalar> segment_segment_distance(const Vector3<Scalar>& a0,
                                                 const Vector3<Scalar>& a1,
                                                 const Vector3<Scalar>& b0,
                                                 const Vector3<Scalar>& b1) {
  SegmentDistance<Scalar> out;
  const Vector3<Scalar> da = a1 - a0;
  const Vector3<Scalar> db = b1 - b0;
  const Vector3<Scalar> ab = b0 - a0;  // from a0 to b0
  const Scalar a = da.squaredNorm();
  const Scalar e = db.squaredNorm();
  const Scalar tiny = detail::point_like_tolerance<Scalar>(a + e + ab.squaredNorm());
  const bool a_is_point = !(a > tiny);
  const bool b_is_point = !(e > tiny);
  Scalar s(0), t(0);

  if (a_is_point && b_is_point) {
    // s = t = 0: the two first ends.
  } else if (a_is_point) {
    t = point_segment_distance(a0, b0, b1).t;
  } else if (b_is_point) {
    s = point_segment_distance(b0, a0, a1).t;
  } else {
    const Vector3<Scalar> n = da.cross(db);
    const Scalar nn = n.squaredNorm();  // = a e sin^2(angle), accurate even for small angles
    const Scalar eps = Eigen::NumTraits<Scalar>::epsilon();
    const Scalar tol = Scalar(detail::kParallelSin) * eps;
    const Scalar coordinates2 = a0.squaredNorm() + b0.squaredNorm() + a + e;
    if (nn > tol * tol * coordinates2 * (a < e ? a : e)) {
      // Line-line closest parameter on a: ((b0 - a0) x db) . n / |n|^2.
      s = detail::clamp_unit<Scalar>(ab.cross(db).dot(n) / nn);
      // Parameter on b by projection of a(s): the residual is then orthogonal to b, which keeps
      // the distance accurate even where s itself is ill-conditioned (nearly parallel links).
      const Scalar t_line = (detail::lerp(a0, a1, s) - b0).dot(db) / e;
      if (t_line < Scalar(0)) {
        t = Scalar(0);
        s = detail::clamp_unit<Scalar>(ab.dot(da) / a);
      } else if (t_line > Scalar(1)) {
        t = Scalar(1);
        s = detail::clamp_unit<Scalar>((b1 - a0).dot(da) / a);
      } else {
        t = t_line;
      }
    } else {
      // Parallel: project b's ends on a's parameter line and intersect with [0, 1].
      const Scalar u0 = ab.dot(da) / a;
      const Scalar u1 = (b1 - a0).dot(da) / a;
      const Scalar u_min = u0 < u1 ? u0 : u1;
      const Scalar u_max = u0 < u1 ? u1 : u0;
      const Scalar lo = u_min > Scalar(0) ? u_min : Scalar(0);
      const Scalar hi = u_max < Scalar(1) ? u_max : Scalar(1);
      if (!(lo > hi)) {
        s = (lo + hi) / Scalar(2);
        t = detail::clamp_unit<Scalar>((detail::lerp(a0, a1, s) - b0).dot(db) / e);
        out.unique = !(hi > lo);
      } else if (u_max < Scalar(0)) {
        s = Scalar(0);  // b lies before a0: a0 and the end of b projecting nearest to it
        t = u0 < u1 ? Scalar(1) : Scalar(0);
      } else {
        s = Scalar(1);  // b lies beyond a1
        t = u0 < u1 ? Scalar(0) : Scalar(1);
      }
    }
  }
  out.s = s;
  out.t = t;
  out.closest_a = detail::lerp(a0, a1, s);
  out.closest_b = detail::lerp(b0, b1, t);
  out.distance = (out.closest_a - out.closest_b).norm();
  return out;
}

/// @brief Unit normal n = (p_a - p_b) / |p_a - p_b| between two closest points: the derivative of
/// the distance with respect to p_a is n^T, and with respect to p_b it is -n^T.
/// @param[in]  p_a  closest point on the first object.
/// @param[in]  p_b  closest point on the second object.
/// @param[out] n    the unit normal, or the zero vector when it is undefined.
/// @return false when the distance is 0 (or below the smallest normal number): the distance is then
///         not differentiable (a kink of |x| at 0, the objects touch or cross) and n is set to
///         zero, so that a gradient assembled from it is zero rather than NaN. The controller keeps
///         d >= d_min > 0, where the normal is always defined; note that the normal of a distance
///         of the order of eps * |coordinates| is dominated by rounding.
template <typename Scalar>
bool distance_normal(const Vector3<Scalar>& p_a, const Vector3<Scalar>& p_b, Vector3<Scalar>* n) {
  const Vector3<Scalar> diff = p_a - p_b;
  const Scalar norm = diff.norm();
  if (!(norm >= (std::numeric_limits<Scalar>::min)())) {  // 0, denormal or NaN
    if (n != nullptr) n->setZero();
    return false;
  }
  if (n != nullptr) *n = diff / norm;
  return true;
}

/// @brief Gradient of segment_segment_distance() with respect to the four ends, from the closest
/// points (envelope theorem): d(distance)/d(a0, a1, b0, b1) = [(1-s) n^T, s n^T, -(1-t) n^T, -t
/// n^T] with n = distance_normal(closest_a, closest_b).
/// @param[in]  r        a result of segment_segment_distance().
/// @param[out] J_d_ends 1x12 row, columns (a0, a1, b0, b1) with x, y, z each; zero when undefined.
/// @return false when the distance is 0 (see distance_normal()). Where the closest pair is not
///         unique (parallel overlap), the distance has a kink under rotations and the row returned
///         is the one at the chosen (middle) pair, a subgradient.
/// @note The controller uses the equivalent form n^T (J_a(closest_a) - J_b(closest_b)) with the
///       point Jacobians of the arms, paper eq. (16).
template <typename Scalar>
bool segment_distance_gradient(const SegmentDistance<Scalar>& r,
                               Eigen::Matrix<Scalar, 1, 12>* J_d_ends) {
  Vector3<Scalar> n;
  const bool defined = distance_normal(r.closest_a, r.closest_b, &n);
  if (J_d_ends != nullptr) {
    J_d_ends->template segment<3>(0) = ((Scalar(1) - r.s) * n).transpose();
    J_d_ends->template segment<3>(3) = (r.s * n).transpose();
    J_d_ends->template segment<3>(6) = (-(Scalar(1) - r.t) * n).transpose();
    J_d_ends->template segment<3>(9) = (-r.t * n).transpose();
  }
  return defined;
}

/// @brief Gradient of point_segment_distance() with respect to (p, a0, a1):
/// [n^T, -(1-t) n^T, -t n^T] with n = distance_normal(p, closest).
/// @param[in]  p       the point given to point_segment_distance().
/// @param[in]  r       its result.
/// @param[out] J_d_pa  1x9 row, columns (p, a0, a1); zero when undefined.
/// @return false when the distance is 0 (see distance_normal()).
template <typename Scalar>
bool point_segment_distance_gradient(const Vector3<Scalar>& p,
                                     const PointSegmentDistance<Scalar>& r,
                                     Eigen::Matrix<Scalar, 1, 9>* J_d_pa) {
  Vector3<Scalar> n;
  const bool defined = distance_normal(p, r.closest, &n);
  if (J_d_pa != nullptr) {
    J_d_pa->template segment<3>(0) = n.transpose();
    J_d_pa->template segment<3>(3) = (-(Scalar(1) - r.t) * n).transpose();
    J_d_pa->template segment<3>(6) = (-r.t * n).transpose();
  }
  return defined;
}

}  // namespace vpc
