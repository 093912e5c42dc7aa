/// @file
/// @brief The ground-truth checker of vpc_run, vpc_campaign and their tests: it measures the
/// constrained quantities in the simulator's true state (its joints and FK, the true obstacles),
/// independently of the controller, and counts the violations of the clearances between the
/// arms, to the obstacles and within each arm, of the joint limits and of the applied velocity
/// bound.
///
/// The clearances it counts are those of the guarantee the controller's collision model gives:
/// with CollisionModel::Capsules, between the URDF's own collision shapes, measured exactly with
/// FCL (vpc::ShapeTruth), never with the controller's capsules; with PaperSegments, between the
/// paper's segments, which that model is. It also measures the other: the URDF's shapes where the
/// model has them, and the controller's own representation at the true state.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vpc/core/shape.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/simulation/shape_truth.hpp>
#include <vpc/simulation/simulator.hpp>

namespace vpc {
class DistanceSet;  // vpc/constraints/collision.hpp
}  // namespace vpc

namespace vpc::app {

/// The smallest true distances of a set of pairs at one instant, by kind (+inf: no such pair),
/// and the least slack distance - clearance of each kind (< 0: a clearance not kept).
struct TrueDistances {
  double arms = std::numeric_limits<double>::infinity();  ///< between the arms (inf: no pair).
  std::vector<double> obstacle;  ///< per arm, to the obstacles (inf: no obstacle pair).
  std::vector<double> self;      ///< per arm, between two of its links (inf: no pair).
  double arms_slack = std::numeric_limits<double>::infinity();      ///< least slack, arm-arm.
  double obstacle_slack = std::numeric_limits<double>::infinity();  ///< least slack, obstacles.
  double self_slack = std::numeric_limits<double>::infinity();      ///< least slack, self.
  /// The smallest distance of any arm to an obstacle.
  double min_obstacle() const;
  /// The smallest distance between two links of one arm.
  double min_self() const;
};

/// @brief The smallest inter-arm, per-arm obstacle and per-arm self distances of the pairs of
/// `set`, with their slacks, with the arms' forward kinematics `data` (one per arm of the set)
/// at time t.
TrueDistances smallest_distances(const DistanceSet& set,
                                 const std::vector<const ArmData<double>*>& data,
                                 double t);

/// Smallest distance of a limited joint to its limits (negative: beyond a limit; inf: none).
double joint_margin(const ArmModel<double>& model, const VecX& q);

/// The true state of the constrained quantities at one instant.
struct TrueState {
  double t = 0.0;   ///< simulated time, s.
  TrueDistances d;  ///< the guarantee's distances: the URDF's shapes, or the paper's segments.
  /// The URDF's shapes (exact, FCL) where the arms have them; all +inf otherwise.
  TrueDistances shapes;
  /// The controller's own representation (its capsules or segments) at the true state.
  TrueDistances model;
  std::vector<double> joint_margin;  ///< per arm, smallest distance of a joint to its limits.
  /// The smallest joint margin of any arm.
  double min_joint_margin() const;
};

/// What a violation is of.
enum class ViolationKind {
  ArmDistance,       ///< a true inter-arm distance below its clearance.
  ObstacleDistance,  ///< a true arm-obstacle distance below its clearance.
  SelfDistance,      ///< a true distance between two links of one arm below its clearance.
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
  long d_min_self = 0;             ///< states with two links of an arm < self_d_min - 1e-6.
  long joint_limits = 0;           ///< states with a joint beyond a limit by more than 1e-9.
  long velocity_bound = 0;         ///< applied commands with |dq_i| > velocity_bound_first + 1e-9.
  long velocity_bound_arms = 0;    ///< the same per arm: arms' commands beyond the bound.
  std::optional<Violation> first;  ///< the first one, if any.

  long d_min() const { return d_min_arms + d_min_obstacle + d_min_self; }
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
/// with the tolerances below. The distance pairs and their clearances are those the options
/// select, as the controller's (arm_distances, obstacle_distances, self_collision, d_min,
/// self_d_min, clearances, and each arm's pairs left out of self-collision); the checks are those
/// the options enable. The velocity bound is, per joint, the smaller of velocity_bound_first and
/// the URDF's limit.
class GroundTruth {
 public:
  static constexpr double kDistanceTolerance = 1e-6;  ///< m.
  static constexpr double kJointTolerance = 1e-9;     ///< rad.
  static constexpr double kVelocityTolerance = 1e-9;  ///< rad/s.

  /// `arms` (the simulated arms, in the simulator's order) must outlive this object.
  /// `self_disabled`: per arm, the pairs left out of self-collision (an SRDF's), or empty for
  /// those computed from the model as the controller computes them.
  GroundTruth(const std::vector<ArmModel<double>>& arms,
              std::vector<Obstacle> obstacles,
              const VpcOptions& o,
              const std::vector<std::optional<std::vector<DisabledPair>>>& self_disabled = {});
  ~GroundTruth();
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  /// The true state at the simulator's state and time.
  TrueState measure(const Simulator& sim) const;
  /// The violations of a state (at most one per kind).
  Violations check_state(const TrueState& s) const;
  /// The applied command dq (one vector per arm) at time t.
  CommandCheck check_command(const std::vector<VecX>& dq, double t) const;

  /// The controller's representation of the pairs (its capsules or segments).
  const DistanceSet& distance_set() const { return *set_; }
  /// Whether the counted distances are the URDF's shapes (else the paper's segments).
  bool on_shapes() const { return shapes_ != nullptr && counts_shapes_; }

 private:
  VpcOptions options_;
  std::vector<const ArmModel<double>*> models_;
  std::vector<VecX> velocity_bound_;  // per arm and joint, the applied bound
  std::unique_ptr<DistanceSet> set_;
  std::unique_ptr<ShapeTruth> shapes_;  // null when no arm has a shape
  bool counts_shapes_ = false;
};

/// The checks of a run (or of several): every violation and the extremes of the true state.
struct GroundTruthRecord {
  Violations violations;
  double min_d_arms = std::numeric_limits<double>::infinity();      ///< m (the guarantee's).
  double min_d_obstacle = std::numeric_limits<double>::infinity();  ///< m (the guarantee's).
  double min_d_self = std::numeric_limits<double>::infinity();      ///< m (the guarantee's).
  TrueDistances shapes;  ///< the smallest distances of the URDF's shapes, per kind.
  TrueDistances model;   ///< the smallest distances of the controller's representation.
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
