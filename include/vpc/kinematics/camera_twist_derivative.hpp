/// @file
/// @brief The camera twist T = J(q) q_dot of an arm (camera frame) and its analytic derivative
/// with respect to the joints, d(J(q) u)/dq at fixed u, used by the predictors' sensitivities.
/// @note Paper eq. (5); the derivative is that of the geometric Jacobian.
#pragma once

#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc::detail {

/// @brief Camera twist T = J(q) u in the camera frame, and optionally J(q) and d(J(q) u)/dq.
///
/// Let c_b and w_b be the base-frame columns of joint b (revolute: w_b = axis a_b,
/// c_b = a_b x (p - o_b), p the camera origin; prismatic: w_b = 0, c_b = a_b), and the prefix sums
/// V_a = sum_{b<=a} c_b u_b, W_a = sum_{b<=a} w_b u_b. Joint a moves everything after it rigidly
/// (d c_b/dq_a = w_a x c_b for b > a) and moves the camera by c_a, and the camera frame turns by
/// w_a (d(R^T x)/dq_a = R^T (dx/dq_a - w_a x x)), which leaves, for the twist (v, w) = R^T (V, W):
///   d v/dq_a = R^T (W_a x c_a - w_a x V_a),   d w/dq_a = R^T (-w_a x W_a).
/// Cost: O(dof) cross products, in the same pass as the twist and the Jacobian.
/// @param[in]  model   the arm.
/// @param[in]  data    forward_kinematics() of `model` at q.
/// @param[in]  u       joint velocities, size dof.
/// @param[out] T       camera twist (v, w) in the camera frame.
/// @param[out] J       optional 6 x dof camera Jacobian (same as camera_jacobian()); must be sized.
/// @param[out] J_T_q   optional 6 x dof d(J(q) u)/dq at fixed u; must be sized.
/// @note Sizes are not checked: this is an internal hot-path helper.
template <typename Scalar, typename DerivedU>
void camera_twist_derivative(const ArmModel<Scalar>& model,
                             const ArmData<Scalar>& data,
                             const Eigen::MatrixBase<DerivedU>& u,
                             Vector6<Scalar>& T,
                             Matrix6X<Scalar>* J,
                             Matrix6X<Scalar>* J_T_q) {
  VPC_ASSERT(u.size() == model.dof(), "camera_twist_derivative: u has the wrong size");
  const Matrix3<Scalar> tip_R_base = data.base_T_tip.linear().transpose();
  const Vector3<Scalar> p = data.base_T_tip.translation();
  Vector3<Scalar> v_pre = Vector3<Scalar>::Zero();
  Vector3<Scalar> w_pre = Vector3<Scalar>::Zero();
  for (Index a = 0; a < model.dof(); ++a) {
    const bool prismatic = model.joint_type(a) == JointType::Prismatic;
    const Vector3<Scalar> axis = data.axes.col(a);
    const Vector3<Scalar> w_a = prismatic ? Vector3<Scalar>::Zero() : axis;
    const Vector3<Scalar> c_a =
        prismatic ? axis : Vector3<Scalar>(axis.cross(p - data.origins.col(a)));
    v_pre += c_a * u(a);
    w_pre += w_a * u(a);
    if (J != nullptr) {
      J->col(a).template head<3>().noalias() = tip_R_base * c_a;
      J->col(a).template tail<3>().noalias() = tip_R_base * w_a;
    }
    if (J_T_q != nullptr) {
      const Vector3<Scalar> dv = w_pre.cross(c_a) - w_a.cross(v_pre);
      const Vector3<Scalar> dw = -w_a.cross(w_pre);
      J_T_q->col(a).template head<3>().noalias() = tip_R_base * dv;
      J_T_q->col(a).template tail<3>().noalias() = tip_R_base * dw;
    }
  }
  T.template head<3>().noalias() = tip_R_base * v_pre;
  T.template tail<3>().noalias() = tip_R_base * w_pre;
}

}  // namespace vpc::detail
