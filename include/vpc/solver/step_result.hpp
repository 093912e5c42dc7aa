/// @file
/// @brief What one controller step takes and returns: the measurement of every arm, and the
/// status, the command and what the solver did (ruckig style: the step never throws for an
/// expected outcome, it returns a status and a safe command).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/types.hpp>
#include <vpc/solver/solver_types.hpp>

namespace vpc {

/// Outcome of one controller step.
enum class StepStatus {
  Solved,              ///< a feasible optimum, terminal constraint (eq. 17) met.
  TerminalInfeasible,  ///< feasible for every other constraint; the terminal one cannot be met
                       ///< within the horizon (no convergence guarantee, the command is safe).
  TimeBudgetHit,       ///< the deadline or the evaluation cap stopped the solver first; the
                       ///< command is its feasible point or the fallback.
  Infeasible,          ///< the solver's point violates a constraint other than the terminal one.
  InvalidInput,        ///< the measurement has a wrong size or a non-finite value.
  StateInfeasible,     ///< the measured state already violates a joint limit, an image bound or
                       ///< d_min: the command is zero (no prediction can repair it safely).
  SolverFailure,       ///< NLopt failed (roundoff, incompatible constraints, callback error, ...).
  TargetLost,  ///< an arm's unseen points cannot be predicted (no usable point for more than
               ///< ControllerOptions::max_lost_periods, or no prediction yet): that arm holds
               ///< (zero command), the others get the step's command; the message names the arm
               ///< and what the rest of the step did.
};

VPC_INLINE const char* to_string(StepStatus s);

/// Where the applied command comes from.
enum class CommandSource {
  Solution,      ///< the first input of this step's solution (re-checked feasible).
  PreviousPlan,  ///< the next input of the last feasible plan, still feasible from this state.
  Zero,          ///< zero joint velocity.
};

VPC_INLINE const char* to_string(CommandSource s);

/// Measured state of one arm at time t_k.
struct ArmMeasurement {
  VecX q;  ///< joints (URDF convention), size dof.
  VecX s;  ///< measured features (2N, normalised); an unseen point's values are ignored.
  VecX z;  ///< depth estimates (N, metres); used only with DepthPolicy::Real (an unseen
           ///< point keeps the depth of the last step).
  /// Which points the camera sees (N flags); empty: every point. VpcController takes an unseen
  /// point's features from its model's prediction made at the last step.
  std::vector<bool> seen{};
  /// Time the camera captured s and z, <= the step's time t; nullopt: at t. VpcController brings
  /// the features forward to t with the commands it applied since (at most
  /// detail::CommandHistory::kPeriods periods back).
  std::optional<double> captured_at{};
};

/// Result of one controller step.
struct StepResult {
  StepStatus status = StepStatus::SolverFailure;  ///< what happened.
  CommandSource source = CommandSource::Zero;     ///< where `command` comes from.
  std::vector<VecX> command;        ///< joint velocities to apply now, one vector per arm.
  VecX plan;                        ///< the free inputs the command was taken from (x layout).
  double cost = 0.0;                ///< cost (eq. 11) of the solver's point.
  double max_violation = 0.0;       ///< largest violation at the solver's point, re-checked by vpc
                                    ///< (natural units; terminal rows excluded).
  double terminal_violation = 0.0;  ///< violation of the terminal rows at the solver's point.
  std::string worst_constraint;     ///< label of the most violated row, when the violation
                                    ///< exceeds the feasibility tolerance.
  int evaluations = 0;              ///< objective evaluations, all solves of this step.
  bool coupled = false;  ///< the plan is a solution with a row coupling two arms within the
                         ///< screening margin of active: the next step makes no attempt with
                         ///< each arm alone on its own rows (ArmSplit::WhileApart, InTurn).
  bool stalled = false;  ///< the arms in turn made a plan that costs less than 1 % below the
                         ///< last step's, or the whole problem one that costs 1 % below it or
                         ///< more, or the plan is `coupled` with one arm's cost under 1 % of
                         ///< another's (an arm idle at its goal): the next step solves the
                         ///< whole problem, not the arms in turn (ArmSplit::InTurn). A step the
                         ///< deadline cut keeps the last uncut step's value.
  bool stuck = false;    ///< the loop has stalled pressed against d_min or a joint limit, or is
                         ///< escaping such a stall (ControllerOptions::stall_escape): the next
                         ///< step solves with the escape's term in the cost.
  double solve_time_s = 0.0;  ///< time of the step on the controller's clock (wall time).
  SolverStatus solver_status = SolverStatus::Failure;  ///< the last NLopt run's status.
  int nlopt_code = 0;                                  ///< its raw return code.
  std::string message;                                 ///< explanation of a non-Solved status.
  int predicted_points = 0;  ///< points taken from the prediction (unseen or outliers).
  int outliers = 0;          ///< seen points beyond ControllerOptions::outlier_gate.
  int held_arms = 0;         ///< arms held for a lost target (StepStatus::TargetLost).
  std::vector<bool> held;    ///< per arm: whether it is one of them (the message says why).
  /// Whether the step ran partly on predicted features.
  bool on_prediction() const { return predicted_points > 0; }
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/solver/step_result.hxx>
#endif
