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
#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/simulation/closed_loop_types.hpp>
#include <vpc/simulation/simulator.hpp>

namespace vpc {

namespace detail {
/// Checks that `sim` simulates the controller's arms: same number, same joints per arm.
template <typename Controller>
void check_same_arms(const char* where, const Controller& c, const Simulator& sim) {
  VPC_CHECK(sim.arms() == c.arms(), where,
            "the simulator has " + std::to_string(sim.arms()) + " arms and the controller " +
                std::to_string(c.arms()) +
                "; expected the same arms in the same order (one simulated arm per ArmTask)");
  for (Index a = 0; a < sim.arms(); ++a) {
    VPC_CHECK(sim.model(a).dof() == c.task(a).model.dof(), where,
              "arms[" + std::to_string(a) + "]: the simulator's arm has " +
                  std::to_string(sim.model(a).dof()) + " joints and the controller's " +
                  std::to_string(c.task(a).model.dof()) +
                  "; expected the same arms in the same order");
  }
}
}  // namespace detail

/// @brief True smallest inter-arm and arm-obstacle distances at the simulator's state, with a
/// distance set over the simulator's arms (e.g. the controller's, the same pairs its rows use).
/// @throws vpc::InvalidArgument if an output is null or the set's arms are not the simulator's.
VPC_INLINE void true_distances(const DistanceSet& set,
                               const Simulator& sim,
                               double* d_arms,
                               double* d_obstacle);

/// @brief Runs `controller` (VpcController, IbvsController, or any type with arms(), task(a),
/// dt(), set_target(a, s_star, z_star) and step(measurements, t) -> StepResult) against `sim`
/// from the simulator's current state for options.duration seconds, one step per period dt(); the
/// true distances are those of `truth` (the pairs the constraints of eq. 16 bound).
///
/// Pick after pick: `sequences[a]`, if given, lists the targets arm a takes after the one it
/// starts with. An arm that has held its target (feature error <= the tolerance) for
/// options.dwell_s moves on to the next: the controller and the simulator get it between two
/// steps. The run converges when every arm holds the last target of its sequence.
/// @param[in,out] controller  the controller, stepped once per period.
/// @param[in,out] sim         the ground truth, advanced by each command.
/// @param[in] truth      the distance set the true distances are measured with.
/// @param[in] options    duration, convergence tolerance, dwell.
/// @param[in] on_step    optional callback after each period (progress printing, logging).
/// @param[in] sequences  optional: per arm, the targets it takes after its first.
/// @throws vpc::InvalidArgument if an option is negative or not finite, the simulator's arms are
///         not the controller's, or there are more sequences than arms. A controller step that
///         fails is a status in the records, not an exception.
template <typename Controller>
ClosedLoopResult run_closed_loop(Controller& controller,
                                 Simulator& sim,
                                 const DistanceSet& truth,
                                 const ClosedLoopOptions& options,
                                 const std::function<void(const LoopRecord&)>& on_step = {},
                                 const std::vector<std::vector<SequenceTarget>>& sequences = {}) {
  constexpr const char* kWhere = "run_closed_loop";
  VPC_CHECK(std::isfinite(options.duration) && options.duration >= 0.0, kWhere,
            "options.duration = " + detail::to_text(options.duration) +
                "; expected a finite simulated time >= 0 s");
  VPC_CHECK(std::isfinite(options.convergence_tolerance) && options.convergence_tolerance >= 0.0,
            kWhere,
            "options.convergence_tolerance = " + detail::to_text(options.convergence_tolerance) +
                "; expected a finite feature error >= 0 (normalised units)");
  VPC_CHECK(
      std::isfinite(options.dwell_s) && options.dwell_s >= 0.0, kWhere,
      "options.dwell_s = " + detail::to_text(options.dwell_s) + "; expected a finite time >= 0 s");
  ClosedLoopResult result;
  detail::check_same_arms(kWhere, controller, sim);
  VPC_CHECK(sequences.size() <= static_cast<std::size_t>(sim.arms()), kWhere,
            std::to_string(sequences.size()) + " target sequences for " +
                std::to_string(sim.arms()) + " arms; expected at most one per arm");
  const double dt = controller.dt();
  VPC_CHECK(options.duration / dt <= 1e15, kWhere,
            "options.duration = " + detail::to_text(options.duration) + " s is " +
                detail::to_text(options.duration / dt) +
                " periods; expected at most 1e15 periods (shorten the run)");
  const Index steps = static_cast<Index>(std::ceil(options.duration / dt - 1e-9));
  const std::size_t arms = static_cast<std::size_t>(sim.arms());
  const auto later = [&](std::size_t a) { return a < sequences.size() ? sequences[a].size() : 0; };
  std::vector<int> index(arms, 0);
  std::vector<double> held_since(arms, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t a = 0; a < arms; ++a) {
    result.reach_times.emplace_back(1 + later(a), std::numeric_limits<double>::quiet_NaN());
  }
  std::vector<ArmMeasurement> m(arms);
  for (Index k = 0; k <= steps; ++k) {
    LoopRecord rec;
    rec.t = sim.time();
    rec.feature_error = 0.0;
    bool all_hold_last = true;
    for (Index a = 0; a < sim.arms(); ++a) {
      const std::size_t ai = static_cast<std::size_t>(a);
      const CameraMeasurement cm = sim.measure(a);
      ArmMeasurement& am = m[ai];
      am.q = sim.q(a);
      am.s = cm.s;
      am.z = cm.z;
      const VecX err = am.s - controller.task(a).s_star;
      const double e =
          err.allFinite() ? err.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
      rec.feature_error = std::max(rec.feature_error, e);
      // Pick after pick: the arm holds its target, and after the dwell moves on to the next.
      bool holds = e <= options.convergence_tolerance;
      const std::size_t j = static_cast<std::size_t>(index[ai]);
      if (holds && std::isnan(result.reach_times[ai][j])) result.reach_times[ai][j] = rec.t;
      if (!holds) held_since[ai] = std::numeric_limits<double>::quiet_NaN();
      if (holds && std::isnan(held_since[ai])) held_since[ai] = rec.t;
      if (holds && j < later(ai) && rec.t - held_since[ai] >= options.dwell_s - 1e-9) {
        const SequenceTarget& next = sequences[ai][j];
        controller.set_target(a, next.s_star, next.z_star);
        sim.set_target(a, next.target);
        ++index[ai];
        held_since[ai] = std::numeric_limits<double>::quiet_NaN();
        const CameraMeasurement now = sim.measure(a);
        am.s = now.s;
        am.z = now.z;
        const VecX next_err = am.s - next.s_star;
        const double next_e = next_err.allFinite() ? next_err.cwiseAbs().maxCoeff()
                                                   : std::numeric_limits<double>::infinity();
        rec.feature_error = std::max(rec.feature_error, next_e);
        holds = next_e <= options.convergence_tolerance;  // the new target, seen from here
        if (holds) {
          result.reach_times[ai][j + 1] = rec.t;
          held_since[ai] = rec.t;
        }
      }
      all_hold_last = all_hold_last && holds && static_cast<std::size_t>(index[ai]) == later(ai);
      rec.q.push_back(am.q);
      rec.s.push_back(am.s);
      rec.z.push_back(am.z);
      const ArmModel<double>& model = sim.model(a);
      for (Index i = 0; i < model.dof(); ++i) {
        if (model.is_continuous(i)) continue;
        rec.min_joint_margin = std::min({rec.min_joint_margin, am.q(i) - model.lower_limits()(i),
                                         model.upper_limits()(i) - am.q(i)});
      }
    }
    rec.target = index;
    true_distances(truth, sim, &rec.min_d_arms, &rec.min_d_obstacle);
    if (all_hold_last && !result.converged) {
      result.converged = true;
      result.time_to_converge = rec.t;
    }
    result.final_feature_error = rec.feature_error;
    if (k == steps || (all_hold_last && options.stop_when_converged)) {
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
    rec.stalled = step.stalled;
    rec.stuck = step.stuck;
    result.records.push_back(rec);
    if (on_step) on_step(result.records.back());
    sim.step(step.command, dt);
  }
  return result;
}

/// The same, for a VpcController, with the true distances of its own distance set.
inline ClosedLoopResult run_closed_loop(
    VpcController& controller,
    Simulator& sim,
    const ClosedLoopOptions& options,
    const std::function<void(const LoopRecord&)>& on_step = {},
    const std::vector<std::vector<SequenceTarget>>& sequences = {}) {
  return run_closed_loop(controller, sim, controller.problem().distance_set(), options, on_step,
                         sequences);
}

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/simulation/closed_loop.hxx>
#endif
