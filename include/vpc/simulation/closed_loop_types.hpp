/// @file
/// @brief What a closed-loop run takes and gives (its options, the targets of a sequence, one
/// record per period, the result), apart from the loop itself (closed_loop.hpp): code that only
/// reads or writes them (a scenario file's reader, a report) need not include the controller.
#pragma once

#include <limits>
#include <vector>

#include <vpc/core/types.hpp>
#include <vpc/simulation/simulator.hpp>
#include <vpc/solver/step_result.hpp>

namespace vpc {

/// Options of a closed-loop run.
struct ClosedLoopOptions {
  double duration = 10.0;               ///< simulated time, seconds.
  double convergence_tolerance = 1e-4;  ///< an arm holds its target while max |s - s*| <= this;
                                        ///< the run converges when every arm holds its last one.
  bool stop_when_converged = true;      ///< end the run at convergence.
  double dwell_s = 0.0;  ///< with target sequences: how long an arm holds a target before it
                         ///< moves on to the next (the pick), seconds, >= 0.
};

/// One target of an arm's sequence (pick after pick): its points for the simulator and what the
/// camera must see of them.
struct SequenceTarget {
  SimulatedTarget target;  ///< the points in F_b (and their motion).
  VecX s_star;             ///< desired features (2N, normalised).
  VecX z_star;             ///< desired depths (N, metres).
};

/// One control period of a closed-loop run, at time t (before the command is applied).
struct LoopRecord {
  double t = 0.0;              ///< time of the measurement.
  std::vector<VecX> q;         ///< true joints of every arm.
  std::vector<VecX> s;         ///< measured features of every arm.
  std::vector<VecX> z;         ///< true depths of every arm's target points.
  std::vector<VecX> dq;        ///< applied command of every arm.
  VecX plan;                   ///< the sequence the command was taken from (VpcProblem x layout).
  double cost = 0.0;           ///< cost of the controller's solution.
  double feature_error = 0.0;  ///< max |s - s*| over every camera (measured features).
  double min_d_arms = std::numeric_limits<double>::infinity();        ///< true smallest inter-arm
                                                                      ///< distance (inf: one arm).
  double min_d_obstacle = std::numeric_limits<double>::infinity();    ///< true smallest
                                                                      ///< arm-obstacle distance.
  double min_joint_margin = std::numeric_limits<double>::infinity();  ///< smallest distance of a
                                                                      ///< limited joint to a limit.
  StepStatus status = StepStatus::Solved;                             ///< controller status.
  CommandSource source = CommandSource::Solution;  ///< where the command came from.
  double solve_time_s = 0.0;                       ///< controller step time.
  int evaluations = 0;                             ///< objective evaluations of the step.
  bool coupled = false;     ///< StepResult::coupled (replay with VpcController::set_warm_start).
  bool stalled = false;     ///< StepResult::stalled (the same).
  bool stuck = false;       ///< StepResult::stuck (the same).
  std::vector<int> target;  ///< the index of every arm's current target in its sequence (0: the
                            ///< target it started with).
};

/// Result of a closed-loop run.
struct ClosedLoopResult {
  std::vector<LoopRecord> records;  ///< one per period.
  bool converged = false;           ///< the feature error reached the tolerance.
  double time_to_converge = std::numeric_limits<double>::quiet_NaN();    ///< first such time.
  double final_feature_error = std::numeric_limits<double>::infinity();  ///< at the last period.
  /// Per arm, per target of its sequence (the first: the one it started with), the first time it
  /// held it; NaN for a target not reached.
  std::vector<std::vector<double>> reach_times;
};

}  // namespace vpc
