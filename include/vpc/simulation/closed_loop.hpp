/// @file
/// @brief The closed loop of the paper's simulations: at every period, measure the simulator,
/// run one controller step, apply only the first input (receding horizon, section 4.1), and
/// record what happened, including the constraints measured in the simulator's ground truth.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <vpc/control/vpc_controller.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/simulation/simulator.hpp>

namespace vpc {

/// Options of a closed-loop run.
struct ClosedLoopOptions {
  double duration = 10.0;               ///< simulated time, seconds.
  double convergence_tolerance = 1e-4;  ///< converged when max |s - s*| <= this, every camera.
  bool stop_when_converged = true;      ///< end the run at convergence.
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
  bool coupled = false;  ///< StepResult::coupled (replay with VpcController::set_warm_start).
};

/// Result of a closed-loop run.
struct ClosedLoopResult {
  std::vector<LoopRecord> records;  ///< one per period.
  bool converged = false;           ///< the feature error reached the tolerance.
  double time_to_converge = std::numeric_limits<double>::quiet_NaN();    ///< first such time.
  double final_feature_error = std::numeric_limits<double>::infinity();  ///< at the last period.
};

namespace detail {
/// Checks that `sim` simulates the arms of `problem`: same number, same joints per arm.
inline void check_same_arms(const char* where, const VpcProblem& problem, const Simulator& sim) {
  VPC_CHECK(sim.arms() == problem.arms(), where,
            "the simulator has " + std::to_string(sim.arms()) + " arms and the controller " +
                std::to_string(problem.arms()) +
                "; expected the same arms in the same order (one simulated arm per ArmTask)");
  for (Index a = 0; a < sim.arms(); ++a) {
    VPC_CHECK(sim.model(a).dof() == problem.task(a).model.dof(), where,
              "arms[" + std::to_string(a) + "]: the simulator's arm has " +
                  std::to_string(sim.model(a).dof()) + " joints and the controller's " +
                  std::to_string(problem.task(a).model.dof()) +
                  "; expected the same arms in the same order");
  }
}
}  // namespace detail

/// @brief True smallest inter-arm and arm-obstacle distances at the simulator's state, with the
/// controller's distance set (the same pairs the constraints use).
/// @throws vpc::InvalidArgument if an output is null or the simulator's arms are not the
///         problem's.
inline void true_distances(const VpcProblem& problem,
                           const Simulator& sim,
                           double* d_arms,
                           double* d_obstacle) {
  constexpr const char* kWhere = "true_distances";
  VPC_CHECK(d_arms != nullptr && d_obstacle != nullptr, kWhere,
            "d_arms and d_obstacle must not be null; expected pointers to the two outputs");
  detail::check_same_arms(kWhere, problem, sim);
  const DistanceSet& set = problem.distance_set();
  std::vector<const ArmData<double>*> data;
  for (Index a = 0; a < sim.arms(); ++a) data.push_back(&sim.data(a));
  VecX d(set.size());
  MatX J(set.size(), problem.total_dof());
  set.compute(data, sim.time(), d, J);
  *d_arms = std::numeric_limits<double>::infinity();
  *d_obstacle = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < set.size(); ++i) {
    double* target = set.pair(i).kind == DistancePairKind::ArmArm ? d_arms : d_obstacle;
    *target = std::min(*target, d(i));
  }
}

/// @brief Runs `controller` against `sim` from the simulator's current state for
/// options.duration seconds, one controller step per period dt of the controller's options.
/// @param[in] on_step  optional callback after each period (progress printing, logging).
/// @throws vpc::InvalidArgument if options.duration or options.convergence_tolerance is negative
///         or not finite, or the simulator's arms are not the controller's. A controller step
///         that fails is a status in the records, not an exception.
inline ClosedLoopResult run_closed_loop(
    VpcController& controller,
    Simulator& sim,
    const ClosedLoopOptions& options,
    const std::function<void(const LoopRecord&)>& on_step = {}) {
  constexpr const char* kWhere = "run_closed_loop";
  VPC_CHECK(std::isfinite(options.duration) && options.duration >= 0.0, kWhere,
            "options.duration = " + detail::to_text(options.duration) +
                "; expected a finite simulated time >= 0 s");
  VPC_CHECK(std::isfinite(options.convergence_tolerance) && options.convergence_tolerance >= 0.0,
            kWhere,
            "options.convergence_tolerance = " + detail::to_text(options.convergence_tolerance) +
                "; expected a finite feature error >= 0 (normalised units)");
  ClosedLoopResult result;
  const VpcProblem& problem = controller.problem();
  detail::check_same_arms(kWhere, problem, sim);
  const double dt = problem.options().dt;
  VPC_CHECK(options.duration / dt <= 1e15, kWhere,
            "options.duration = " + detail::to_text(options.duration) + " s is " +
                detail::to_text(options.duration / dt) +
                " periods; expected at most 1e15 periods (shorten the run)");
  const Index steps = static_cast<Index>(std::ceil(options.duration / dt - 1e-9));
  std::vector<ArmMeasurement> m(static_cast<std::size_t>(sim.arms()));
  for (Index k = 0; k <= steps; ++k) {
    LoopRecord rec;
    rec.t = sim.time();
    rec.feature_error = 0.0;
    for (Index a = 0; a < sim.arms(); ++a) {
      const CameraMeasurement cm = sim.measure(a);
      ArmMeasurement& am = m[static_cast<std::size_t>(a)];
      am.q = sim.q(a);
      am.s = cm.s;
      am.z = cm.z;
      rec.q.push_back(am.q);
      rec.s.push_back(am.s);
      rec.z.push_back(am.z);
      const VecX err = am.s - problem.task(a).s_star;
      rec.feature_error =
          std::max(rec.feature_error, err.allFinite() ? err.cwiseAbs().maxCoeff()
                                                      : std::numeric_limits<double>::infinity());
      const ArmModel<double>& model = sim.model(a);
      for (Index i = 0; i < model.dof(); ++i) {
        if (model.is_continuous(i)) continue;
        rec.min_joint_margin = std::min({rec.min_joint_margin, am.q(i) - model.lower_limits()(i),
                                         model.upper_limits()(i) - am.q(i)});
      }
    }
    true_distances(problem, sim, &rec.min_d_arms, &rec.min_d_obstacle);
    const bool converged = rec.feature_error <= options.convergence_tolerance;
    if (converged && !result.converged) {
      result.converged = true;
      result.time_to_converge = rec.t;
    }
    result.final_feature_error = rec.feature_error;
    if (k == steps || (converged && options.stop_when_converged)) {
      for (Index a = 0; a < sim.arms(); ++a) rec.dq.push_back(VecX::Zero(sim.model(a).dof()));
      result.records.push_back(rec);
      if (on_step) on_step(result.records.back());
      break;
    }
    const StepResult step = controller.step(m, rec.t);
    rec.dq = step.command;
    rec.plan = step.plan;
    rec.cost = step.cost;
    rec.status = step.status;
    rec.source = step.source;
    rec.solve_time_s = step.solve_time_s;
    rec.evaluations = step.evaluations;
    rec.coupled = step.coupled;
    result.records.push_back(rec);
    if (on_step) on_step(result.records.back());
    sim.step(step.command, dt);
  }
  return result;
}

}  // namespace vpc
