/// @file
/// @brief Forward kinematics of one arm, the camera Jacobian and point Jacobians.
/// @note Paper eq. (2)-(3) (camera pose from the joints) and eq. (5) (T_c = J q_dot).
///
/// Model/Data split, as in pinocchio: ArmModel is immutable and built once from a URDF chain;
/// ArmData holds every result of forward_kinematics() and is sized once, so that a control loop
/// reuses it without allocating.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/camera_axes.hpp>
#include <vpc/parsers/urdf.hpp>

namespace vpc {

/// @brief Immutable kinematic model of one serial arm, from its base link to its camera link.
///
/// Invariants: dof() >= 0 variable joints in chain order; unit axes; lower <= upper, with
/// -inf/+inf for continuous joints; velocity limits > 0 (inf when the URDF gives none).
template <typename Scalar = double>
class ArmModel {
 public:
  /// Builds the model from a chain read by parse_urdf_chain_file() or parse_urdf_chain_string(),
  /// or assembled by hand; its tip is taken as the camera's optical frame as it is (see
  /// apply_camera_axes()).
  /// @throws vpc::ModelError if the chain breaks the invariants of ChainDescription (a non-finite
  ///         transform, an axis that is not a unit vector, lower > upper or a NaN limit, a
  ///         velocity limit that is not > 0, a link whose body is not in [-1, dof) or whose
  ///         body_T_link is not finite), naming the joint or link.
  explicit ArmModel(ChainDescription chain) : chain_(std::move(chain)) {
    validate(chain_);
    const Index n = static_cast<Index>(chain_.joints.size());
    lower_.resize(n);
    upper_.resize(n);
    velocity_.resize(n);
    parent_T_joint_.reserve(static_cast<std::size_t>(n));
    axis_.resize(3, n);
    for (Index i = 0; i < n; ++i) {
      const ChainJoint& j = chain_.joints[static_cast<std::size_t>(i)];
      lower_(i) = static_cast<Scalar>(j.lower);
      upper_(i) = static_cast<Scalar>(j.upper);
      velocity_(i) = static_cast<Scalar>(j.velocity_limit);
      parent_T_joint_.push_back(j.parent_T_joint.template cast<Scalar>());
      axis_.col(i) = j.axis.template cast<Scalar>();
    }
    last_T_tip_ = chain_.last_T_tip.template cast<Scalar>();
  }

  /// @brief Reads the arm base_link -> tip_link from a URDF file: its chain and the collision
  /// shapes of its links (parse_urdf_chain_file()), its tip made the camera's optical frame as
  /// options.camera_axes states (apply_camera_axes(); the default, CameraAxes::Auto, accepts a tip
  /// named `*optical_frame` or `*_optical` only).
  /// @throws vpc::ModelError as parse_urdf_chain_file() and apply_camera_axes().
  static ArmModel from_urdf_file(const std::string& path,
                                 const std::string& base_link,
                                 const std::string& tip_link,
                                 const UrdfOptions& options = {}) {
    return ArmModel(apply_camera_axes(parse_urdf_chain_file(path, base_link, tip_link, options),
                                      options.camera_axes));
  }
  /// @brief As from_urdf_file(), from a URDF in memory (relative mesh names need
  /// options.base_dir); `source_name` names it in messages.
  /// @throws vpc::ModelError as parse_urdf_chain_string() and apply_camera_axes().
  static ArmModel from_urdf_string(const std::string& xml,
                                   const std::string& base_link,
                                   const std::string& tip_link,
                                   const UrdfOptions& options = {},
                                   const std::string& source_name = "<string>") {
    return ArmModel(
        apply_camera_axes(parse_urdf_chain_string(xml, base_link, tip_link, options, source_name),
                          options.camera_axes));
  }

  /// Number of variable joints.
  Index dof() const { return lower_.size(); }
  /// The chain this model was built from (names, types, double-precision figures).
  const ChainDescription& chain() const { return chain_; }
  const std::string& base_link() const { return chain_.base_link; }
  const std::string& tip_link() const { return chain_.tip_link; }
  /// URDF name of joint i. @throws vpc::InvalidArgument if i is not in [0, dof).
  const std::string& joint_name(Index i) const {
    check_joint_index("ArmModel::joint_name", i);
    return joint(i).name;
  }
  /// Kind of joint i, i in [0, dof) (asserted in debug builds only: used by the hot paths).
  JointType joint_type(Index i) const { return joint(i).type; }
  /// True for a continuous joint, which has no position limits.
  /// @throws vpc::InvalidArgument if i is not in [0, dof).
  bool is_continuous(Index i) const {
    check_joint_index("ArmModel::is_continuous", i);
    return joint(i).type == JointType::Continuous;
  }
  /// Lower position limits (-inf for continuous joints).
  const VectorX<Scalar>& lower_limits() const { return lower_; }
  /// Upper position limits (+inf for continuous joints).
  const VectorX<Scalar>& upper_limits() const { return upper_; }
  /// Velocity limits from the URDF (+inf where none is given).
  const VectorX<Scalar>& velocity_limits() const { return velocity_; }
  /// Previous joint frame (or base) to joint i's frame at q_i = 0; i in [0, dof) (asserted).
  const Isometry3<Scalar>& parent_T_joint(Index i) const {
    VPC_ASSERT(i >= 0 && i < dof(), "ArmModel::parent_T_joint: joint index out of range");
    return parent_T_joint_[static_cast<std::size_t>(i)];
  }
  /// Unit axis of joint i in its own frame; i in [0, dof) (asserted).
  Vector3<Scalar> axis(Index i) const { return axis_.col(i); }
  /// Last joint frame to the tip (camera) frame.
  const Isometry3<Scalar>& last_T_tip() const { return last_T_tip_; }

  /// Where the arm's base link stands in the world frame F_b that every arm, obstacle and target
  /// shares: forward_kinematics() starts from it. Identity unless set by placed().
  const Isometry3<Scalar>& world_T_base() const { return world_T_base_; }
  /// Whether world_T_base() is the identity (the base link is the world frame).
  bool at_origin() const { return at_origin_; }

  /// @brief The same arm with its base link placed at `world_T_base` in the world frame, for arms
  /// described in separate files or several copies of one file (two UR5 arms on one cell).
  /// @throws vpc::ModelError if world_T_base is not a rigid transform: a finite translation and a
  ///         rotation whose columns are orthonormal to 1e-9 with determinant +1 (a scaled, sheared
  ///         or mirrored frame), naming the base link.
  ArmModel placed(const Pose& world_T_base) const {
    check_rigid(world_T_base, "ArmModel::placed",
                "world_T_base of the arm based at '" + chain_.base_link + "'");
    ArmModel out = *this;
    out.world_T_base_ = world_T_base.template cast<Scalar>();
    out.at_origin_ = world_T_base.matrix() == Eigen::Matrix4d::Identity();
    return out;
  }

  /// @brief Throws vpc::ModelError unless T is a rigid transform (see placed()); `what` names it.
  static void check_rigid(const Pose& T, const char* where, const std::string& what) {
    const Mat3 R = T.linear();
    const double orthonormality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
    if (!T.matrix().allFinite() || !(orthonormality <= 1e-9) ||
        !(std::abs(R.determinant() - 1.0) <= 1e-9) ||
        !(T.matrix().row(3) - Eigen::RowVector4d(0, 0, 0, 1)).isZero(0.0)) {
      detail::raise<ModelError>(where, what + " is not a rigid transform (|R^T R - I| = " +
                                           detail::to_text(orthonormality) +
                                           ", det R = " + detail::to_text(R.determinant()) +
                                           "); expected a finite translation and a rotation "
                                           "(orthonormal, det +1)");
    }
  }

 private:
  const ChainJoint& joint(Index i) const {
    VPC_ASSERT(i >= 0 && i < dof(), "ArmModel: joint index out of range");
    return chain_.joints[static_cast<std::size_t>(i)];
  }

  void check_joint_index(const char* where, Index i) const {
    VPC_CHECK(i >= 0 && i < dof(), where,
              "joint index " + std::to_string(i) + " out of range; expected 0 .. " +
                  std::to_string(dof() - 1) + " (the model has " + std::to_string(dof()) +
                  " joints)");
  }

  static void validate(const ChainDescription& chain) {
    const char* where = "ArmModel";
    const std::string in = "chain '" + chain.base_link + "' -> '" + chain.tip_link + "' of " +
                           detail::where_in(chain.source);
    for (std::size_t i = 0; i < chain.joints.size(); ++i) {
      const ChainJoint& j = chain.joints[i];
      const std::string joint = in + ": joint " + std::to_string(i) + " '" + j.name + "'";
      if (!j.parent_T_joint.matrix().allFinite()) {
        detail::raise<ModelError>(where, joint +
                                             " has a non-finite parent_T_joint; expected a finite "
                                             "rigid transform");
      }
      if (!j.axis.allFinite() || !(std::abs(j.axis.norm() - 1.0) <= 1e-9)) {
        detail::raise<ModelError>(where, joint + " has axis " + detail::vector_text(j.axis) +
                                             "; expected a finite unit vector (normalise it)");
      }
      if (std::isnan(j.lower) || std::isnan(j.upper) || !(j.lower <= j.upper)) {
        detail::raise<ModelError>(
            where, joint + " has limits [lower, upper] = [" + detail::to_text(j.lower) + ", " +
                       detail::to_text(j.upper) + "]; expected lower <= upper (rad or m)");
      }
      if (!(j.velocity_limit > 0.0)) {
        detail::raise<ModelError>(
            where, joint + " has velocity_limit = " + detail::to_text(j.velocity_limit) +
                       "; expected a value > 0 (inf for none)");
      }
    }
    for (const LinkCollision& l : chain.links) {
      if (l.body < -1 || l.body >= static_cast<Index>(chain.joints.size()) ||
          !l.body_T_link.matrix().allFinite()) {
        detail::raise<ModelError>(
            where, in + ": link '" + l.link + "' has body " + std::to_string(l.body) +
                       (l.body_T_link.matrix().allFinite() ? "" : " and a non-finite body_T_link") +
                       "; expected a body in -1 .. " +
                       std::to_string(static_cast<long>(chain.joints.size()) - 1) +
                       " (-1: the base) and a finite body_T_link");
      }
    }
    if (!chain.last_T_tip.matrix().allFinite()) {
      detail::raise<ModelError>(
          where, in + ": last_T_tip is not finite; expected a finite rigid transform");
    }
  }

  ChainDescription chain_;
  VectorX<Scalar> lower_, upper_, velocity_;
  std::vector<Isometry3<Scalar>> parent_T_joint_;
  Matrix3X<Scalar> axis_;
  Isometry3<Scalar> last_T_tip_;
  Isometry3<Scalar> world_T_base_ = Isometry3<Scalar>::Identity();
  bool at_origin_ = true;
};

/// @brief Results of forward_kinematics() for one ArmModel, sized once at construction.
///
/// F_b is the world frame: the base link's frame placed by ArmModel::world_T_base() (the base link
/// itself when the arm is not placed). base_T_joint[i] is joint i's frame in F_b *after* its own
/// motion q_i; its origin is
/// the joint's origin and its rotation maps the joint axis to axes.col(i).
template <typename Scalar = double>
struct ArmData {
  explicit ArmData(const ArmModel<Scalar>& model)
      : q(VectorX<Scalar>::Zero(model.dof())),
        base_T_joint(static_cast<std::size_t>(model.dof()), Isometry3<Scalar>::Identity()),
        base_T_tip(Isometry3<Scalar>::Identity()),
        world_T_base(model.world_T_base()),
        axes(Matrix3X<Scalar>::Zero(3, model.dof())),
        origins(Matrix3X<Scalar>::Zero(3, model.dof())) {}

  VectorX<Scalar> q;                            ///< configuration of the last FK call.
  std::vector<Isometry3<Scalar>> base_T_joint;  ///< every joint frame in F_b (eq. 3).
  Isometry3<Scalar> base_T_tip;                 ///< tip (camera) frame in F_b.
  Isometry3<Scalar> world_T_base;               ///< the base link's frame in F_b (the model's).
  Matrix3X<Scalar> axes;                        ///< joint axes in F_b, one column per joint.
  Matrix3X<Scalar> origins;                     ///< joint origins in F_b, one column per joint.
};

/// @brief Forward kinematics: every joint frame and the tip frame in the world frame F_b, from
/// the arm's placement ArmModel::world_T_base().
/// @param[in]  model  the arm.
/// @param[in]  q      joint vector (URDF convention), size dof().
/// @param[out] data   results; must have been built for `model`.
/// @throws vpc::InvalidArgument on a size mismatch. q is not scanned for NaN (hot path: the
///         predictors call this at every stage); a non-finite q gives non-finite results, and the
///         callers that take q from outside (FeaturePredictor::predict(), Simulator, the
///         controller) validate it.
/// @note Paper eq. (3): H_{b/c}(q).
template <typename Scalar, typename Derived>
void forward_kinematics(const ArmModel<Scalar>& model,
                        const Eigen::MatrixBase<Derived>& q,
                        ArmData<Scalar>& data) {
  VPC_CHECK_SIZE("forward_kinematics", "joint vector q", model.dof(), q.size());
  VPC_CHECK_SIZE("forward_kinematics", "ArmData (built for another model?)", model.dof(),
                 data.q.size());
  data.q = q;
  data.world_T_base = model.world_T_base();
  Isometry3<Scalar> T = data.world_T_base;
  for (Index i = 0; i < model.dof(); ++i) {
    T = T * model.parent_T_joint(i);
    const Vector3<Scalar> axis = model.axis(i);
    if (model.joint_type(i) == JointType::Prismatic) {
      T.translation() += T.linear() * (axis * q(i));
    } else {
      T.linear() = T.linear() * Eigen::AngleAxis<Scalar>(q(i), axis).toRotationMatrix();
    }
    data.base_T_joint[static_cast<std::size_t>(i)] = T;
    data.axes.col(i) = T.linear() * axis;
    data.origins.col(i) = T.translation();
  }
  data.base_T_tip = T * model.last_T_tip();
}

/// @brief Linear-velocity Jacobian of a point rigidly attached to the body moved by joints
/// 0..body: base_p_dot = J q_dot, in the base frame.
/// @param[in]  model   the arm.
/// @param[in]  data    its forward kinematics (forward_kinematics()) at the joints of interest.
/// @param[in]  body    index of the last joint that moves the point, in [-1, dof-1] (-1: the base;
///                     dof-1: the last link, e.g. a point of the wrist-to-tool segment).
/// @param[in]  base_p  the point in F_b, at the configuration of the last FK call.
/// @param[out] J       resized to 3 x dof; columns after `body` are zero.
/// @throws vpc::InvalidArgument if body is out of range or data was built for another model
///         (base_p is not scanned for NaN: hot path).
template <typename Scalar>
void point_jacobian(const ArmModel<Scalar>& model,
                    const ArmData<Scalar>& data,
                    Index body,
                    const Vector3<Scalar>& base_p,
                    Matrix3X<Scalar>& J) {
  VPC_CHECK(body >= -1 && body < model.dof(), "point_jacobian",
            "body = " + std::to_string(body) + " out of range; expected -1 .. " +
                std::to_string(model.dof() - 1) +
                " (the last joint that moves the point; -1 for the base)");
  VPC_CHECK_SIZE("point_jacobian", "ArmData joints (built for another model?)", model.dof(),
                 data.axes.cols());
  J.setZero(3, model.dof());
  for (Index i = 0; i <= body; ++i) {
    if (model.joint_type(i) == JointType::Prismatic) {
      J.col(i) = data.axes.col(i);
    } else {
      J.col(i) = data.axes.col(i).cross(base_p - data.origins.col(i));
    }
  }
}

/// @brief Geometric Jacobian of the camera (tip) frame, T_c = J q_dot, with the twist
/// T_c = (v, w) of the camera expressed in the camera frame: the form that the interaction matrix
/// multiplies (s_dot = L J q_dot, paper eq. 8).
/// @param[in]  model  the arm.
/// @param[in]  data   its forward kinematics (forward_kinematics()) at the joints of interest.
/// @param[out] J      resized to 6 x dof.
/// @throws vpc::InvalidArgument if data was built for another model.
/// @note Paper eq. (5).
template <typename Scalar>
void camera_jacobian(const ArmModel<Scalar>& model,
                     const ArmData<Scalar>& data,
                     Matrix6X<Scalar>& J) {
  VPC_CHECK_SIZE("camera_jacobian", "ArmData joints (built for another model?)", model.dof(),
                 data.axes.cols());
  J.resize(6, model.dof());
  const Matrix3<Scalar> tip_R_base = data.base_T_tip.linear().transpose();
  const Vector3<Scalar> p = data.base_T_tip.translation();
  for (Index i = 0; i < model.dof(); ++i) {
    const Vector3<Scalar> a = data.axes.col(i);
    if (model.joint_type(i) == JointType::Prismatic) {
      J.col(i).template head<3>() = tip_R_base * a;
      J.col(i).template tail<3>().setZero();
    } else {
      J.col(i).template head<3>() = tip_R_base * a.cross(p - data.origins.col(i));
      J.col(i).template tail<3>() = tip_R_base * a;
    }
  }
}

}  // namespace vpc
