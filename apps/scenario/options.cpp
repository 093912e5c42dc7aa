#include "options.hpp"

#include <cstdint>

#include "json_writer.hpp"
#include "report_format.hpp"
#include "yaml_reader.hpp"

namespace vpc::app {

using detail::child_path;
using detail::index_path;
using detail::is_non_negative;
using detail::is_positive;
using detail::keys_of;

// --- Keys ----------------------------------------------------------------------------------------

const std::vector<std::string>& controller_keys() {
  static const std::vector<std::string> keys = {"model",
                                                "depth",
                                                "horizon",
                                                "control_horizon",
                                                "dt",
                                                "velocity_bound_first",
                                                "velocity_bound_later",
                                                "image_min",
                                                "image_max",
                                                "d_min",
                                                "terminal_tolerance",
                                                "link_radius",
                                                "collision_model",
                                                "self_collision",
                                                "self_d_min",
                                                "joint_noise_std",
                                                "input_weight",
                                                "input_rate_weight",
                                                "constraints",
                                                "kind",
                                                "ibvs_gain"};
  return keys;
}

const std::vector<std::string>& constraint_keys() {
  static const std::vector<std::string> keys = {"joint_limits", "image_bounds", "arm_distances",
                                                "obstacle_distances", "terminal"};
  return keys;
}

const std::vector<std::string>& solver_keys() {
  static const std::vector<std::string> keys = {"algorithm",
                                                "max_step_evaluations",
                                                "max_time_s",
                                                "max_evaluations",
                                                "ftol_rel",
                                                "ftol_abs",
                                                "xtol_rel",
                                                "xtol_abs",
                                                "constraint_tolerance",
                                                "feasibility_tolerance",
                                                "cold_start",
                                                "warm_start",
                                                "precondition",
                                                "precondition_regularization",
                                                "precondition_damping",
                                                "screening",
                                                "screening_margin",
                                                "screening_box",
                                                "arms",
                                                "target_motion",
                                                "target_motion_gain",
                                                "stall_escape"};
  return keys;
}

const std::vector<std::string>& simulation_keys() {
  static const std::vector<std::string> keys = {
      "duration", "convergence_tolerance", "stop_when_converged",
      "dwell_s",  "feature_noise_std",     "seed"};
  return keys;
}

// --- Readers -------------------------------------------------------------------------------------

VpcOptions read_controller(const detail::Reader& r, const YAML::Node& n, VpcOptions c) {
  const std::string p = "controller";
  r.check_map(n, p, keys_of("controller"));
  if (n["model"].IsDefined()) {
    const std::string m =
        r.choice(n["model"], child_path(p, "model"), {"global", "local_euler", "local_rk4"});
    c.model = m == "global"        ? PredictionModel::Global
              : m == "local_euler" ? PredictionModel::LocalEuler
                                   : PredictionModel::LocalRK4;
  }
  if (n["depth"].IsDefined()) {
    c.depth = *depth_from_name(
        r.choice(n["depth"], child_path(p, "depth"),
                 {depth_name(DepthPolicy::Real), depth_name(DepthPolicy::Desired)}));
  }
  if (n["horizon"].IsDefined()) {
    c.horizon = static_cast<int>(
        r.integer(n["horizon"], child_path(p, "horizon"), 1, kMaxHorizon,
                  "the controller's matrices grow as horizon squared; the paper uses 5"));
  }
  if (n["control_horizon"].IsDefined()) {
    c.control_horizon = static_cast<int>(
        r.integer(n["control_horizon"], child_path(p, "control_horizon"), 0, c.horizon,
                  "the free inputs are at most the horizon (" + std::to_string(c.horizon) +
                      "); 0 frees every input"));
  } else if (c.control_horizon > c.horizon) {
    r.fail(child_path(p, "horizon"), n["horizon"],
           "horizon = " + std::to_string(c.horizon) + " is below control_horizon = " +
               std::to_string(c.control_horizon) + "; set controller.control_horizon <= horizon");
  }
  c.dt = r.number_or(n, p, "dt", c.dt, is_positive, "> 0 s");
  c.velocity_bound_first =
      r.number_or(n, p, "velocity_bound_first", c.velocity_bound_first, is_positive, "> 0 rad/s");
  c.velocity_bound_later =
      r.number_or(n, p, "velocity_bound_later", c.velocity_bound_later, is_positive, "> 0 rad/s");
  if (n["image_min"].IsDefined()) {
    c.image_min = r.vector(n["image_min"], child_path(p, "image_min"), 2);
  }
  if (n["image_max"].IsDefined()) {
    c.image_max = r.vector(n["image_max"], child_path(p, "image_max"), 2);
  }
  for (Index i = 0; i < 2; ++i) {
    if (!(c.image_min(i) < c.image_max(i))) {
      const std::string k = n["image_min"].IsDefined() ? "image_min" : "image_max";
      const std::string at = std::to_string(i);
      r.fail(index_path(child_path(p, k), static_cast<std::size_t>(i)), n[k],
             "image_min[" + at + "] = " + format_exact(c.image_min(i)) + " must be < image_max[" +
                 at + "] = " + format_exact(c.image_max(i)));
    }
  }
  c.d_min = r.number_or(n, p, "d_min", c.d_min, is_non_negative, ">= 0 m");
  c.terminal_tolerance =
      r.number_or(n, p, "terminal_tolerance", c.terminal_tolerance, is_non_negative, ">= 0");
  c.link_radius = r.number_or(n, p, "link_radius", c.link_radius, is_non_negative, ">= 0 m");
  if (n["collision_model"].IsDefined()) {
    const std::string model = r.choice(n["collision_model"], child_path(p, "collision_model"),
                                       {"mixed", "capsules", "paper_segments"});
    c.collision_model = model == "paper_segments" ? CollisionModel::PaperSegments
                        : model == "capsules"     ? CollisionModel::Capsules
                                                  : CollisionModel::Mixed;
  }
  c.self_collision = r.boolean_or(n, p, "self_collision", c.self_collision);
  c.self_d_min = r.number_or(n, p, "self_d_min", c.self_d_min, is_non_negative, ">= 0 m");
  c.joint_noise_std =
      r.number_or(n, p, "joint_noise_std", c.joint_noise_std, is_non_negative, ">= 0 rad");
  c.input_weight = r.number_or(n, p, "input_weight", c.input_weight, is_non_negative, ">= 0");
  c.input_rate_weight =
      r.number_or(n, p, "input_rate_weight", c.input_rate_weight, is_non_negative, ">= 0");
  if (n["constraints"].IsDefined()) {
    const YAML::Node k = n["constraints"];
    const std::string kp = child_path(p, "constraints");
    r.check_map(k, kp, keys_of("controller.constraints"));
    c.joint_limits = r.boolean_or(k, kp, "joint_limits", c.joint_limits);
    c.image_bounds = r.boolean_or(k, kp, "image_bounds", c.image_bounds);
    c.arm_distances = r.boolean_or(k, kp, "arm_distances", c.arm_distances);
    c.obstacle_distances = r.boolean_or(k, kp, "obstacle_distances", c.obstacle_distances);
    c.terminal = r.boolean_or(k, kp, "terminal", c.terminal);
  }
  return c;
}

ControllerOptions read_solver(const detail::Reader& r, const YAML::Node& n, ControllerOptions s) {
  const std::string p = "solver";
  r.check_map(n, p, keys_of("solver"));
  SolverOptions& o = s.solver;
  SolverStrategy& st = s.strategy;
  if (n["algorithm"].IsDefined()) {
    const std::string a =
        r.choice(n["algorithm"], child_path(p, "algorithm"), {"slsqp", "mma", "ccsaq"});
    o.algorithm = a == "slsqp" ? SolverAlgorithm::Slsqp
                  : a == "mma" ? SolverAlgorithm::Mma
                               : SolverAlgorithm::Ccsaq;
  }
  if (n["max_step_evaluations"].IsDefined()) {
    s.max_step_evaluations = static_cast<int>(
        r.integer(n["max_step_evaluations"], child_path(p, "max_step_evaluations"), 1, 100000000));
  }
  s.max_time_s = r.number_or(n, p, "max_time_s", s.max_time_s, is_positive, "> 0 s");
  if (n["max_evaluations"].IsDefined()) {
    o.max_evaluations = static_cast<int>(
        r.integer(n["max_evaluations"], child_path(p, "max_evaluations"), 1, 100000000));
  }
  o.ftol_rel = r.number_or(n, p, "ftol_rel", o.ftol_rel, is_non_negative, ">= 0");
  o.ftol_abs = r.number_or(n, p, "ftol_abs", o.ftol_abs, is_non_negative, ">= 0");
  o.xtol_rel = r.number_or(n, p, "xtol_rel", o.xtol_rel, is_non_negative, ">= 0");
  o.xtol_abs = r.number_or(n, p, "xtol_abs", o.xtol_abs, is_non_negative, ">= 0");
  o.constraint_tolerance =
      r.number_or(n, p, "constraint_tolerance", o.constraint_tolerance, is_non_negative, ">= 0");
  s.feasibility_tolerance =
      r.number_or(n, p, "feasibility_tolerance", s.feasibility_tolerance, is_non_negative, ">= 0");
  if (n["cold_start"].IsDefined()) {
    st.cold_start =
        r.choice(n["cold_start"], child_path(p, "cold_start"), {"resolved_rate", "zero"}) == "zero"
            ? ColdStart::Zero
            : ColdStart::ResolvedRate;
  }
  if (n["warm_start"].IsDefined()) {
    const std::string w = r.choice(n["warm_start"], child_path(p, "warm_start"),
                                   {"shifted_or_unshifted", "shifted", "none"});
    st.warm_start = w == "none"      ? WarmStart::None
                    : w == "shifted" ? WarmStart::Shifted
                                     : WarmStart::ShiftedOrUnshifted;
  }
  // A lever switched off takes its options with it: giving one of them is an error, and the
  // defaults of the levers that need it follow (docs/scenarios.md).
  const auto lever = [&](const char* key, bool on, const std::vector<const char*>& options) {
    const bool value = r.boolean_or(n, p, key, on);
    for (const char* k : options) {
      if (!value && n[k].IsDefined()) {
        r.fail(child_path(p, k), n[k],
               std::string(k) + " has no effect with solver." + key +
                   " = false; remove it or turn " + key + " on");
      }
    }
    return value;
  };
  if (lever("precondition", st.precondition.has_value(),
            {"precondition_regularization", "precondition_damping"})) {
    Preconditioning pc = st.precondition.value_or(Preconditioning{});
    pc.regularization =
        r.number_or(n, p, "precondition_regularization", pc.regularization, is_positive, "> 0");
    pc.damping = r.number_or(n, p, "precondition_damping", pc.damping, is_non_negative, ">= 0");
    st.precondition = pc;
  } else {
    st.precondition.reset();
  }
  if (lever("screening", st.screening.has_value(), {"screening_margin", "screening_box"})) {
    Screening sc = st.screening.value_or(Screening{});
    sc.margin = r.number_or(n, p, "screening_margin", sc.margin, is_positive, "> 0");
    // The box rows are left out only from a warm start in preconditioned variables.
    const bool box_possible = st.precondition && st.warm_start != WarmStart::None;
    sc.box = r.boolean_or(n, p, "screening_box", sc.box && box_possible);
    if (sc.box && !box_possible) {
      r.fail(child_path(p, "screening_box"), n["screening_box"],
             "screening_box = true has no effect without solver.precondition and a warm start "
             "(solver.warm_start != none)");
    }
    st.screening = sc;
  } else {
    st.screening.reset();
  }
  const bool split_possible = st.precondition && st.screening;
  if (n["arms"].IsDefined()) {
    const std::string arms =
        r.choice(n["arms"], child_path(p, "arms"), {"in_turn", "while_apart", "never"});
    if (arms != "never" && !split_possible) {
      r.fail(child_path(p, "arms"), n["arms"],
             "arms = " + arms + " needs solver.precondition and solver.screening; set arms: never");
    }
    st.arms = *arms_from_name(arms);
  } else if (!split_possible) {
    st.arms = ArmSplit::Never;
  }
  const bool moving = r.boolean_or(n, p, "target_motion", s.target_motion.has_value());
  if (moving) {
    TargetMotion tm = s.target_motion.value_or(TargetMotion{});
    tm.gain = r.number_or(
        n, p, "target_motion_gain", tm.gain, [](double v) { return v > 0.0 && v <= 1.0; },
        "in (0, 1]");
    s.target_motion = tm;
  } else {
    if (n["target_motion_gain"].IsDefined()) {
      r.fail(child_path(p, "target_motion_gain"), n["target_motion_gain"],
             "target_motion_gain has no effect with solver.target_motion = false");
    }
    s.target_motion.reset();
  }
  if (!r.boolean_or(n, p, "stall_escape", s.stall_escape.has_value())) {
    s.stall_escape.reset();
  } else if (!s.stall_escape) {
    s.stall_escape = StallEscape{};
  }
  return s;
}

void read_controller_kind(const detail::Reader& r, const YAML::Node& n, Scenario& sc) {
  const std::string p = "controller";
  if (n["kind"].IsDefined()) {
    sc.kind = r.choice(n["kind"], child_path(p, "kind"), {"vpc", "ibvs"}) == "ibvs"
                  ? ControllerKind::Ibvs
                  : ControllerKind::Vpc;
  }
  if (n["ibvs_gain"].IsDefined() && sc.kind != ControllerKind::Ibvs) {
    r.fail(child_path(p, "ibvs_gain"), n["ibvs_gain"],
           "ibvs_gain has no effect with controller.kind = vpc; set kind: ibvs or remove it");
  }
  sc.ibvs.gain = r.number_or(n, p, "ibvs_gain", sc.ibvs.gain, is_positive, "> 0 (1/s)");
}

SimulationConfig read_simulation(const detail::Reader& r, const YAML::Node& n, SimulationConfig s) {
  const std::string p = "simulation";
  r.check_map(n, p, keys_of("simulation"));
  s.loop.duration = r.number_or(n, p, "duration", s.loop.duration, is_positive, "> 0 s");
  s.loop.convergence_tolerance = r.number_or(n, p, "convergence_tolerance",
                                             s.loop.convergence_tolerance, is_non_negative, ">= 0");
  s.loop.stop_when_converged =
      r.boolean_or(n, p, "stop_when_converged", s.loop.stop_when_converged);
  s.loop.dwell_s = r.number_or(n, p, "dwell_s", s.loop.dwell_s, is_non_negative, ">= 0 s");
  s.feature_noise_std =
      r.number_or(n, p, "feature_noise_std", s.feature_noise_std, is_non_negative, ">= 0");
  if (n["seed"].IsDefined()) {
    // The simulator's std::mt19937 takes a 32-bit seed: a larger one would be truncated.
    s.seed =
        static_cast<std::uint64_t>(r.integer(n["seed"], child_path(p, "seed"), 0, 4294967295LL));
  }
  return s;
}

// --- JSON ----------------------------------------------------------------------------------------

void write_controller(JsonWriter& w, const std::string& key, const Scenario& sc) {
  const VpcOptions& c = sc.controller;
  w.key(key);
  w.begin_object();
  w.member("kind", sc.kind == ControllerKind::Ibvs ? "ibvs" : "vpc");
  if (sc.kind == ControllerKind::Ibvs) w.member("ibvs_gain", sc.ibvs.gain);
  w.key("model");
  w.value(c.model == PredictionModel::Global       ? "global"
          : c.model == PredictionModel::LocalEuler ? "local_euler"
                                                   : "local_rk4");
  w.member("depth", depth_name(c.depth));
  w.member("horizon", c.horizon);
  w.member("control_horizon", c.control_horizon);
  w.member("dt", c.dt);
  w.member("velocity_bound_first", c.velocity_bound_first);
  w.member("velocity_bound_later", c.velocity_bound_later);
  w.key("image_min");
  w.numbers(c.image_min);
  w.key("image_max");
  w.numbers(c.image_max);
  w.member("d_min", c.d_min);
  w.member("terminal_tolerance", c.terminal_tolerance);
  w.member("link_radius", c.link_radius);
  w.member("collision_model", c.collision_model == CollisionModel::PaperSegments ? "paper_segments"
                              : c.collision_model == CollisionModel::Capsules    ? "capsules"
                                                                                 : "mixed");
  w.member("self_collision", c.self_collision);
  w.member("self_d_min", c.self_d_min);
  w.member("joint_noise_std", c.joint_noise_std);
  w.member("input_weight", c.input_weight);
  w.member("input_rate_weight", c.input_rate_weight);
  w.key("constraints");
  w.begin_object();
  w.member("joint_limits", c.joint_limits);
  w.member("image_bounds", c.image_bounds);
  w.member("arm_distances", c.arm_distances);
  w.member("obstacle_distances", c.obstacle_distances);
  w.member("terminal", c.terminal);
  w.end_object();
  w.end_object();
}

void write_solver(JsonWriter& w, const std::string& key, const ControllerOptions& s) {
  const SolverOptions& o = s.solver;
  const SolverStrategy& st = s.strategy;
  w.key(key);
  w.begin_object();
  w.member("algorithm", algorithm_name(o.algorithm));
  w.member("max_step_evaluations", s.max_step_evaluations);
  w.member("max_time_s", s.max_time_s);
  w.member("max_evaluations", o.max_evaluations);
  w.member("ftol_rel", o.ftol_rel);
  w.member("ftol_abs", o.ftol_abs);
  w.member("xtol_rel", o.xtol_rel);
  w.member("xtol_abs", o.xtol_abs);
  w.member("constraint_tolerance", o.constraint_tolerance);
  w.member("feasibility_tolerance", s.feasibility_tolerance);
  w.member("cold_start", st.cold_start == ColdStart::Zero ? "zero" : "resolved_rate");
  w.member("warm_start", st.warm_start == WarmStart::None      ? "none"
                         : st.warm_start == WarmStart::Shifted ? "shifted"
                                                               : "shifted_or_unshifted");
  w.member("precondition", st.precondition.has_value());
  if (st.precondition) {
    w.member("precondition_regularization", st.precondition->regularization);
    w.member("precondition_damping", st.precondition->damping);
  }
  w.member("screening", st.screening.has_value());
  if (st.screening) {
    w.member("screening_margin", st.screening->margin);
    w.member("screening_box", st.screening->box);
  }
  w.member("arms", arms_name(st.arms));
  w.member("target_motion", s.target_motion.has_value());
  if (s.target_motion) w.member("target_motion_gain", s.target_motion->gain);
  w.member("stall_escape", s.stall_escape.has_value());
  w.end_object();
}

void write_simulation(JsonWriter& w, const std::string& key, const SimulationConfig& s) {
  w.key(key);
  w.begin_object();
  w.member("duration", s.loop.duration);
  w.member("convergence_tolerance", s.loop.convergence_tolerance);
  w.member("stop_when_converged", s.loop.stop_when_converged);
  w.member("dwell_s", s.loop.dwell_s);
  w.member("feature_noise_std", s.feature_noise_std);
  w.member("seed", s.seed);
  w.end_object();
}

std::string arms_name(ArmSplit a) {
  switch (a) {
    case ArmSplit::InTurn:
      return "in_turn";
    case ArmSplit::WhileApart:
      return "while_apart";
    case ArmSplit::Never:
      break;
  }
  return "never";
}

std::optional<ArmSplit> arms_from_name(const std::string& name) {
  for (const ArmSplit a : {ArmSplit::InTurn, ArmSplit::WhileApart, ArmSplit::Never}) {
    if (name == arms_name(a)) return a;
  }
  return std::nullopt;
}

std::string depth_name(DepthPolicy d) { return d == DepthPolicy::Real ? "real" : "desired"; }

std::optional<DepthPolicy> depth_from_name(const std::string& name) {
  for (const DepthPolicy d : {DepthPolicy::Real, DepthPolicy::Desired}) {
    if (name == depth_name(d)) return d;
  }
  return std::nullopt;
}

std::string algorithm_name(SolverAlgorithm a) {
  switch (a) {
    case SolverAlgorithm::Mma:
      return "mma";
    case SolverAlgorithm::Ccsaq:
      return "ccsaq";
    case SolverAlgorithm::Slsqp:
      break;
  }
  return "slsqp";
}

// --- The campaign's settings ---------------------------------------------------------------------

ControllerOptions campaign_controller_options() {
  ControllerOptions c;
  c.max_time_s = 1.0;  // the evaluation cap ends every solve: runs repeat on any machine
  return c;
}

}  // namespace vpc::app
