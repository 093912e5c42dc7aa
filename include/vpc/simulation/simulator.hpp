/// @file
/// @brief The "real system" of the simulations: arms whose joints integrate their velocity exactly,
/// cameras at their true FK pose, and the true projection of each target's 3D points (true depth),
/// with optional seeded measurement noise and targets that may move with time.
/// @note Paper eq. (1)-(3), section 5 (the MATLAB simulation's ground truth).
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>

namespace vpc {

/// @brief A target of N points seen by one arm's camera.
///
/// Invariant (checked by Simulator): at least one point, every coordinate finite.
struct SimulatedTarget {
  std::vector<Vec3> points;  ///< the points in F_b at t = 0, metres.
  /// Optional rigid motion: base_p(t) = motion(t) * points[i]. Empty: the target is static.
  std::function<Pose(double t)> motion;
};

/// Options of a Simulator.
struct SimulatorOptions {
  double feature_noise_std = 0.0;  ///< std of the Gaussian noise added to X and Y (normalised).
  unsigned seed = 1;               ///< seed of the noise generator (re-applied by reset()).
};

/// One camera's measurement.
struct CameraMeasurement {
  VecX s;  ///< 2N features (X_1, Y_1, ...), noisy if the options say so; NaN for a failed point.
  VecX z;  ///< N true depths in the camera frame, metres (noise-free).
  ProjectionStatus status;  ///< Ok only if every point projects; else the first failure.
};

/// @brief Ground-truth simulator of several arms, each with an end-effector camera and a target.
///
/// Invariants: arms() >= 1, one target per arm; q(i) has model(i).dof() entries; data(i) is the
/// FK at q(i). Joints integrate exactly, q(t + dt) = q(t) + dq dt (paper eq. 2), so with real depth
/// the global predictor reproduces this simulator to rounding.
class Simulator {
 public:
  /// @brief Builds the simulator at t = 0 with every joint at 0.
  /// @param[in] arms     the arms' models (at least one).
  /// @param[in] targets  one target per arm, each with at least one finite point.
  /// @param[in] options  noise and seed.
  /// @throws vpc::InvalidArgument naming the faulty arm, target or option.
  Simulator(std::vector<ArmModel<double>> arms,
            std::vector<SimulatedTarget> targets,
            SimulatorOptions options = {})
      : arms_(std::move(arms)),
        targets_(std::move(targets)),
        options_(options),
        rng_(options.seed) {
    constexpr const char* kWhere = "Simulator";
    VPC_CHECK(!arms_.empty(), kWhere, "no arm; expected at least one");
    VPC_CHECK_SIZE(kWhere, "targets (one per arm)", arms_.size(), targets_.size());
    VPC_CHECK(std::isfinite(options_.feature_noise_std) && options_.feature_noise_std >= 0.0,
              kWhere,
              "options.feature_noise_std = " + detail::to_text(options_.feature_noise_std) +
                  "; expected a finite standard deviation >= 0 (normalised units; 0 for none)");
    for (std::size_t i = 0; i < targets_.size(); ++i) check_target(kWhere, i, targets_[i]);
    q_.reserve(arms_.size());
    data_.reserve(arms_.size());
    for (const ArmModel<double>& arm : arms_) {
      q_.push_back(VecX::Zero(arm.dof()));
      data_.emplace_back(arm);
      forward_kinematics(arm, q_.back(), data_.back());
    }
  }

  /// @brief Sets the joints and the time, and re-seeds the noise generator.
  /// @param[in] q0  one joint vector per arm (URDF convention), rad.
  /// @param[in] t0  time, s.
  /// @throws vpc::InvalidArgument naming the arm and the sizes on a mismatch, or a non-finite
  /// value.
  void reset(const std::vector<VecX>& q0, double t0 = 0.0) {
    constexpr const char* kWhere = "Simulator::reset";
    VPC_CHECK_SIZE(kWhere, "q0 (one joint vector per arm)", arms_.size(), q0.size());
    VPC_CHECK(std::isfinite(t0), kWhere,
              "t0 = " + detail::to_text(t0) + "; expected a finite time in s");
    for (std::size_t i = 0; i < arms_.size(); ++i) {
      check_arm_vector(kWhere, "q0", i, q0[i]);
    }
    for (std::size_t i = 0; i < arms_.size(); ++i) {
      q_[i] = q0[i];
      forward_kinematics(arms_[i], q_[i], data_[i]);
    }
    t_ = t0;
    rng_.seed(options_.seed);
  }

  /// @brief Advances by dt with constant joint velocities: q += dq dt, t += dt (exact, eq. 2).
  /// @param[in] dq  one joint-velocity vector per arm, rad/s.
  /// @param[in] dt  duration > 0, s.
  /// @throws vpc::InvalidArgument naming the arm and the sizes, or on dt <= 0 / non-finite values.
  /// @note Paper eq. (2).
  void step(const std::vector<VecX>& dq, double dt) {
    constexpr const char* kWhere = "Simulator::step";
    VPC_CHECK_SIZE(kWhere, "dq (one joint-velocity vector per arm)", arms_.size(), dq.size());
    VPC_CHECK(std::isfinite(dt) && dt > 0.0, kWhere,
              "dt = " + detail::to_text(dt) + "; expected a finite duration > 0 s");
    for (std::size_t i = 0; i < arms_.size(); ++i) check_arm_vector(kWhere, "dq", i, dq[i]);
    for (std::size_t i = 0; i < arms_.size(); ++i) {
      q_[i] += dq[i] * dt;
      forward_kinematics(arms_[i], q_[i], data_[i]);
    }
    t_ += dt;
  }

  /// @brief Gives arm `arm` a new target (the next fruit), from the current time on.
  /// @throws vpc::InvalidArgument if `arm` is out of range or the target has no point or a
  /// non-finite one.
  void set_target(Index arm, SimulatedTarget target) {
    const std::size_t a = checked(arm, "Simulator::set_target");
    check_target("Simulator::set_target", a, target);
    targets_[a] = std::move(target);
  }

  /// Current time, s.
  double time() const { return t_; }
  /// Number of arms.
  Index arms() const { return static_cast<Index>(arms_.size()); }
  /// Current joints of arm `arm`. @throws vpc::InvalidArgument if `arm` is out of range.
  const VecX& q(Index arm) const { return q_[checked(arm, "Simulator::q")]; }
  /// Model of arm `arm`. @throws vpc::InvalidArgument if `arm` is out of range.
  const ArmModel<double>& model(Index arm) const { return arms_[checked(arm, "Simulator::model")]; }
  /// FK of arm `arm` at its current joints. @throws vpc::InvalidArgument if out of range.
  const ArmData<double>& data(Index arm) const { return data_[checked(arm, "Simulator::data")]; }
  /// Target of arm `arm`. @throws vpc::InvalidArgument if out of range.
  const SimulatedTarget& target(Index arm) const {
    return targets_[checked(arm, "Simulator::target")];
  }
  /// Options given at construction.
  const SimulatorOptions& options() const { return options_; }

  /// @brief The target's points of arm `arm` in F_b at time t: motion(t) * points[i] (or points).
  /// @throws vpc::InvalidArgument if `arm` is out of range.
  std::vector<Vec3> target_points(Index arm, double t) const {
    const SimulatedTarget& target = targets_[checked(arm, "Simulator::target_points")];
    if (!target.motion) return target.points;
    const Pose base_T_target = target.motion(t);
    std::vector<Vec3> out;
    out.reserve(target.points.size());
    for (const Vec3& p : target.points) out.push_back(base_T_target * p);
    return out;
  }

  /// @brief True projection of the target's points of arm `arm` at time(), plus seeded Gaussian
  /// noise on the features if options().feature_noise_std > 0, and the true depths.
  /// @return s (2N), z (N), and Ok only if every point projects (a failed point's features are
  ///         NaN and draw no noise).
  /// @throws vpc::InvalidArgument if `arm` is out of range.
  /// @note Paper eq. (1), (3).
  CameraMeasurement measure(Index arm) {
    const std::size_t a = checked(arm, "Simulator::measure");
    const std::vector<Vec3> base_points = target_points(arm, t_);
    const Pose cam_T_base = data_[a].base_T_tip.inverse();
    const Index n = static_cast<Index>(base_points.size());
    CameraMeasurement m{VecX(2 * n), VecX(n), ProjectionStatus::Ok};
    // normal_distribution requires a std > 0; with no noise it is never drawn from.
    const double noise_std = options_.feature_noise_std;
    std::normal_distribution<double> noise(0.0, noise_std > 0.0 ? noise_std : 1.0);
    for (Index i = 0; i < n; ++i) {
      const Vec3 cam_p = cam_T_base * base_points[static_cast<std::size_t>(i)];
      m.z(i) = cam_p.z();
      Vec2 s;
      const ProjectionStatus status = project<double>(cam_p, &s);
      if (status != ProjectionStatus::Ok) {
        if (m.status == ProjectionStatus::Ok) m.status = status;
        m.s.segment<2>(2 * i).setConstant(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      if (noise_std > 0.0) {
        s.x() += noise(rng_);
        s.y() += noise(rng_);
      }
      m.s.segment<2>(2 * i) = s;
    }
    return m;
  }

 private:
  std::size_t checked(Index arm, const char* where) const {
    VPC_CHECK(arm >= 0 && arm < arms(), where,
              "arm " + std::to_string(arm) + " out of range; expected 0 .. " +
                  std::to_string(arms() - 1));
    return static_cast<std::size_t>(arm);
  }

  static void check_target(const char* where, std::size_t i, const SimulatedTarget& target) {
    VPC_CHECK(!target.points.empty(), where,
              "targets[" + std::to_string(i) + "] has no point; expected at least one");
    for (std::size_t k = 0; k < target.points.size(); ++k) {
      const Vec3& p = target.points[k];
      VPC_CHECK(p.allFinite(), where,
                "targets[" + std::to_string(i) + "].points[" + std::to_string(k) +
                    "] = " + detail::vector_text(p) +
                    "; expected finite coordinates in metres (base frame)");
    }
  }

  void check_arm_vector(const char* where, const char* what, std::size_t i, const VecX& v) const {
    const std::string name = "arms[" + std::to_string(i) + "]: " + what;
    VPC_CHECK_SIZE(where, name.c_str(), arms_[i].dof(), v.size());
    VPC_CHECK_FINITE(v, where, name, "finite joint values");
  }

  std::vector<ArmModel<double>> arms_;
  std::vector<SimulatedTarget> targets_;
  SimulatorOptions options_;
  std::mt19937 rng_;
  std::vector<VecX> q_;
  std::vector<ArmData<double>> data_;
  double t_ = 0.0;
};

}  // namespace vpc
