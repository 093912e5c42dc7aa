/// @file
/// @brief The paper's joint convention for the PR2 arms, its mapping to the URDF convention of
/// models/pr2_arms.urdf, and the joint configurations of the paper's simulations (§5).
///
/// The paper (§5) gives its configurations in a convention that differs from the PR2 description:
/// taken literally, the lift value pi/2 violates the URDF lift limit 1.3963 and the positive elbow
/// and wrist flexions violate their URDF upper limit 0. docs/pr2_arms.md ("Proposed mapping")
/// derives the only sign/offset combination that puts every paper configuration inside the hard
/// URDF limits and matches every scenario description:
///
///     q_urdf = s ⊙ q_paper + o,  s = (+1, -1, +1, -1, +1, -1, +1),  o = (0, pi/2, 0, 0, 0, 0, 0),
///
/// the same for both arms. In the paper's terms the lift is measured from the arm hanging straight
/// down and is positive when raising (pi/2 = horizontal, forward), elbow and wrist flexions are
/// positive, and pan and rolls keep the URDF sign. The signs of joints 5 and 7 cannot be told apart
/// from the paper (continuous joints, only 0 or pi appear); +1 is used.
///
/// Joint vectors of several arms are stacked arm after arm, 7 values each. In the paper,
/// Q = [Q_1; Q_2] with arm 1 = the **right** arm (prefix r_) and arm 2 = the left arm (l_), see
/// docs/pr2_arms.md ("Which arm is arm 1").
#pragma once

#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// Number of joints of one PR2 arm (pan, lift, upper-arm roll, elbow flex, forearm roll, wrist
/// flex, wrist roll).
inline constexpr Index kPr2ArmDof = 7;

/// Sign s of the paper-to-URDF mapping q_urdf = s ⊙ q_paper + o (docs/pr2_arms.md, "Proposed
/// mapping").
inline constexpr std::array<double, 7> kPr2PaperSign = {+1.0, -1.0, +1.0, -1.0, +1.0, -1.0, +1.0};

/// Offset o of the paper-to-URDF mapping: the lift is offset by pi/2 (docs/pr2_arms.md).
inline constexpr std::array<double, 7> kPr2PaperOffset = {
    0.0, 1.5707963267948966, 0.0, 0.0, 0.0, 0.0, 0.0};

/// The sign vector s = (+1, -1, +1, -1, +1, -1, +1) of one arm, as an Eigen 7-vector.
inline Eigen::Matrix<double, 7, 1> pr2_paper_sign() {
  return Eigen::Map<const Eigen::Matrix<double, 7, 1>>(kPr2PaperSign.data());
}

/// The offset vector o = (0, pi/2, 0, 0, 0, 0, 0) of one arm, as an Eigen 7-vector.
inline Eigen::Matrix<double, 7, 1> pr2_paper_offset() {
  return Eigen::Map<const Eigen::Matrix<double, 7, 1>>(kPr2PaperOffset.data());
}

namespace detail {

/// Checks that `q` holds a positive multiple of 7 finite values; throws vpc::InvalidArgument.
VPC_INLINE void check_pr2_joint_vector(const char* where,
                                       const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace detail

/// @brief Maps a joint vector from the paper's convention to the URDF convention of
/// models/pr2_arms.urdf: q_urdf = s ⊙ q_paper + o, arm by arm.
/// @param[in] q_paper  7 values (one arm) or a multiple of 7 (several arms, arm 1 first), rad.
/// @return the URDF joint vector, same size.
/// @throws vpc::InvalidArgument if the size is not a positive multiple of 7 or a value is not
///         finite (the message names the index).
/// @note docs/pr2_arms.md, "Proposed mapping"; paper §5.
VPC_INLINE Eigen::VectorXd paper_to_urdf(const Eigen::Ref<const Eigen::VectorXd>& q_paper);

/// @brief Inverse of paper_to_urdf(): q_paper = s ⊙ (q_urdf - o), i.e. per arm
/// (q1, pi/2 - q2, q3, -q4, q5, -q6, q7).
/// @param[in] q_urdf  7 values (one arm) or a multiple of 7 (several arms, arm 1 first), rad.
/// @return the joint vector in the paper's convention, same size.
/// @throws vpc::InvalidArgument if the size is not a positive multiple of 7 or a value is not
///         finite (the message names the index).
/// @note docs/pr2_arms.md, "Proposed mapping".
VPC_INLINE Eigen::VectorXd urdf_to_paper(const Eigen::Ref<const Eigen::VectorXd>& q_urdf);

namespace detail {

inline constexpr double kPr2Pi = kPi;

/// Builds the 14-vector [arm 1 (right) | arm 2 (left)].
inline Eigen::VectorXd pr2_two_arms(const std::array<double, 14>& values) {
  return Eigen::Map<const Eigen::Matrix<double, 14, 1>>(values.data());
}

}  // namespace detail

/// @name The paper's configurations (paper convention, 14 values = [right arm | left arm])
/// Map them with paper_to_urdf() before using them with models/pr2_arms.urdf. The readings,
/// including the typo fixes, are those of docs/pr2_arms.md ("The paper's configurations").
/// @{

/// @brief q_init of §5, the start of every simulation but §5.5:
/// [0 pi/2 0 0 0 0 0 | 0 pi/2 0 0 0 0 0]. The paper prints only 12 values (typo); each arm is read
/// as (0, pi/2, 0, 0, 0, 0, 0), which maps to the all-zero URDF configuration (both arms straight
/// forward).
VPC_INLINE Eigen::VectorXd pr2_paper_q_init();

/// @brief q* of §5.1 (comparison of the prediction models):
/// [-pi/8 pi/2 0 0 0 0 0 | 0 pi/2 0 0 0 0 0]. The paper prints only 12 values (typo), read as
/// in docs/pr2_arms.md: only the right pan moves.
VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_1();

/// @brief q* of §5.2 (collision-free scenario):
/// [-pi/16 3pi/8 0 pi/4 0 pi/8 0 | pi/16 pi/2 pi/4 pi/8 0 0 0].
VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_2();

/// @brief q* of §5.3 (auto-collision scenario, the arms cross):
/// [pi/16 3pi/8 0 pi/4 0 pi/8 0 | -pi/16 pi/2 pi/4 pi/8 0 0 0].
VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_3();

/// @brief q* of §5.4 (external collision scenario, obstacle on the right-arm path): the same
/// configuration as §5.2, [-pi/16 3pi/8 0 pi/4 0 pi/8 0 | pi/16 pi/2 pi/4 pi/8 0 0 0].
inline Eigen::VectorXd pr2_paper_q_star_5_4() { return pr2_paper_q_star_5_2(); }

/// @brief q_init of §5.5 (auto/external-collision scenario):
/// [-pi/8 3pi/8 0 pi/4 0 pi/8 0 | pi/16 pi/2 pi/4 pi/8 0 0 0].
VPC_INLINE Eigen::VectorXd pr2_paper_q_init_5_5();

/// @brief q* of §5.5 (auto/external-collision scenario):
/// [pi/20 pi/2 -pi/2 pi/6 pi pi/4 0 | -pi/20 pi/2 pi/2 pi/6 0 0 0]. Arm 1's roll -pi/2 is only in
/// the right arm's range [-3.9, 0.8], arm 2's +pi/2 only in the left arm's [-0.8, 3.9]. With the
/// mapping, the two forearms intersect at this q*: the controller must keep away from it.
VPC_INLINE Eigen::VectorXd pr2_paper_q_star_5_5();

/// @}

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/kinematics/pr2_convention.hxx>
#endif
