/// @file
/// @brief The resolved-rate law of image-based visual servoing, q_dot = -gain (L J)^+ (s - s*),
/// with the current interaction matrix L (eq. 7) and camera Jacobian J (eq. 5), scaled so that no
/// joint exceeds a velocity bound. VpcController starts a cold solve from it (held over the
/// horizon), and IbvsController applies it as the classical baseline.
#pragma once

#include <algorithm>
#include <cmath>

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/jacobi_svd.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// @brief One arm's resolved-rate command. State: work space sized once for the model and the
/// number of points, so command() does not allocate. The model must outlive the object.
class ResolvedRate {
 public:
  /// @throws vpc::InvalidArgument if points < 1.
  ResolvedRate(const ArmModel<double>& model, Index points)
      : model_(model),
        data_(model),
        points_(points),
        L_(2 * points, 6),
        J_(6, model.dof()),
        A_(2 * points, model.dof()),
        svd_(2 * points, model.dof()),
        e_(2 * points),
        dq_(VecX::Zero(model.dof())) {
    VPC_CHECK(points >= 1, "ResolvedRate",
              "points = " + std::to_string(points) + "; expected >= 1 target point");
  }

  /// @brief q_dot = -gain (L(s, z) J(q))^+ (s - s_star), the least-norm least-squares solution,
  /// then scaled down uniformly (its direction kept) so that max_i |q_dot_i| <= bound.
  /// @param[in] q       joints, dof.
  /// @param[in] s       current features, 2N, normalised.
  /// @param[in] z       depths used in L, N, each > 0 (measured, or z*).
  /// @param[in] s_star  desired features, 2N.
  /// @param[in] gain    lambda > 0, 1/s: the error decays as exp(-gain t) while unsaturated.
  /// @param[in] bound   velocity bound > 0, rad/s.
  /// @return the command, valid until the next call.
  /// @throws vpc::InvalidArgument on a size mismatch, a non-finite value or a depth <= 0.
  const VecX& command(const Eigen::Ref<const VecX>& q,
                      const Eigen::Ref<const VecX>& s,
                      const Eigen::Ref<const VecX>& z,
                      const Eigen::Ref<const VecX>& s_star,
                      double gain,
                      double bound);

  /// @brief The image Jacobian A = L(s, z) J(q) (2N x dof) at a state, kept for rate().
  /// @throws vpc::InvalidArgument on a size mismatch, a non-finite value or a depth <= 0.
  const MatX& linearize(const Eigen::Ref<const VecX>& q,
                        const Eigen::Ref<const VecX>& s,
                        const Eigen::Ref<const VecX>& z);

  /// @brief -gain A^+ e at the last linearize(), scaled down uniformly so that no joint exceeds
  /// bound: the rate that removes the image error e (2N) in 1/gain seconds to first order.
  /// @return the command, valid until the next call.
  /// @throws vpc::InvalidArgument for a gain or bound that is not finite and > 0, or an e of
  /// another size than 2N.
  const VecX& rate(const Eigen::Ref<const VecX>& e, double gain, double bound);

 private:
  static constexpr double kRelativeRankThreshold = 1e-9;

  const ArmModel<double>& model_;
  ArmData<double> data_;
  Index points_;
  MatX L_;
  Mat6X J_;
  MatX A_;
  detail::SmallJacobiSvd svd_;  // of A_, at the last linearize()
  VecX e_;                      // feature error
  VecX dq_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/prediction/resolved_rate.hxx>
#endif
