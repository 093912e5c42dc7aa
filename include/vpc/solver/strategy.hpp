/// @file
/// @brief How the controller solves its problem: the levers of the solver strategy (the start
/// points, preconditioning, row screening, the arms solved one by one), each with the options only
/// it has. ControllerOptions::strategy holds them (control/controller_options.hpp); the step solver
/// (solver/step_solver.hpp) follows them.
#pragma once

#include <optional>

namespace vpc {

/// Where a step without a usable previous plan starts (the first step, a step after a failure,
/// and, for that arm, the first step after set_target()).
enum class ColdStart {
  Zero,          ///< zero velocity over the horizon.
  ResolvedRate,  ///< per arm, q_dot = -(1/(Np T_s)) (L J)^+ (s - s*) scaled into the first
                 ///< input's bound, held over the horizon (prediction/resolved_rate.hpp); zero
                 ///< where that start breaks a row.
};

/// Where a step with a previous feasible plan starts.
enum class WarmStart {
  None,                ///< every step starts cold.
  Shifted,             ///< the previous plan shifted by one period.
  ShiftedOrUnshifted,  ///< also the previous plan as it was, when it meets every row and costs
                       ///< less: where the first input's bound is the tighter, a shifted plan's
                       ///< new first input is cut to it while the arms catch up with the plan.
};

/// Solving in variables preconditioned by the Gauss-Newton Hessian of the cost at the start
/// (solver/preconditioner.hpp); the box bounds then become rows.
struct Preconditioning {
  double regularization = 1e-5;  ///< mu / mean diagonal of that Hessian, > 0.
  double damping = 0.02;  ///< kappa >= 0: each arm's block also gets kappa f_a times its mean
                          ///< diagonal, f_a the arm's cost share (Levenberg-Marquardt); 0: none.
};

/// Giving the solver only the rows near active and one guard row, an upper bound of all the
/// others (solver/working_set.hpp); every row is still re-checked.
struct Screening {
  double margin = 0.5;  ///< keep rows whose scaled value is >= -margin, > 0.
  bool box = true;      ///< from a warm start and preconditioned, also leave out the box rows of
                        ///< the first inputs while all are farther than the margin from their
                        ///< bounds, and those of the later inputs likewise.
};

/// Whether the arms are solved one by one.
enum class ArmSplit {
  Never,       ///< every solve is one problem over every arm.
  WhileApart,  ///< where no arm-arm row is near active, each arm alone on its own rows, the
               ///< arm-arm rows checked at the joined point (the whole problem if one fails).
               ///< Needs preconditioning and screening.
  InTurn,      ///< WhileApart, and where an arm-arm row is near active (or the joined point
               ///< breaks one), the arms in turn: each on its own rows and the arm-arm rows, the
               ///< other arms held at their latest inputs, so that the joined point meets every
               ///< row. A step whose plan stalled (StepResult::stalled: in turn, it costs less than
               ///< 1 % below the last step's; whole, it costs 1 % below it or more; or, near
               ///< the other arm, one arm's cost is under 1 % of another's) has the next one
               ///< solve the whole problem instead: arms pressed
               ///< against each other may each be unable to progress alone, and an arm at its
               ///< goal has no reason of its own to give way. The default: faster where the
               ///< arms stay near each other (section 5.3), as fast elsewhere (docs/design.md).
};

/// How the controller solves its problem: each lever, with the options only it has.
struct SolverStrategy {
  ColdStart cold_start = ColdStart::ResolvedRate;        ///< start without a plan.
  WarmStart warm_start = WarmStart::ShiftedOrUnshifted;  ///< start from the previous plan.
  std::optional<Preconditioning> precondition = Preconditioning{};  ///< nullopt: own variables.
  std::optional<Screening> screening = Screening{};  ///< nullopt: the solver gets every row.
  ArmSplit arms = ArmSplit::InTurn;                  ///< with two arms or more.
};

namespace detail {

/// ArmSplit::InTurn: a plan of the arms in turn whose cost is not below (1 - this) times the last
/// step's has stalled; a plan of the whole problem whose cost is below it is kept (stalled too),
/// and one whose cost fell less hands back to the arms in turn.
inline constexpr double kInTurnMinDecrease = 0.01;
/// ArmSplit::InTurn: near an arm-arm row, an arm whose cost is below this times another arm's is
/// idle (at or near its goal): its own solve gives it no reason to move out of the other's way,
/// so the plan has stalled too.
inline constexpr double kInTurnIdleShare = 0.01;

}  // namespace detail
}  // namespace vpc
