/// @file
/// @brief The definitions of <vpc/control/controller_options.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/control/controller_options.hpp>

namespace vpc {

VPC_INLINE VpcConfiguration paper_exact() {
  VpcConfiguration c;
  c.problem.control_horizon = 0;
  c.problem.depth = DepthPolicy::Desired;
  c.problem.input_weight = 0.0;
  c.problem.input_rate_weight = 0.0;
  c.problem.collision_model = CollisionModel::PaperSegments;
  c.controller.strategy.screening.reset();
  c.controller.strategy.arms = ArmSplit::Never;
  c.controller.target_motion.reset();
  return c;
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE void validate(const ControllerOptions& o) {
  const char* w = "ControllerOptions";
  VPC_CHECK(std::isfinite(o.max_time_s) && o.max_time_s > 0, w,
            "max_time_s = " + to_text(o.max_time_s) +
                "; expected a finite deadline > 0 s (0.02 by default)");
  VPC_CHECK(std::isfinite(o.feasibility_tolerance) && o.feasibility_tolerance >= 0, w,
            "feasibility_tolerance = " + to_text(o.feasibility_tolerance) +
                "; expected a finite value >= 0 (natural units, 1e-6 by default)");
  VPC_CHECK(o.solver.max_evaluations > 0, w,
            "solver.max_evaluations = " + std::to_string(o.solver.max_evaluations) +
                "; expected > 0 (60 by default)");
  VPC_CHECK(o.max_step_evaluations > 0, w,
            "max_step_evaluations = " + std::to_string(o.max_step_evaluations) +
                "; expected >= 1 evaluations per step (40 by default)");
  if (o.stall_escape) {
    const StallEscape& e = *o.stall_escape;
    VPC_CHECK(e.window >= 1, w,
              "stall_escape.window = " + std::to_string(e.window) +
                  "; expected >= 1 periods (20 by default)");
    VPC_CHECK(e.min_decrease > 0 && e.min_decrease < 1, w,
              "stall_escape.min_decrease = " + to_text(e.min_decrease) +
                  "; expected a fraction in (0, 1) (0.05 by default)");
    VPC_CHECK(e.release > 0 && e.release < 1, w,
              "stall_escape.release = " + to_text(e.release) +
                  "; expected a fraction in (0, 1) (0.5 by default)");
    VPC_CHECK(e.max_periods >= 1, w,
              "stall_escape.max_periods = " + std::to_string(e.max_periods) +
                  "; expected >= 1 periods (600 by default)");
    VPC_CHECK(std::isfinite(e.push_weight) && e.push_weight > 0, w,
              "stall_escape.push_weight = " + to_text(e.push_weight) +
                  "; expected a finite weight > 0 (1e-5 by default)");
    VPC_CHECK(std::isfinite(e.push_margin) && e.push_margin > 0, w,
              "stall_escape.push_margin = " + to_text(e.push_margin) +
                  "; expected a finite margin > 0 (rad or m, 0.5 by default)");
    VPC_CHECK(e.yield_periods >= 0, w,
              "stall_escape.yield_periods = " + std::to_string(e.yield_periods) +
                  "; expected >= 0 periods (40 by default; 0: no yield)");
    VPC_CHECK(e.yield_weight > 0 && e.yield_weight <= 1, w,
              "stall_escape.yield_weight = " + to_text(e.yield_weight) +
                  "; expected a weight in (0, 1] (0.1 by default)");
  }
  VPC_CHECK(!o.target_motion || (o.target_motion->gain > 0 && o.target_motion->gain <= 1), w,
            "target_motion.gain = " + to_text(o.target_motion ? o.target_motion->gain : 0.0) +
                "; expected a value in (0, 1] (0.5 by default)");
  VPC_CHECK(o.max_lost_periods >= 0, w,
            "max_lost_periods = " + std::to_string(o.max_lost_periods) +
                "; expected >= 0 periods (10 by default; 0: hold at the first period without a "
                "point)");
  VPC_CHECK(!o.outlier_gate || (std::isfinite(*o.outlier_gate) && *o.outlier_gate > 0), w,
            "outlier_gate = " + to_text(o.outlier_gate ? *o.outlier_gate : 0.0) +
                "; expected a finite distance > 0 (normalised units), or nullopt for no gate");
  VPC_CHECK(o.outlier_reacquire_periods >= 1, w,
            "outlier_reacquire_periods = " + std::to_string(o.outlier_reacquire_periods) +
                "; expected >= 1 periods (10 by default)");
  VPC_CHECK(o.outlier_gate ||
                o.outlier_reacquire_periods == ControllerOptions{}.outlier_reacquire_periods,
            w,
            "outlier_reacquire_periods = " + std::to_string(o.outlier_reacquire_periods) +
                " has no effect without outlier_gate; set a gate or leave it at 10");
  const SolverStrategy& s = o.strategy;
  if (s.precondition) {
    VPC_CHECK(std::isfinite(s.precondition->regularization) && s.precondition->regularization > 0,
              w,
              "strategy.precondition.regularization = " + to_text(s.precondition->regularization) +
                  "; expected a finite value > 0 (1e-5 by default)");
    VPC_CHECK(std::isfinite(s.precondition->damping) && s.precondition->damping >= 0, w,
              "strategy.precondition.damping = " + to_text(s.precondition->damping) +
                  "; expected a finite value >= 0 (0.02 by default, 0 for none)");
  }
  if (s.screening) {
    VPC_CHECK(std::isfinite(s.screening->margin) && s.screening->margin > 0, w,
              "strategy.screening.margin = " + to_text(s.screening->margin) +
                  "; expected a finite value > 0 (scaled row units, 0.5 by default)");
    VPC_CHECK(!s.screening->box || s.precondition, w,
              "strategy.screening.box = true has no effect without strategy.precondition (the box "
              "then goes to the solver as bounds, not rows); set it to false");
    VPC_CHECK(!s.screening->box || s.warm_start != WarmStart::None, w,
              "strategy.screening.box = true has no effect with strategy.warm_start = None (box "
              "rows are left out only from a warm start); set it to false");
  }
  VPC_CHECK(s.arms == ArmSplit::Never || (s.precondition && s.screening), w,
            std::string("strategy.arms = ") +
                (s.arms == ArmSplit::InTurn ? "InTurn" : "WhileApart") +
                " needs strategy.precondition and strategy.screening (each arm's solve is its "
                "block of the preconditioner, on its own screened rows); set strategy.arms = "
                "ArmSplit::Never");
}

}  // namespace vpc::detail
