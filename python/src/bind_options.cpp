// The options of the Python module: VpcOptions, ControllerOptions and their parts, each a class
// with keyword-argument construction checked by the library's own validation, and paper_exact().
#include "bindings.hpp"

namespace vpc::python {
namespace {

void bind_enums(py::module_& m) {
  py::enum_<PredictionModel>(m, "PredictionModel", "The predictor of the features (paper 3).")
      .value("Global", PredictionModel::Global)
      .value("LocalEuler", PredictionModel::LocalEuler)
      .value("LocalRK4", PredictionModel::LocalRK4);
  py::enum_<DepthPolicy>(m, "DepthPolicy")
      .value("Real", DepthPolicy::Real)
      .value("Desired", DepthPolicy::Desired);
  py::enum_<CollisionModel>(m, "CollisionModel", "The shapes of the distance rows (eq. 16).")
      .value("Capsules", CollisionModel::Capsules)
      .value("PaperSegments", CollisionModel::PaperSegments)
      .value("Mixed", CollisionModel::Mixed);
  py::enum_<ColdStart>(m, "ColdStart")
      .value("Zero", ColdStart::Zero)
      .value("ResolvedRate", ColdStart::ResolvedRate);
  py::enum_<WarmStart>(m, "WarmStart")
      .value("None_", WarmStart::None)
      .value("Shifted", WarmStart::Shifted)
      .value("ShiftedOrUnshifted", WarmStart::ShiftedOrUnshifted);
  py::enum_<ArmSplit>(m, "ArmSplit")
      .value("Never", ArmSplit::Never)
      .value("WhileApart", ArmSplit::WhileApart)
      .value("InTurn", ArmSplit::InTurn);
  py::enum_<SolverAlgorithm>(m, "SolverAlgorithm")
      .value("Slsqp", SolverAlgorithm::Slsqp)
      .value("Mma", SolverAlgorithm::Mma)
      .value("Ccsaq", SolverAlgorithm::Ccsaq);
}

void bind_rules(py::module_& m) {
  py::class_<LinkMatch> match(m, "LinkMatch", "One side of a PairRule: the links it matches.");
  Fields<LinkMatch>(match, "LinkMatch")
      .field("arm", &LinkMatch::arm, "the arm (0-based); -1: any arm")
      .field("link", &LinkMatch::link, "a URDF link name of that arm; '': any link of it")
      .finish();
  py::class_<PairRule> rule(m, "PairRule",
                            "A clearance per pair, or a pair left out (VpcOptions.clearances).");
  Fields<PairRule>(rule, "PairRule")
      .field("a", &PairRule::a, "the first side, a LinkMatch")
      .field("b", &PairRule::b, "the second side (unused with obstacle)")
      .field("obstacle", &PairRule::obstacle, "an obstacle's name, '*' for any; '': b is a link")
      .field("d_min", &PairRule::d_min, "the pairs' clearance, metres; None: left out")
      .finish();
}

void bind_problem_options(py::module_& m) {
  py::class_<VpcOptions> c(m, "VpcOptions",
                           "The quantities of the problem of eq. (10)-(18); the defaults are the "
                           "project's tuned controller.");
  Fields<VpcOptions>(c, "VpcOptions")
      .field("horizon", &VpcOptions::horizon, "Np >= 1")
      .field("control_horizon", &VpcOptions::control_horizon, "Nc, 0 <= Nc <= Np; 0: Nc = Np")
      .field("dt", &VpcOptions::dt, "T_s, seconds, > 0")
      .field("velocity_bound_first", &VpcOptions::velocity_bound_first, "rad/s, > 0 (eq. 13)")
      .field("velocity_bound_later", &VpcOptions::velocity_bound_later, "rad/s, > 0 (eq. 13)")
      .field("image_min", &VpcOptions::image_min, "S_min (X, Y), normalised (eq. 15)")
      .field("image_max", &VpcOptions::image_max, "S_max (X, Y), normalised (eq. 15)")
      .field("d_min", &VpcOptions::d_min, "metres, >= 0 (eq. 16)")
      .field("terminal_tolerance", &VpcOptions::terminal_tolerance, "delta_tc (eq. 17)")
      .field("input_weight", &VpcOptions::input_weight, "lambda >= 0")
      .field("input_rate_weight", &VpcOptions::input_rate_weight, "rho >= 0")
      .field("model", &VpcOptions::model, "the predictor")
      .field("depth", &VpcOptions::depth, "the depth the predictor uses")
      .field("joint_limits", &VpcOptions::joint_limits, "eq. (14)")
      .field("image_bounds", &VpcOptions::image_bounds, "eq. (15)")
      .field("arm_distances", &VpcOptions::arm_distances, "eq. (16) between arms")
      .field("obstacle_distances", &VpcOptions::obstacle_distances, "eq. (16) to obstacles")
      .field("terminal", &VpcOptions::terminal, "eq. (17)")
      .field("collision_model", &VpcOptions::collision_model, "the shapes of eq. (16)")
      .field("link_radius", &VpcOptions::link_radius, "the paper's segments' radius, metres")
      .field("self_collision", &VpcOptions::self_collision, "rows between links of one arm")
      .field("self_d_min", &VpcOptions::self_d_min, "metres, >= 0")
      .field("clearances", &VpcOptions::clearances, "a list of PairRule, later rules first")
      .field("joint_noise_std", &VpcOptions::joint_noise_std, "rad, >= 0")
      .finish([](const VpcOptions& o) { detail::validate(o); });
}

void bind_controller_options(py::module_& m) {
  py::class_<Preconditioning> pre(m, "Preconditioning");
  Fields<Preconditioning>(pre, "Preconditioning")
      .field("regularization", &Preconditioning::regularization, "mu, > 0")
      .field("damping", &Preconditioning::damping, "kappa >= 0")
      .finish();
  py::class_<Screening> scr(m, "Screening");
  Fields<Screening>(scr, "Screening")
      .field("margin", &Screening::margin, "> 0")
      .field("box", &Screening::box, "also leave out far box rows")
      .finish();
  py::class_<SolverStrategy> st(m, "SolverStrategy", "How the controller solves its problem.");
  Fields<SolverStrategy>(st, "SolverStrategy")
      .field("cold_start", &SolverStrategy::cold_start, "start without a plan")
      .field("warm_start", &SolverStrategy::warm_start, "start from the previous plan")
      .field("precondition", &SolverStrategy::precondition, "Preconditioning, or None")
      .field("screening", &SolverStrategy::screening, "Screening, or None")
      .field("arms", &SolverStrategy::arms, "ArmSplit, with two arms or more")
      .finish();
  py::class_<TargetMotion> tm(m, "TargetMotion");
  Fields<TargetMotion>(tm, "TargetMotion").field("gain", &TargetMotion::gain, "(0, 1]").finish();
  py::class_<StallEscape> se(m, "StallEscape");
  Fields<StallEscape>(se, "StallEscape")
      .field("window", &StallEscape::window, "periods, >= 1")
      .field("min_decrease", &StallEscape::min_decrease, "(0, 1)")
      .field("release", &StallEscape::release, "(0, 1)")
      .field("max_periods", &StallEscape::max_periods, ">= 1")
      .field("push_weight", &StallEscape::push_weight, "> 0")
      .field("push_margin", &StallEscape::push_margin, "rad or m, > 0")
      .field("yield_periods", &StallEscape::yield_periods, "periods, >= 0")
      .field("yield_weight", &StallEscape::yield_weight, "(0, 1]")
      .finish();
  py::class_<SolverOptions> so(m, "SolverOptions", "NLopt's algorithm and stopping criteria.");
  Fields<SolverOptions>(so, "SolverOptions")
      .field("algorithm", &SolverOptions::algorithm, "SolverAlgorithm")
      .field("max_evaluations", &SolverOptions::max_evaluations, "per run, > 0")
      .field("ftol_rel", &SolverOptions::ftol_rel, "")
      .field("ftol_abs", &SolverOptions::ftol_abs, "")
      .field("xtol_rel", &SolverOptions::xtol_rel, "")
      .field("xtol_abs", &SolverOptions::xtol_abs, "")
      .field("constraint_tolerance", &SolverOptions::constraint_tolerance, "")
      .finish();

  py::class_<ControllerOptions> c(m, "ControllerOptions",
                                  "VpcController's options beyond the problem's: the step's "
                                  "budget and deadline, the strategy, the stall escape.");
  Fields<ControllerOptions>(c, "ControllerOptions")
      .field("max_step_evaluations", &ControllerOptions::max_step_evaluations, ">= 1")
      .field("max_time_s", &ControllerOptions::max_time_s, "the step's deadline, seconds, > 0")
      .field("feasibility_tolerance", &ControllerOptions::feasibility_tolerance, ">= 0")
      .field("target_motion", &ControllerOptions::target_motion, "TargetMotion, or None")
      .field("max_lost_periods", &ControllerOptions::max_lost_periods, ">= 0")
      .field("outlier_gate", &ControllerOptions::outlier_gate, "normalised units, or None")
      .field("outlier_reacquire_periods", &ControllerOptions::outlier_reacquire_periods, ">= 1")
      .field("strategy", &ControllerOptions::strategy, "SolverStrategy")
      .field("solver", &ControllerOptions::solver, "SolverOptions")
      .field("stall_escape", &ControllerOptions::stall_escape, "StallEscape, or None")
      .finish([](const ControllerOptions& o) { detail::validate(o); });

  py::class_<VpcConfiguration> cfg(m, "VpcConfiguration",
                                   "A whole configuration: the problem's and the controller's "
                                   "options.");
  Fields<VpcConfiguration>(cfg, "VpcConfiguration")
      .field("problem", &VpcConfiguration::problem, "VpcOptions")
      .field("controller", &VpcConfiguration::controller, "ControllerOptions")
      .finish([](const VpcConfiguration& o) {
        detail::validate(o.problem);
        detail::validate(o.controller);
      });
  m.def("paper_exact", &paper_exact,
        "The paper's literal problem: its cost alone, its link segments, every row, every input "
        "free.");
}

}  // namespace

void bind_options(py::module_& m) {
  bind_enums(m);
  bind_rules(m);
  bind_problem_options(m);
  bind_controller_options(m);
}

}  // namespace vpc::python
