/// @file
/// @brief Prediction of the point features of one arm's camera over a horizon of Np steps: the
/// global model and the local model integrated by Euler or by Runge-Kutta 4, each with the real or
/// the desired depth, with exact analytic sensitivities d features / d joint velocities.
/// @note Paper eq. (2)-(4) (global model), eq. (5)-(8) (local model), eq. (9) (Euler).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <vpc/camera/interaction_matrix.hpp>
#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/camera_twist_derivative.hpp>

namespace vpc {

/// Which prediction model of the paper's section 3.2 a FeaturePredictor runs.
enum class PredictionModel {
  Global,      ///< eq. (2)-(4): joints by eq. (2), camera poses from FK, back- and re-projection.
  LocalEuler,  ///< eq. (9): one explicit Euler step of eq. (8) per period.
  LocalRK4,    ///< eq. (8) integrated by classic Runge-Kutta 4, joints moving within the period.
};

/// Which depth a FeaturePredictor uses.
enum class DepthPolicy {
  Real,     ///< the measured depth z(k), propagated along the prediction with the point's motion.
  Desired,  ///< the constant desired depth z* of each point (section 3.2, "usability").
};

/// Outcome of FeaturePredictor::predict().
enum class PredictionStatus {
  Ok,                 ///< every predicted point stayed in front of the camera.
  PointBehindCamera,  ///< a predicted point reached z <= 0 (or its projection failed): the
                      ///< outputs stay finite but are meaningless for that point from then on.
};

/// Name of a PredictionModel ("Global", "LocalEuler", "LocalRK4"), usable as a table key.
VPC_INLINE const char* to_string(PredictionModel model);

/// Name of a DepthPolicy ("Real", "Desired").
VPC_INLINE const char* to_string(DepthPolicy depth);

/// Human-readable name of a PredictionStatus.
VPC_INLINE const char* to_string(PredictionStatus status);

/// @brief Predicts S(k+1) ... S(k+Np) of one camera of N points from S(k), Q(k) and the control
/// sequence Q_dot(k) ... Q_dot(k+Np-1), and, on request, the exact derivative of every predicted
/// feature with respect to every control input of the horizon.
///
/// Models (run-time choice):
/// - Global: Q(k+j) = Q(k) + T_s sum_{i<j} Q_dot(k+i) (eq. 2); each point is back-projected once
///   with its depth in the camera at k, and re-projected into the camera at k+j (eq. 3-4).
/// - LocalEuler: S(k+1) = S(k) + T_s L(S, z) J(Q(k)) Q_dot(k) (eq. 9).
/// - LocalRK4: eq. (8) integrated by classic RK4 over each period with the joints moving during the
///   period, Q(t) = Q(k) + t Q_dot(k): L and J are re-evaluated at the stages (FK at t = 0, T_s/2,
///   T_s; the FK at the end of a period is reused at the start of the next one).
///
/// Depth policies: Real propagates z with z_dot = -v_z - z (w_x Y - w_y X) (integrated like S);
/// Desired keeps z = z* constant in the local models and back-projects with z* in the global one.
/// depths() reports the depth the model used along the prediction: the propagated depth (local,
/// Real), z* (local, Desired), or the depth of the back-projected point in the predicted camera
/// (Global, either policy).
///
/// Sensitivities are forward sensitivities through the integration: per period, the step map
/// x(k+1) = Phi(x(k), Q(k), Q_dot(k)) of each point (x = (X, Y, z)) is differentiated through the
/// RK4 stages, including the dependence of J on Q (detail::camera_twist_derivative()), and, since
/// dQ(k+m)/dQ_dot(k+i) = T_s I for i < m,
///   dx(k+m+1)/dQ_dot(k+i) = Phi_x dx(k+m)/dQ_dot(k+i) + T_s Phi_Q.
/// The global model differentiates the re-projection: dS(k+j)/dQ = L(S, z) J(Q(k+j)).
///
/// Invariants: points() >= 1, horizon() >= 1; `model` outlives the predictor; every buffer is sized
/// at construction, so predict() does not allocate.
template <typename Scalar = double>
class FeaturePredictor {
 public:
  /// @brief Keeps a reference to `model` (which must outlive the predictor) and preallocates every
  /// buffer for `points` points and `horizon` steps.
  /// @param[in] model    the arm that carries the camera.
  /// @param[in] points   number N of point features, >= 1.
  /// @param[in] horizon  prediction horizon Np, >= 1.
  /// @throws vpc::InvalidArgument if points < 1 or horizon < 1.
  FeaturePredictor(const ArmModel<Scalar>& model, Index points, Index horizon)
      : model_(model),
        n_(model.dof()),
        points_(checked_positive(points, "points (number N of target points)")),
        horizon_(checked_positive(horizon, "horizon (prediction steps Np)")) {
    features_.setZero(2 * points_ * horizon_);
    depths_.setZero(points_ * horizon_);
    joints_.setZero(n_ * horizon_);
    jacobian_.setZero(2 * points_ * horizon_, n_ * horizon_);
    data_.reserve(3);
    for (int i = 0; i < 3; ++i) data_.emplace_back(model_);
    q_start_.setZero(n_);
    q_stage_.setZero(n_);
    J_.setZero(6, n_);
    D_.setZero(6, n_);
    tw_q_u_.setZero(18, 2 * n_);
    state_.setZero(3, points_);
    base_points_.setZero(3, points_);
    alive_.assign(static_cast<std::size_t>(points_), 1);
    sens_.setZero(3, points_ * n_ * horizon_);
    phi_x_.setZero(3, 3 * points_);
    phi_bar_.setZero(3 * points_, 18);
    phi_qu_.setZero(3 * points_, 2 * n_);
    row_tmp_.setZero(2, n_);
  }

  /// Number N of points.
  Index points() const { return points_; }
  /// Prediction horizon Np.
  Index horizon() const { return horizon_; }
  /// Number of joints of the arm.
  Index dof() const { return n_; }
  /// The arm model.
  const ArmModel<Scalar>& model() const { return model_; }

  /// @brief Runs one prediction over the horizon.
  /// @param[in] model   the prediction model.
  /// @param[in] depth   the depth policy.
  /// @param[in] s0      2N measured features at k, (X_1, Y_1, ..., X_N, Y_N), normalised.
  /// @param[in] z0      N depths at k, metres (used by DepthPolicy::Real; size always checked).
  /// @param[in] z_star  N desired depths, metres (used by DepthPolicy::Desired; size always
  ///                    checked).
  /// @param[in] q0      dof joints at k (URDF convention), rad.
  /// @param[in] dq      dof*Np control sequence, step-major (dq(k+i) = dq.segment(i*dof, dof)),
  ///                    rad/s.
  /// @param[in] dt      sampling period T_s > 0, s.
  /// @param[in] with_sensitivities  also compute jacobian().
  /// @param[in] drift   optional 2N image velocity of the target itself (a moving target), 1/s:
  ///                    added to every point's feature velocity (local models) or, times the
  ///                    time from k, to the re-projected features (global model). It does not
  ///                    depend on dq, so the sensitivities keep their form. Null: static.
  /// @return Ok, or PointBehindCamera when a predicted point reached z <= 0 or could not be
  ///         projected (the outputs stay finite; that point is frozen from the failing step on).
  /// @throws vpc::InvalidArgument on a size mismatch, dt <= 0, a non-finite input, or a used depth
  ///         that is not > 0. Never for a point that goes behind the camera during the prediction.
  /// @note Paper eq. (2)-(9). Does not allocate.
  PredictionStatus predict(PredictionModel model,
                           DepthPolicy depth,
                           const Eigen::Ref<const VectorX<Scalar>>& s0,
                           const Eigen::Ref<const VectorX<Scalar>>& z0,
                           const Eigen::Ref<const VectorX<Scalar>>& z_star,
                           const Eigen::Ref<const VectorX<Scalar>>& q0,
                           const Eigen::Ref<const VectorX<Scalar>>& dq,
                           Scalar dt,
                           bool with_sensitivities,
                           const VectorX<Scalar>* drift = nullptr) {
    check_inputs(depth, s0, z0, z_star, q0, dq, dt);
    VPC_CHECK(drift == nullptr || drift->size() == 2 * points_, "FeaturePredictor::predict",
              "drift has " + std::to_string(drift == nullptr ? 0 : drift->size()) +
                  " values; expected 2 per point (" + std::to_string(2 * points_) + ")");
    drift_ = drift != nullptr ? drift->data() : nullptr;
    const auto& z_used = depth == DepthPolicy::Real ? z0 : z_star;
    if (with_sensitivities) {
      jacobian_.setZero();
      sens_.setZero();
    }
    if (model == PredictionModel::Global) {
      return predict_global(s0, z_used, q0, dq, dt, with_sensitivities);
    }
    return predict_local(model == PredictionModel::LocalRK4, depth == DepthPolicy::Real, s0, z_used,
                         q0, dq, dt, with_sensitivities);
  }

  /// 2N*Np predicted features: S(k+1), ..., S(k+Np), each (X_1, Y_1, ..., X_N, Y_N).
  const VectorX<Scalar>& features() const { return features_; }
  /// @brief (2N*Np) x (dof*Np) derivative d features() / d dq, valid after predict(..., true).
  /// Block row j (step k+j+1), block column i (input k+i) is zero for i > j.
  const MatrixX<Scalar>& jacobian() const { return jacobian_; }
  /// N*Np depths along the prediction (see the class comment for what each model reports).
  const VectorX<Scalar>& depths() const { return depths_; }
  /// dof*Np joints Q(k+1), ..., Q(k+Np) from eq. (2).
  const VectorX<Scalar>& joints() const { return joints_; }

 private:
  using Vec2 = Vector2<Scalar>;
  using Vec3 = Vector3<Scalar>;
  using Vec6 = Vector6<Scalar>;
  using Mat3 = Matrix3<Scalar>;
  using Mat36 = Eigen::Matrix<Scalar, 3, 6>;
  using Mat3X = Matrix3X<Scalar>;
  using Mat3x18 = Eigen::Matrix<Scalar, 3, 18>;

  static Index checked_positive(Index value, const char* what) {
    VPC_CHECK(value >= 1, "FeaturePredictor",
              std::string(what) + " = " + std::to_string(value) + "; expected >= 1");
    return value;
  }

  // Names the first depth that is not finite and > 0. Cold: called once the fast check failed.
  [[noreturn]] __attribute__((noinline, cold)) static void raise_bad_depth(
      const char* where, const char* what, const Eigen::Ref<const VectorX<Scalar>>& z) {
    Index i = 0;
    using std::isfinite;
    while (i + 1 < z.size() && isfinite(z(i)) && z(i) > Scalar(0)) ++i;
    detail::raise(where, std::string(what) + "[" + std::to_string(i) +
                             "] = " + detail::to_text(static_cast<double>(z(i))) +
                             "; expected a finite depth > 0 m (the point must be in front of "
                             "the camera)");
  }

  void check_inputs(DepthPolicy depth,
                    const Eigen::Ref<const VectorX<Scalar>>& s0,
                    const Eigen::Ref<const VectorX<Scalar>>& z0,
                    const Eigen::Ref<const VectorX<Scalar>>& z_star,
                    const Eigen::Ref<const VectorX<Scalar>>& q0,
                    const Eigen::Ref<const VectorX<Scalar>>& dq,
                    Scalar dt) const {
    constexpr const char* kWhere = "FeaturePredictor::predict";
    VPC_CHECK_SIZE(kWhere, "s0 (measured features)", 2 * points_, s0.size());
    VPC_CHECK_SIZE(kWhere, "z0 (measured depths)", points_, z0.size());
    VPC_CHECK_SIZE(kWhere, "z_star (desired depths)", points_, z_star.size());
    VPC_CHECK_SIZE(kWhere, "q0 (joints)", n_, q0.size());
    VPC_CHECK_SIZE(kWhere, "dq (control sequence, dof*horizon)", n_ * horizon_, dq.size());
    using std::isfinite;
    VPC_CHECK(isfinite(dt) && dt > Scalar(0), kWhere,
              "dt = " + detail::to_text(static_cast<double>(dt)) +
                  "; expected a finite sampling period T_s > 0 s");
    // One pass over each input (a few dozen values): about 1% of the cheapest prediction.
    VPC_CHECK_FINITE(s0, kWhere, "s0 (measured features)",
                     "finite normalised coordinates (drop or re-measure the lost point)");
    VPC_CHECK_FINITE(q0, kWhere, "q0 (joints)", "finite joint values (rad or m)");
    VPC_CHECK_FINITE(dq, kWhere, "dq (control sequence)", "finite joint velocities (rad/s)");
    const auto& z_used = depth == DepthPolicy::Real ? z0 : z_star;
    if (!(z_used.allFinite() && (z_used.array() > Scalar(0)).all())) {
      raise_bad_depth(
          kWhere, depth == DepthPolicy::Real ? "z0 (measured depths)" : "z_star (desired depths)",
          z_used);
    }
  }

  // --- Global model (eq. 2-4) ---------------------------------------------------------------

  PredictionStatus predict_global(const Eigen::Ref<const VectorX<Scalar>>& s0,
                                  const Eigen::Ref<const VectorX<Scalar>>& z_bp,
                                  const Eigen::Ref<const VectorX<Scalar>>& q0,
                                  const Eigen::Ref<const VectorX<Scalar>>& dq,
                                  Scalar dt,
                                  bool sens) {
    PredictionStatus status = PredictionStatus::Ok;
    ArmData<Scalar>& data = data_[0];
    forward_kinematics(model_, q0, data);
    for (Index p = 0; p < points_; ++p) {
      const Vec2 s(s0(2 * p), s0(2 * p + 1));
      base_points_.col(p) = data.base_T_tip * back_project<Scalar>(s, z_bp(p));
    }
    Matrix6X<Scalar>& J = J_;
    q_start_ = q0;
    for (Index j = 0; j < horizon_; ++j) {
      q_start_ += dt * dq.segment(j * n_, n_);
      joints_.segment(j * n_, n_) = q_start_;
      forward_kinematics(model_, q_start_, data);
      if (sens) camera_jacobian(model_, data, J);
      const Isometry3<Scalar> cam_T_base = data.base_T_tip.inverse();
      for (Index p = 0; p < points_; ++p) {
        const Vec3 cam_p = cam_T_base * base_points_.col(p);
        Vec2 s;
        const Index row = 2 * points_ * j + 2 * p;
        if (project<Scalar>(cam_p, &s) != ProjectionStatus::Ok) {
          status = PredictionStatus::PointBehindCamera;
          features_.template segment<2>(row) =
              j == 0 ? Vec2(s0.template segment<2>(2 * p))
                     : Vec2(features_.template segment<2>(row - 2 * points_));
          const Scalar z_prev = j == 0 ? z_bp(p) : depths_(points_ * (j - 1) + p);
          using std::isfinite;
          depths_(points_ * j + p) = isfinite(cam_p.z()) ? cam_p.z() : z_prev;
          continue;  // the jacobian rows stay zero
        }
        features_.template segment<2>(row) = s;
        if (drift_ != nullptr) {  // the target's own image motion over (j + 1) periods
          features_.template segment<2>(row) +=
              (static_cast<Scalar>(j + 1) * dt) * Vec2(drift_[2 * p], drift_[2 * p + 1]);
        }
        depths_(points_ * j + p) = cam_p.z();
        if (sens) {
          // A static point seen from a moving camera: d s/d q = L(s, z) J(q) (eq. 6-8), and
          // d q(k+j+1)/d dq(k+i) = dt I for every i <= j.
          row_tmp_.noalias() = (dt * interaction_matrix<Scalar>(s, cam_p.z())) * J;
          for (Index i = 0; i <= j; ++i) jacobian_.block(row, i * n_, 2, n_) = row_tmp_;
        }
      }
    }
    return status;
  }

  // --- Local models (eq. 8-9) ---------------------------------------------------------------

  // Right-hand side g(x, T) of eq. (8) for one point, x = (X, Y, z), and its derivatives g_x and
  // g_T. With Desired depth z_dot = 0. Returns false when x has no image (z <= 0, non-finite).
  static bool rhs(const Vec3& x, const Vec6& T, bool real_depth, Vec3& g, Mat3* g_x, Mat36* g_T) {
    using std::isfinite;
    if (!isfinite(x.x()) || !isfinite(x.y()) || !isfinite(x.z()) || !(x.z() > Scalar(0))) {
      return false;
    }
    const Vec2 s = x.template head<2>();
    const Scalar z = x.z();
    Matrix2<Scalar> J_sd_s;
    Vec2 J_sd_z;
    const bool derivs = g_x != nullptr;
    g.template head<2>() =
        feature_velocity<Scalar>(s, z, T, derivs ? &J_sd_s : nullptr, derivs ? &J_sd_z : nullptr);
    Eigen::Matrix<Scalar, 1, 2> J_zd_s = Eigen::Matrix<Scalar, 1, 2>::Zero();
    Scalar J_zd_z = Scalar(0);
    g.z() = real_depth ? depth_velocity<Scalar>(s, z, T, &J_zd_s, &J_zd_z) : Scalar(0);
    if (derivs) {
      g_x->template topLeftCorner<2, 2>() = J_sd_s;
      g_x->template topRightCorner<2, 1>() = J_sd_z;
      g_x->template bottomLeftCorner<1, 2>() = J_zd_s;
      (*g_x)(2, 2) = J_zd_z;
      g_T->template topRows<2>() = interaction_matrix<Scalar>(s, z);
      if (real_depth) {
        g_T->row(2) << Scalar(0), Scalar(0), Scalar(-1), -z * s.y(), z * s.x(), Scalar(0);
      } else {
        g_T->row(2).setZero();
      }
    }
    return g.allFinite();
  }

  // FK at q_start + c_dt u into `slot` (unless do_fk is false: already there), the twist T(slot),
  // and with sensitivities the rows [6 slot, 6 slot + 6) of tw_q_u_:
  // [D | J + c_dt D] with D = d(J u)/dq, since the inputs also move the joints within the period
  // (d T/d u = J(q(t)) + t d(J u)/dq).
  template <typename DerivedU>
  void evaluate_stage_config(
      int slot, bool do_fk, Scalar c_dt, const Eigen::MatrixBase<DerivedU>& u, bool sens) {
    ArmData<Scalar>& data = data_[static_cast<std::size_t>(slot_[slot])];
    if (do_fk) {
      q_stage_ = q_start_ + c_dt * u;
      forward_kinematics(model_, q_stage_, data);
    }
    if (sens) {
      detail::camera_twist_derivative(model_, data, u, T_[slot], &J_, &D_);
      tw_q_u_.block(6 * slot, 0, 6, n_) = D_;
      tw_q_u_.block(6 * slot, n_, 6, n_) = J_ + c_dt * D_;
    } else {
      detail::camera_twist_derivative<Scalar>(model_, data, u, T_[slot], nullptr, nullptr);
    }
  }

  PredictionStatus predict_local(bool rk4,
                                 bool real_depth,
                                 const Eigen::Ref<const VectorX<Scalar>>& s0,
                                 const Eigen::Ref<const VectorX<Scalar>>& z_used,
                                 const Eigen::Ref<const VectorX<Scalar>>& q0,
                                 const Eigen::Ref<const VectorX<Scalar>>& dq,
                                 Scalar dt,
                                 bool sens) {
    const Index np_cols = n_ * horizon_;
    const Index slots = rk4 ? 3 : 1;
    PredictionStatus status = PredictionStatus::Ok;
    for (Index p = 0; p < points_; ++p) {
      state_.col(p) << s0(2 * p), s0(2 * p + 1), z_used(p);
    }
    std::fill(alive_.begin(), alive_.end(), static_cast<unsigned char>(1));
    slot_[0] = 0;
    slot_[1] = 1;
    slot_[2] = 2;
    q_start_ = q0;
    bool start_fk_valid = false;  // data_[slot_[0]] already holds the FK at q_start_
    for (Index m = 0; m < horizon_; ++m) {
      const auto u = dq.segment(m * n_, n_);
      evaluate_stage_config(0, !start_fk_valid, Scalar(0), u, sens);
      if (rk4) {
        evaluate_stage_config(1, true, Scalar(0.5) * dt, u, sens);
        evaluate_stage_config(2, true, dt, u, sens);
      }
      for (Index p = 0; p < points_; ++p) {
        const std::size_t ps = static_cast<std::size_t>(p);
        if (alive_[ps] == 0 || !step_point(p, rk4, real_depth, dt, sens)) {
          // Frozen point: x(k+m+1) = x(k+m), whose sensitivities are the previous ones and zero
          // for the new input.
          alive_[ps] = 0;
          status = PredictionStatus::PointBehindCamera;
          if (sens) {
            phi_x_.template middleCols<3>(3 * p).setIdentity();
            phi_bar_.middleRows(3 * p, 3).setZero();
          }
        }
        const Index row = 2 * points_ * m + 2 * p;
        features_.template segment<2>(row) = state_.col(p).template head<2>();
        depths_(points_ * m + p) = state_(2, p);
      }
      if (sens) {
        // [Phi_q | Phi_u] of every point by one product: the stage weights phi_bar_ (3N x 6 slots)
        // times the slots' twist derivatives (6 slots x 2 dof). Row chunks keep Eigen's GEMM
        // blocking buffers on the stack (no allocation) whatever the number of points.
        constexpr Index kRowChunk = 96;
        for (Index r0 = 0; r0 < 3 * points_; r0 += kRowChunk) {
          const Index rows = std::min(kRowChunk, 3 * points_ - r0);
          phi_qu_.middleRows(r0, rows).noalias() =
              phi_bar_.block(r0, 0, rows, 6 * slots) * tw_q_u_.topRows(6 * slots);
        }
        for (Index p = 0; p < points_; ++p) {
          auto S = sens_.middleCols(p * np_cols, np_cols);
          const Mat3 phi_x = phi_x_.template middleCols<3>(3 * p);
          // Earlier inputs act through x(k+m) and through q(k+m): d q(k+m)/d dq(k+i) = dt I.
          for (Index i = 0; i < m; ++i) {
            for (Index c = 0; c < n_; ++c) {
              const Vec3 col = S.col(i * n_ + c);
              S.col(i * n_ + c).noalias() =
                  phi_x * col + dt * phi_qu_.template block<3, 1>(3 * p, c);
            }
          }
          S.middleCols(m * n_, n_) = phi_qu_.block(3 * p, n_, 3, n_);
          jacobian_.block(2 * points_ * m + 2 * p, 0, 2, (m + 1) * n_) =
              S.template topRows<2>().leftCols((m + 1) * n_);
        }
      }
      q_start_ += dt * u;
      joints_.segment(m * n_, n_) = q_start_;
      if (rk4) {
        // The FK at the end of this period is the FK at the start of the next one.
        std::swap(slot_[0], slot_[2]);
        start_fk_valid = true;
      }
    }
    return status;
  }

  // One period of point p: advances state_.col(p) and, with sensitivities, writes the step map's
  // derivatives: phi_x_ (d x+/d x) and phi_bar_ (weights W_s such that d x+/d q = sum_s W_s D_s and
  // d x+/d dq = sum_s W_s G_s over the slots s). Each RK stage derivative is linear in the slots'
  // twist derivatives, d k_r = g_x (a_r dt d k_{r-1}) + g_T dT_r, so only the 3 x 6 weights per
  // slot are propagated through the stages (fixed-size), and the dof-wide products are done once.
  // Returns false (state untouched) if a stage has no image or the result is not finite.
  template <bool kRk4, bool kSens>
  bool step_point(Index p, bool real_depth, Scalar dt) {
    // Butcher tableau of classic RK4 (Euler: first stage only, weight 1). Stage r evaluates the
    // joints at slot kSlot[r] (0: t = 0, 1: t = dt/2, 2: t = dt) and the state at
    // x + kA[r] dt k_{r-1}.
    static constexpr int kSlot[4] = {0, 1, 1, 2};
    constexpr int kStages = kRk4 ? 4 : 1;
    const Scalar kA[4] = {Scalar(0), Scalar(0.5), Scalar(0.5), Scalar(1)};
    const Scalar kB[4] = {kRk4 ? Scalar(1) / Scalar(6) : Scalar(1), Scalar(1) / Scalar(3),
                          Scalar(1) / Scalar(3), Scalar(1) / Scalar(6)};
    const Vec3 x = state_.col(p);
    Vec3 k = Vec3::Zero();
    Vec3 acc = Vec3::Zero();
    Mat3 dk_x = Mat3::Zero(), acc_x = Mat3::Zero(), g_x;
    Mat36 g_T;
    Mat3x18 w, w_acc;  // d k_r / d(slot twists), and its weighted sum
    for (int r = 0; r < kStages; ++r) {
      const int slot = kSlot[r];
      const Scalar a_dt = kA[r] * dt;
      const Vec3 y = r == 0 ? x : Vec3(x + a_dt * k);
      if (!rhs(y, T_[slot], real_depth, k, kSens ? &g_x : nullptr, kSens ? &g_T : nullptr)) {
        return false;
      }
      if (drift_ != nullptr) {  // the target's own image motion, independent of the state
        k.x() += drift_[2 * p];
        k.y() += drift_[2 * p + 1];
      }
      acc += kB[r] * k;
      if constexpr (kSens) {
        // Only the slots already reached are non-zero in w: 0 at r = 0, 0-1 at r = 1, 2, and 0-2.
        if (r == 0) {
          dk_x = g_x;
          w.template leftCols<6>() = g_T;
          acc_x = kB[0] * dk_x;
          w_acc.template leftCols<6>() = kB[0] * g_T;
          if constexpr (kRk4) {
            w_acc.template rightCols<12>().setZero();
          }
        } else {
          const Mat3 g_x_a = a_dt * g_x;
          dk_x = g_x + g_x_a * dk_x;
          acc_x += kB[r] * dk_x;
          if (r == 1) {
            w.template leftCols<6>() = g_x_a * w.template leftCols<6>();
            w.template middleCols<6>(6) = g_T;
          } else {
            w.template leftCols<12>() = g_x_a * w.template leftCols<12>();
            if (r == 2) {
              w.template middleCols<6>(6) += g_T;
            } else {
              w.template rightCols<6>() = g_T;
            }
          }
          if (r == 3) {
            w_acc += kB[r] * w;
          } else {
            w_acc.template leftCols<12>() += kB[r] * w.template leftCols<12>();
          }
        }
      }
    }
    const Vec3 x_next = x + dt * acc;
    if (!x_next.allFinite()) return false;
    state_.col(p) = x_next;
    if constexpr (kSens) {
      phi_x_.template middleCols<3>(3 * p) = Mat3::Identity() + dt * acc_x;
      if constexpr (kRk4) {
        phi_bar_.middleRows(3 * p, 3) = dt * w_acc;
      } else {
        phi_bar_.block(3 * p, 0, 3, 6) = dt * w_acc.template leftCols<6>();
      }
    }
    return true;
  }

  bool step_point(Index p, bool rk4, bool real_depth, Scalar dt, bool sens) {
    if (rk4) {
      return sens ? step_point<true, true>(p, real_depth, dt)
                  : step_point<true, false>(p, real_depth, dt);
    }
    return sens ? step_point<false, true>(p, real_depth, dt)
                : step_point<false, false>(p, real_depth, dt);
  }

  const ArmModel<Scalar>& model_;
  Index n_;
  Index points_;
  Index horizon_;

  VectorX<Scalar> features_;
  VectorX<Scalar> depths_;
  VectorX<Scalar> joints_;
  MatrixX<Scalar> jacobian_;

  // Three FK slots (t = 0, dt/2, dt of a period); slot_ maps stage slots to data_ entries so that
  // the end of a period becomes the start of the next without a copy.
  std::vector<ArmData<Scalar>> data_;
  int slot_[3] = {0, 1, 2};
  VectorX<Scalar> q_start_, q_stage_;
  Vec6 T_[3];
  Matrix6X<Scalar> J_, D_;
  MatrixX<Scalar> tw_q_u_;  // 18 x 2 dof: per slot [d(J u)/dq | d T/d dq]

  const Scalar* drift_ = nullptr;  // the drift of the current predict() call, or null
  Mat3X state_;                    // (X, Y, z) per point
  Mat3X base_points_;              // global model: back-projected points in F_b
  std::vector<unsigned char> alive_;
  Mat3X sens_;               // d(X, Y, z)/d dq: point p in columns [p dof Np, (p+1) dof Np)
  Mat3X phi_x_;              // 3 x 3N: d x(k+m+1)/d x(k+m) per point
  MatrixX<Scalar> phi_bar_;  // 3N x 18: slot weights per point (see step_point())
  MatrixX<Scalar> phi_qu_;   // 3N x 2 dof: [d x+/d q(k+m) | d x+/d dq(k+m)] per point
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> row_tmp_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/prediction/feature_predictor.hxx>
#endif
