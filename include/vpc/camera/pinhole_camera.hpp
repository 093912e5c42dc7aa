/// @file
/// @brief Pinhole projection of camera-frame points to normalised image coordinates, its analytic
/// derivative, back-projection with a depth, and an optional pixel intrinsics layer.
/// @note Paper eq. (1), with f = 1 for normalised coordinates.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// Outcome of a projection. Only `Ok` writes the outputs.
enum class ProjectionStatus {
  Ok,              ///< z > min_depth and the image point is finite.
  NonFiniteInput,  ///< a coordinate of the point is NaN or infinite.
  BehindCamera,    ///< z <= 0: the point is at or behind the optical centre.
  TooClose,        ///< 0 < z < min_depth, or x/z or y/z overflows the scalar type.
};

/// Human-readable name of a ProjectionStatus.
VPC_INLINE const char* to_string(ProjectionStatus status);

/// @brief Projects a point of the camera frame to normalised image coordinates s = (x/z, y/z).
/// @param[in]  cam_p      point in the camera frame (z along the optical axis), metres.
/// @param[out] s          normalised image point; written only when the status is Ok.
/// @param[out] J_s_p      optional 2x3 derivative ds/d(cam_p); written only when the status is Ok.
/// @param[in]  min_depth  smallest accepted depth (>= 0); 0 accepts any z > 0 whose image is
/// finite.
/// @return Ok, or the reason why the point has no image. Outputs are left untouched otherwise, so
///         no inf or NaN ever leaves this function.
/// @throws vpc::InvalidArgument if min_depth is negative or not finite (a caller's option, not a
///         run-time outcome; a point without an image never throws).
/// @note Paper eq. (1).
template <typename Scalar>
ProjectionStatus project(const Vector3<Scalar>& cam_p,
                         Vector2<Scalar>* s,
                         Matrix23<Scalar>* J_s_p = nullptr,
                         Scalar min_depth = Scalar(0)) {
  using std::isfinite;
  VPC_CHECK(isfinite(min_depth) && min_depth >= Scalar(0), "project",
            "min_depth = " + detail::to_text(static_cast<double>(min_depth)) +
                "; expected a finite depth >= 0 m (0 accepts any point in front of the camera)");
  if (!isfinite(cam_p.x()) || !isfinite(cam_p.y()) || !isfinite(cam_p.z())) {
    return ProjectionStatus::NonFiniteInput;
  }
  const Scalar z = cam_p.z();
  if (!(z > Scalar(0))) return ProjectionStatus::BehindCamera;
  if (z < min_depth) return ProjectionStatus::TooClose;
  const Scalar inv_z = Scalar(1) / z;
  const Scalar X = cam_p.x() * inv_z;
  const Scalar Y = cam_p.y() * inv_z;
  // The derivative holds X/z and 1/z: it must be finite too, or the caller would get a silent inf.
  if (!isfinite(inv_z) || !isfinite(X * inv_z) || !isfinite(Y * inv_z)) {
    return ProjectionStatus::TooClose;
  }
  if (s != nullptr) *s << X, Y;
  if (J_s_p != nullptr) {
    *J_s_p << inv_z, Scalar(0), -X * inv_z,  //
        Scalar(0), inv_z, -Y * inv_z;
  }
  return ProjectionStatus::Ok;
}

/// @brief Projection that throws vpc::GeometryError when the point has no image.
/// @see project()
template <typename Scalar>
Vector2<Scalar> project_or_throw(const Vector3<Scalar>& cam_p,
                                 Matrix23<Scalar>* J_s_p = nullptr,
                                 Scalar min_depth = Scalar(0)) {
  Vector2<Scalar> s;
  const ProjectionStatus status = project(cam_p, &s, J_s_p, min_depth);
  if (status != ProjectionStatus::Ok) {
    detail::raise<GeometryError>(
        "project", "camera point cam_p = " + detail::vector_text(cam_p) + ": " + to_string(status) +
                       "; expected finite coordinates with a depth z > " +
                       detail::to_text(static_cast<double>(min_depth)) +
                       " m (the point must be in front of the camera; use project() to get a "
                       "status instead of an exception)");
  }
  return s;
}

/// @brief Back-projects a normalised image point with its depth: cam_p = z (X, Y, 1).
/// @param[in]  s      normalised image point.
/// @param[in]  z      depth along the optical axis, metres; must be finite and > 0.
/// @param[out] J_p_s  optional 3x2 derivative d(cam_p)/ds.
/// @param[out] J_p_z  optional 3x1 derivative d(cam_p)/dz.
/// @throws vpc::InvalidArgument if z is not finite and positive, or s is not finite.
template <typename Scalar>
Vector3<Scalar> back_project(const Vector2<Scalar>& s,
                             Scalar z,
                             Eigen::Matrix<Scalar, 3, 2>* J_p_s = nullptr,
                             Vector3<Scalar>* J_p_z = nullptr) {
  using std::isfinite;
  VPC_CHECK(isfinite(z) && z > Scalar(0), "back_project",
            "depth z = " + detail::to_text(static_cast<double>(z)) +
                "; expected a finite depth > 0 m (the point must be in front of the camera)");
  VPC_CHECK(isfinite(s.x()) && isfinite(s.y()), "back_project",
            "image point s = " + detail::vector_text(s) +
                "; expected finite normalised coordinates (X, Y) = (x/z, y/z)");
  if (J_p_s != nullptr) {
    *J_p_s << z, Scalar(0), Scalar(0), z, Scalar(0), Scalar(0);
  }
  if (J_p_z != nullptr) *J_p_z << s.x(), s.y(), Scalar(1);
  return Vector3<Scalar>(z * s.x(), z * s.y(), z);
}

/// @brief Pixel intrinsics: u = fx X + cx, v = fy Y + cy, for users who work in pixels.
///
/// Invariant: fx > 0, fy > 0, all four values finite (checked by make()).
template <typename Scalar = double>
struct PixelIntrinsics {
  Scalar fx = Scalar(1);  ///< focal length along u, pixels.
  Scalar fy = Scalar(1);  ///< focal length along v, pixels.
  Scalar cx = Scalar(0);  ///< principal point u, pixels.
  Scalar cy = Scalar(0);  ///< principal point v, pixels.

  /// Validated construction. @throws vpc::InvalidArgument naming the bad field.
  static PixelIntrinsics make(Scalar fx_, Scalar fy_, Scalar cx_, Scalar cy_) {
    using std::isfinite;
    VPC_CHECK(isfinite(fx_) && fx_ > Scalar(0), "PixelIntrinsics",
              "fx = " + detail::to_text(static_cast<double>(fx_)) +
                  "; expected a finite focal length > 0 pixels");
    VPC_CHECK(isfinite(fy_) && fy_ > Scalar(0), "PixelIntrinsics",
              "fy = " + detail::to_text(static_cast<double>(fy_)) +
                  "; expected a finite focal length > 0 pixels");
    VPC_CHECK(isfinite(cx_) && isfinite(cy_), "PixelIntrinsics",
              "principal point (cx, cy) = " + detail::vector_text(Vector2<Scalar>(cx_, cy_)) +
                  "; expected finite pixel coordinates");
    return PixelIntrinsics{fx_, fy_, cx_, cy_};
  }

  /// Normalised image point to pixels; optional 2x2 derivative d(px)/ds.
  Vector2<Scalar> to_pixels(const Vector2<Scalar>& s, Matrix2<Scalar>* J_px_s = nullptr) const {
    if (J_px_s != nullptr) *J_px_s << fx, Scalar(0), Scalar(0), fy;
    return Vector2<Scalar>(fx * s.x() + cx, fy * s.y() + cy);
  }

  /// Pixels to normalised image point; optional 2x2 derivative ds/d(px).
  /// @throws vpc::InvalidArgument if fx or fy is not > 0 (intrinsics not built by make()).
  Vector2<Scalar> to_normalized(const Vector2<Scalar>& px,
                                Matrix2<Scalar>* J_s_px = nullptr) const {
    VPC_CHECK(fx > Scalar(0) && fy > Scalar(0), "PixelIntrinsics::to_normalized",
              "focal lengths (fx, fy) = " + detail::vector_text(Vector2<Scalar>(fx, fy)) +
                  "; expected both > 0 pixels (build the intrinsics with make())");
    if (J_s_px != nullptr) *J_s_px << Scalar(1) / fx, Scalar(0), Scalar(0), Scalar(1) / fy;
    return Vector2<Scalar>((px.x() - cx) / fx, (px.y() - cy) / fy);
  }

  /// Projects a camera-frame point straight to pixels. Same status contract as project().
  ProjectionStatus project_to_pixels(const Vector3<Scalar>& cam_p,
                                     Vector2<Scalar>* px,
                                     Matrix23<Scalar>* J_px_p = nullptr) const {
    Vector2<Scalar> s;
    Matrix23<Scalar> J_s_p;
    const ProjectionStatus status = project(cam_p, &s, J_px_p != nullptr ? &J_s_p : nullptr);
    if (status != ProjectionStatus::Ok) return status;
    if (px != nullptr) *px = to_pixels(s);
    if (J_px_p != nullptr) {
      J_px_p->row(0) = fx * J_s_p.row(0);
      J_px_p->row(1) = fy * J_s_p.row(1);
    }
    return status;
  }
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/camera/pinhole_camera.hxx>
#endif
