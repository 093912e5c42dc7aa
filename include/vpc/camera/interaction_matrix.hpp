/// @file
/// @brief The interaction matrix of a point feature (paper eq. 7), its stacked form for a target of
/// N points, and the feature and depth velocities with their derivatives (used by the predictors).
///
/// The camera twist T = (v, w) is expressed in the camera frame and the observed point is static in
/// the scene: s_dot = L(s, z) T (paper eq. 6) and z_dot = -v_z - z (w_x Y - w_y X).
#pragma once

#include <cmath>
#include <string>

#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

namespace detail {
/// Builds and throws the message of check_point_and_depth(); out of line so that the check itself
/// stays a few comparisons in the predictors' inner loops.
template <typename Scalar>
[[noreturn]] __attribute__((noinline, cold)) void raise_bad_point_or_depth(const Vector2<Scalar>& s,
                                                                           Scalar z,
                                                                           const char* where) {
  using std::isfinite;
  if (!(isfinite(z) && z > Scalar(0))) {
    raise(where, "depth z = " + to_text(static_cast<double>(z)) +
                     "; expected a finite depth > 0 m (the point must be in front of the camera)");
  }
  raise(where, "image point s = " + vector_text(s) +
                   "; expected finite normalised coordinates (X, Y) = (x/z, y/z)");
}

/// Throws vpc::InvalidArgument unless z is a finite depth > 0 and s is finite. O(1).
template <typename Scalar>
void check_point_and_depth(const Vector2<Scalar>& s, Scalar z, const char* where) {
  using std::isfinite;
  if (!(isfinite(z) && z > Scalar(0) && isfinite(s.x()) && isfinite(s.y()))) {
    raise_bad_point_or_depth(s, z, where);
  }
}

}  // namespace detail

/// @brief 2x6 interaction matrix of a normalised point s = (X, Y) at depth z.
/// @param[in] s  normalised image point.
/// @param[in] z  depth of the point in the camera frame, metres, finite and > 0.
/// @throws vpc::InvalidArgument if z is not finite and positive, or s is not finite.
/// @note Paper eq. (7).
template <typename Scalar>
Matrix26<Scalar> interaction_matrix(const Vector2<Scalar>& s, Scalar z) {
  detail::check_point_and_depth(s, z, "interaction_matrix");
  const Scalar X = s.x();
  const Scalar Y = s.y();
  const Scalar iz = Scalar(1) / z;
  Matrix26<Scalar> L;
  L << -iz, Scalar(0), X * iz, X * Y, -(Scalar(1) + X * X), Y,  //
      Scalar(0), -iz, Y * iz, Scalar(1) + Y * Y, -X * Y, -X;
  return L;
}

/// @brief Stacked 2N x 6 interaction matrix of a target of N points.
/// @param[in]  S       features (X_1, Y_1, ..., X_N, Y_N), size 2N.
/// @param[in]  depths  depths (z_1, ..., z_N), size N, each finite and > 0.
/// @param[out] L       resized to 2N x 6 (no allocation if already that size).
/// @throws vpc::InvalidArgument on a size mismatch, a non-finite feature or a bad depth, naming
///         the entry.
template <typename Scalar, typename DerivedS, typename DerivedZ>
void stacked_interaction_matrix(const Eigen::MatrixBase<DerivedS>& S,
                                const Eigen::MatrixBase<DerivedZ>& depths,
                                MatrixX<Scalar>& L) {
  constexpr const char* kWhere = "stacked_interaction_matrix";
  VPC_CHECK_SIZE(kWhere, "features S (2 per depth)", 2 * depths.size(), S.size());
  for (Index i = 0; i < depths.size(); ++i) {
    using std::isfinite;
    const Scalar z = depths(i);
    VPC_CHECK(isfinite(z) && z > Scalar(0), kWhere,
              "depths[" + std::to_string(i) + "] = " + detail::to_text(static_cast<double>(z)) +
                  "; expected a finite depth > 0 m (the point must be in front of the camera)");
    VPC_CHECK(isfinite(S(2 * i)) && isfinite(S(2 * i + 1)), kWhere,
              "features S[" + std::to_string(2 * i) + ", " + std::to_string(2 * i + 1) +
                  "] = " + detail::vector_text(Vector2<Scalar>(S(2 * i), S(2 * i + 1))) +
                  "; expected finite normalised coordinates");
  }
  L.resize(S.size(), 6);
  for (Index i = 0; i < depths.size(); ++i) {
    L.template middleRows<2>(2 * i) =
        interaction_matrix<Scalar>(Vector2<Scalar>(S(2 * i), S(2 * i + 1)), depths(i));
  }
}

/// Returning form of stacked_interaction_matrix().
template <typename Scalar>
MatrixX<Scalar> stacked_interaction_matrix(const VectorX<Scalar>& S,
                                           const VectorX<Scalar>& depths) {
  MatrixX<Scalar> L;
  stacked_interaction_matrix<Scalar>(S, depths, L);
  return L;
}

/// @brief Feature velocity s_dot = L(s, z) T and its derivatives with respect to s and z.
/// @param[in]  s         normalised image point.
/// @param[in]  z         depth, finite and > 0.
/// @param[in]  T         camera twist (v, w) in the camera frame.
/// @param[out] J_sd_s    optional 2x2 d(s_dot)/ds at fixed T and z.
/// @param[out] J_sd_z    optional 2x1 d(s_dot)/dz at fixed T and s.
/// @throws vpc::InvalidArgument if z is not finite and positive, or s is not finite. T is not
///         checked: a non-finite twist gives a non-finite velocity.
/// @note Paper eq. (6)-(7).
template <typename Scalar>
Vector2<Scalar> feature_velocity(const Vector2<Scalar>& s,
                                 Scalar z,
                                 const Vector6<Scalar>& T,
                                 Matrix2<Scalar>* J_sd_s = nullptr,
                                 Vector2<Scalar>* J_sd_z = nullptr) {
  detail::check_point_and_depth(s, z, "feature_velocity");
  const Scalar X = s.x();
  const Scalar Y = s.y();
  const Scalar iz = Scalar(1) / z;
  const Scalar vx = T(0), vy = T(1), vz = T(2), wx = T(3), wy = T(4), wz = T(5);
  Vector2<Scalar> sd;
  sd.x() = -vx * iz + X * vz * iz + X * Y * wx - (Scalar(1) + X * X) * wy + Y * wz;
  sd.y() = -vy * iz + Y * vz * iz + (Scalar(1) + Y * Y) * wx - X * Y * wy - X * wz;
  if (J_sd_s != nullptr) {
    *J_sd_s << vz * iz + Y * wx - Scalar(2) * X * wy, X * wx + wz,  //
        -Y * wy - wz, vz * iz + Scalar(2) * Y * wx - X * wy;
  }
  if (J_sd_z != nullptr) {
    const Scalar iz2 = iz * iz;
    *J_sd_z << (vx - X * vz) * iz2, (vy - Y * vz) * iz2;
  }
  return sd;
}

/// @brief Depth velocity of a static point seen by a moving camera: z_dot = -v_z - z (w_x Y - w_y
/// X).
/// @param[in]  s       the normalised image point (X, Y).
/// @param[in]  z       its depth, metres (> 0).
/// @param[in]  T       the camera twist (v, w) in the camera frame.
/// @param[out] J_zd_s  optional 1x2 d(z_dot)/ds.
/// @param[out] J_zd_z  optional d(z_dot)/dz.
/// @throws vpc::InvalidArgument as feature_velocity() (z finite and > 0, s finite; T unchecked).
template <typename Scalar>
Scalar depth_velocity(const Vector2<Scalar>& s,
                      Scalar z,
                      const Vector6<Scalar>& T,
                      Eigen::Matrix<Scalar, 1, 2>* J_zd_s = nullptr,
                      Scalar* J_zd_z = nullptr) {
  detail::check_point_and_depth(s, z, "depth_velocity");
  const Scalar X = s.x();
  const Scalar Y = s.y();
  if (J_zd_s != nullptr) *J_zd_s << z * T(4), -z * T(3);
  if (J_zd_z != nullptr) *J_zd_z = -(T(3) * Y - T(4) * X);
  return -T(2) - z * (T(3) * Y - T(4) * X);
}

}  // namespace vpc
