/// @file
/// @brief The ground-truth checker of vpc_run, vpc_campaign and their tests: it measures the
/// constrained quantities in the simulator's true state (its joints and FK, the true obstacles),
/// independently of the controller, and counts the violations of d_min between the arms and to
/// the obstacles, of the joint limits and of the applied velocity bound.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vpc/control/vpc_options.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/simulation/simulator.hpp>

namespace vpc {
class DistanceSet;  // vpc/constraints/collision.hpp
}  // namespace vpc

namespace vpc::app {

/// The smallest true distances of a distance set at one instant.
struct TrueDistances {
  double arms = std::numeric_limits<double>::infinity();  ///< between the arms (inf: no pair).
  std::vector<double> obstacle;  ///< per arm, to the obstacles (inf: no obstacle pair).
  /// The smallest distance of any arm to an obstacle.
  double min_obstacle() const;
};

/// @brief The smallest inter-arm and per-arm obstacle distances of the pairs of `set`, with the
/// arms' forward kinematics `data` (one per arm of the set) at time t.
TrueDistances smallest_distances(const DistanceSet& set,
                                 const std::vector<const ArmData<double>*>& data,
                                 double t);

/// Smallest distance of a limited joint to its limits (negative: beyond a limit; inf: none).
double joint_margin(const ArmModel<double>& model, const VecX& q);

/// The true state of the constrained quantities at one instant.
struct TrueState {
  double t = 0.0;                    ///< simulated time, s.
  TrueDistances d;                   ///< true distances.
  std::vector<double> joint_margin;  ///< per arm, smallest distance of a joint to its limits.
  /// The smallest joint margin of any arm.
  double min_joint_margin() const;
};

/// What a violation is of.
enum class ViolationKind {
  ArmDistance,       ///< a true inter-arm distance below d_min.
  ObstacleDistance,  ///< a true arm-obstacle distance below d_min.
  JointLimit,        ///< a joint beyond a limit.
  VelocityBound,     ///< an applied |dq_i| above velocity_bound_first.
};

/// One violation: what, by how much, when.
struct Violation {
  ViolationKind kind = ViolationKind::ArmDistance;
  double value = 0.0;  ///< the distance (m), the excess beyond the limit (rad) or |dq| (rad/s).
  double t = 0.0;      ///< simulated time, s.
};

/// A violation in words, e.g. "inter-arm distance 0.050000 m < d_min at t = 1.500000 s".
std::string describe(const Violation& v);

/// Ground-truth violations, counted per checked state (or applied command) and kind.
struct Violations {
  long d_min_arms = 0;             ///< states with a true inter-arm distance < d_min - 1e-6.
  long d_min_obstacle = 0;         ///< states with a true arm-obstacle distance < d_min - 1e-6.
  long joint_limits = 0;           ///< states with a joint beyond a limit by more than 1e-9.
  long velocity_bound = 0;         ///< applied commands with |dq_i| > velocity_bound_first + 1e-9.
  long velocity_bound_arms = 0;    ///< the same per arm: arms' commands beyond the bound.
  std::optional<Violation> first;  ///< the first one, if any.

  long d_min() const { return d_min_arms + d_min_obstacle; }
  /// Every violation, an applied command counting once (vpc_campaign's count).
  long total() const { return d_min() + joint_limits + velocity_bound; }
  /// Every violation, each arm's command counting once (vpc_run's count).
  long total_per_arm() const { return d_min() + joint_limits + velocity_bound_arms; }
  Violations& operator+=(const Violations& o);
};

/// An applied command, checked.
struct CommandCheck {
  double max_abs_dq = 0.0;  ///< largest |dq_i| of every arm (+inf if one is not finite).
  Violations violations;    ///< the violation of the velocity bound, if any.
};

/// @brief Measures the constraints in the simulator's ground truth and counts the violations,
/// with the tolerances below. The distance pairs are those the options select (arm_distances,
/// obstacle_distances, link_radius), as the controller's; the checks are those the options
/// enable.
class GroundTruth {
 public:
  static constexpr double kDistanceTolerance = 1e-6;  ///< m.
  static constexpr double kJointTolerance = 1e-9;     ///< rad.
  static constexpr double kVelocityTolerance = 1e-9;  ///< rad/s.

  /// `arms` (the simulated arms, in the simulator's order) must outlive this object.
  GroundTruth(const std::vector<ArmModel<double>>& arms,
              std::vector<Obstacle> obstacles,
              const VpcOptions& o);
  ~GroundTruth();
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  /// The true state at the simulator's state and time.
  TrueState measure(const Simulator& sim) const;
  /// The violations of a state (at most one per kind).
  Violations check_state(const TrueState& s) const;
  /// The applied command dq (one vector per arm) at time t.
  CommandCheck check_command(const std::vector<VecX>& dq, double t) const;

  const DistanceSet& distance_set() const { return *set_; }

 private:
  VpcOptions options_;
  std::unique_ptr<DistanceSet> set_;
};

/// The checks of a run (or of several): every violation and the extremes of the true state.
struct GroundTruthRecord {
  Violations violations;
  double min_d_arms = std::numeric_limits<double>::infinity();        ///< m.
  double min_d_obstacle = std::numeric_limits<double>::infinity();    ///< m.
  double min_joint_margin = std::numeric_limits<double>::infinity();  ///< rad.
  double max_abs_dq = 0.0;  ///< largest applied |dq_i|, rad/s.

  /// Adds a checked state and its violations.
  void add(const TrueState& s, const Violations& v);
  /// Adds a checked command.
  void add(const CommandCheck& c);
  /// Adds another record (another run).
  GroundTruthRecord& operator+=(const GroundTruthRecord& o);
};

}  // namespace vpc::app
