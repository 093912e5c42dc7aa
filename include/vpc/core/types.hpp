/// @file
/// @brief Eigen aliases and the conventions shared by the whole library.
///
/// Conventions (stated once, here):
/// - Units are SI: metres, seconds, radians, rad/s.
/// - Image points are *normalised* coordinates (X, Y) = (x/z, y/z) (paper eq. 1 with f = 1) unless
/// a
///   type says pixels (see PixelIntrinsics).
/// - A camera twist is (v_x, v_y, v_z, w_x, w_y, w_z): linear velocity first, expressed in the
/// camera
///   frame (paper eq. 5-7).
/// - Frames and transforms are named `a_T_b` (maps points of frame b into frame a); points `a_p`.
/// - Jacobians are named `J_<out>_<in>` (= d out / d in).
/// - Joint vectors are in the URDF convention of the model file; see kinematics/pr2_convention.hpp
/// for
///   the paper's convention.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vpc {

/// π, to the precision of a double.
inline constexpr double kPi = 3.14159265358979323846;

template <typename Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
template <typename Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <typename Scalar>
using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
template <typename Scalar>
using Matrix23 = Eigen::Matrix<Scalar, 2, 3>;
template <typename Scalar>
using Matrix26 = Eigen::Matrix<Scalar, 2, 6>;
template <typename Scalar>
using Matrix6X = Eigen::Matrix<Scalar, 6, Eigen::Dynamic>;
template <typename Scalar>
using Matrix3X = Eigen::Matrix<Scalar, 3, Eigen::Dynamic>;
template <typename Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using Isometry3 = Eigen::Transform<Scalar, 3, Eigen::Isometry>;

using Vec2 = Vector2<double>;
using Vec3 = Vector3<double>;
using Vec6 = Vector6<double>;
using VecX = VectorX<double>;
using Mat3 = Matrix3<double>;
using Mat23 = Matrix23<double>;
using Mat26 = Matrix26<double>;
using Mat6X = Matrix6X<double>;
using Mat3X = Matrix3X<double>;
using MatX = MatrixX<double>;
/// A rigid transform `a_T_b`.
using Pose = Isometry3<double>;

/// Index type used for sizes and indices, as in Eigen.
using Index = Eigen::Index;

}  // namespace vpc
