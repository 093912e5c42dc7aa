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
#include <vpc/core/compiled.hpp>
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
            SimulatorOptions options = {});

  /// @brief Sets the joints and the time, and re-seeds the noise generator.
  /// @param[in] q0  one joint vector per arm (URDF convention), rad.
  /// @param[in] t0  time, s.
  /// @throws vpc::InvalidArgument naming the arm and the sizes on a mismatch, or a non-finite
  /// value.
  void reset(const std::vector<VecX>& q0, double t0 = 0.0);

  /// @brief Advances by dt with constant joint velocities: q += dq dt, t += dt (exact, eq. 2).
  /// @param[in] dq  one joint-velocity vector per arm, rad/s.
  /// @param[in] dt  duration > 0, s.
  /// @throws vpc::InvalidArgument naming the arm and the sizes, or on dt <= 0 / non-finite values.
  /// @note Paper eq. (2).
  void step(const std::vector<VecX>& dq, double dt);

  /// @brief Gives arm `arm` a new target (the next fruit), from the current time on.
  /// @throws vpc::InvalidArgument if `arm` is out of range or the target has no point or a
  /// non-finite one.
  void set_target(Index arm, SimulatedTarget target);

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
  std::vector<Vec3> target_points(Index arm, double t) const;

  /// @brief True projection of the target's points of arm `arm` at time(), plus seeded Gaussian
  /// noise on the features if options().feature_noise_std > 0, and the true depths.
  /// @return s (2N), z (N), and Ok only if every point projects (a failed point's features are
  ///         NaN and draw no noise).
  /// @throws vpc::InvalidArgument if `arm` is out of range.
  /// @note Paper eq. (1), (3).
  CameraMeasurement measure(Index arm);

 private:
  std::size_t checked(Index arm, const char* where) const;

  static void check_target(const char* where, std::size_t i, const SimulatedTarget& target);

  void check_arm_vector(const char* where, const char* what, std::size_t i, const VecX& v) const;

  std::vector<ArmModel<double>> arms_;
  std::vector<SimulatedTarget> targets_;
  SimulatorOptions options_;
  std::mt19937 rng_;
  std::vector<VecX> q_;
  std::vector<ArmData<double>> data_;
  double t_ = 0.0;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/simulation/simulator.hxx>
#endif
