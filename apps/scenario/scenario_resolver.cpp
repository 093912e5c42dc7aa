#include "scenario_resolver.hpp"

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <vpc/core/error.hpp>
#include <vpc/geometry/obstacle.hpp>

#include "model_file.hpp"
#include "options.hpp"
#include "report_format.hpp"
#include "scenario_arms.hpp"
#include "scenario_clearances.hpp"
#include "scenario_robot.hpp"
#include "yaml_reader.hpp"

namespace vpc::app::detail {

namespace {

/// Reads one entry of `obstacles`.
Obstacle read_obstacle(const Reader& r,
                       const YAML::Node& n,
                       const std::string& path,
                       std::size_t index) {
  r.check_map(n, path, keys_of("obstacles[]"));
  std::string shape;
  for (const char* s : {"sphere", "box", "cylinder", "capsule"}) {
    if (n[s].IsDefined()) {
      if (!shape.empty()) {
        r.fail(child_path(path, s), n[s], "an obstacle has one shape; '" + shape + "' is set too");
      }
      shape = s;
    }
  }
  if (shape.empty()) {
    r.fail(path, n, "missing shape; expected one of the keys sphere, box, cylinder, capsule");
  }
  const std::string name = n["name"].IsDefined() ? r.string(n["name"], child_path(path, "name"))
                                                 : "obstacle_" + std::to_string(index);
  const std::string sp = child_path(path, shape);
  const YAML::Node s = n[shape];
  try {
    if (shape == "sphere") {
      r.check_map(s, sp, keys_of("obstacles[].sphere"));
      const Vec3 c = r.vec3(r.required(s, sp, "center"), child_path(sp, "center"));
      const double radius =
          s["radius"].IsDefined()
              ? r.number_in(s["radius"], child_path(sp, "radius"), is_non_negative,
                            ">= 0 m (0: the paper's point obstacle)")
              : 0.0;
      return Obstacle::sphere(c, radius, name);
    }
    r.check_map(s, sp, keys_of("obstacles[]." + shape));
    Pose pose = Pose::Identity();
    pose.translation() = r.vec3(r.required(s, sp, "center"), child_path(sp, "center"));
    if (s["rpy"].IsDefined()) pose.linear() = rpy_rotation(r.vec3(s["rpy"], child_path(sp, "rpy")));
    if (shape == "box") {
      const std::string hp = child_path(sp, "half_extents");
      const YAML::Node hn = r.required(s, sp, "half_extents");
      const Vec3 h = r.vec3(hn, hp);
      for (Index i = 0; i < 3; ++i) {
        if (!(h(i) > 0.0)) {
          r.fail(index_path(hp, static_cast<std::size_t>(i)), hn,
                 "value " + format_exact(h(i)) + " is out of range; expected > 0 m");
        }
      }
      return Obstacle::box(pose, h, name);
    }
    const double radius =
        r.number_in(r.required(s, sp, "radius"), child_path(sp, "radius"), is_positive, "> 0 m");
    if (shape == "cylinder") {
      const double length =
          r.number_in(r.required(s, sp, "length"), child_path(sp, "length"), is_positive, "> 0 m");
      return Obstacle::cylinder(pose, radius, length, name);
    }
    const double length = r.number_in(r.required(s, sp, "length"), child_path(sp, "length"),
                                      is_non_negative, ">= 0 m");
    return Obstacle::capsule(pose, radius, length, name);
  } catch (const vpc::InvalidArgument& e) {
    r.fail(sp, s, strip_vpc_prefix(e.what()));
  }
}

/// Rejects a scenario whose distance pairs cannot be built (a clearance naming a link or an
/// obstacle that does not exist) or whose controller would exceed kMaxControllerBytes.
void check_controller_size(const Reader& r, const YAML::Node& top, const Scenario& sc) {
  ControllerSize size;
  try {
    size = controller_size(sc);
  } catch (const vpc::Error& e) {
    const std::string why = strip_vpc_prefix(e.what());
    // A clearance naming a link or an obstacle that does not exist: the rule's own key.
    const std::string tag = "clearances[";
    const std::size_t at = why.find(tag);
    const YAML::Node rules = lookup(top, "clearances");
    if (at != std::string::npos && rules.IsSequence()) {
      const std::size_t k = std::stoul(why.substr(at + tag.size()));
      if (k < rules.size()) {
        const std::size_t colon = why.find("): ", at);
        r.fail(index_path("clearances", k), rules[k],
               colon == std::string::npos ? why : why.substr(colon + 3));
      }
    }
    r.fail("obstacles", lookup(top, "obstacles"),
           "cannot build the distance pairs of the arms and obstacles: " + why);
  }
  if (size.bytes > kMaxControllerBytes) {
    const auto mb = [](double b) { return std::to_string(static_cast<long long>(b / 1048576.0)); };
    r.fail("controller.horizon", lookup(lookup(top, "controller"), "horizon"),
           "the controller would need about " + mb(size.bytes) + " MB of dense matrices (" +
               std::to_string(size.rows) + " constraint rows x " + std::to_string(size.variables) +
               " variables at horizon " + std::to_string(sc.controller.horizon) +
               "); the limit is " + mb(kMaxControllerBytes) +
               " MB: lower the horizon, or use fewer target points, obstacles or arms");
  }
}

}  // namespace

Scenario resolve(const Reader& r, const YAML::Node& top, Scenario sc) {
  if (!top.IsDefined() || top.IsNull()) {
    r.fail("", top,
           "the file holds no YAML mapping (empty, or only comments); expected a mapping with at "
           "least the keys model_file, arms and q_init");
  }
  if (!top.IsMap()) {
    r.fail("", top,
           std::string("expected a mapping of the scenario's keys (model_file, arms, ...), got ") +
               (top.IsScalar() ? "the scalar " + scalar_text(top) : node_kind(top)));
  }
  r.check_map(top, "", keys_of(""));
  sc.name = top["name"].IsDefined() ? r.string(top["name"], "name")
                                    : std::filesystem::path(r.file()).stem().string();
  if (top["description"].IsDefined()) sc.description = r.string(top["description"], "description");
  sc.model_comparison = r.boolean_or(top, "", "model_comparison", sc.model_comparison);
  const TopModel model = read_top_model(r, top);
  if (model.model) {
    sc.model_file = model.model->path;
    sc.warnings.insert(sc.warnings.end(), model.model->warnings.begin(),
                       model.model->warnings.end());
  }
  sc.packages = read_packages(r, top);
  if (top["joint_convention"].IsDefined()) {
    sc.joint_convention =
        r.choice(top["joint_convention"], "joint_convention", {"urdf", "pr2_paper"}) == "pr2_paper"
            ? JointConvention::Pr2Paper
            : JointConvention::Urdf;
  }
  if (top["preset"].IsDefined()) {
    sc.preset = r.choice(top["preset"], "preset", {"paper_exact"});
    const VpcConfiguration paper = paper_exact();
    sc.controller = paper.problem;
    sc.solver = paper.controller;
  }
  if (top["controller"].IsDefined()) {
    sc.controller = read_controller(r, top["controller"], sc.controller);
    read_controller_kind(r, top["controller"], sc);
  }
  if (top["solver"].IsDefined()) sc.solver = read_solver(r, top["solver"], sc.solver);
  if (top["simulation"].IsDefined()) {
    sc.simulation = read_simulation(r, top["simulation"], sc.simulation);
  }
  // Blame the key that is set (simulation.duration, else controller.dt), never a missing section.
  const YAML::Node duration_node = lookup(lookup(top, "simulation"), "duration");
  const YAML::Node dt_node = lookup(lookup(top, "controller"), "dt");
  const bool blame_dt = !duration_node.IsDefined() && dt_node.IsDefined();
  const std::string duration_text =
      "duration " + format_exact(sc.simulation.loop.duration) + " s" +
      (duration_node.IsDefined() ? std::string() : std::string(" (the default)"));
  if (sc.simulation.loop.duration < sc.controller.dt) {
    r.fail(blame_dt ? "controller.dt" : "simulation.duration", blame_dt ? dt_node : duration_node,
           duration_text + " is shorter than one period controller.dt = " +
               format_exact(sc.controller.dt) + " s");
  }
  // Counted as run_closed_loop() counts them.
  const double periods = std::ceil(sc.simulation.loop.duration / sc.controller.dt - 1e-9);
  if (!(periods <= kMaxPeriods)) {
    r.fail(blame_dt ? "controller.dt" : "simulation.duration", blame_dt ? dt_node : duration_node,
           duration_text + " is " + format_exact(periods) +
               " periods of controller.dt = " + format_exact(sc.controller.dt) +
               " s; a run has at most " + format_exact(kMaxPeriods));
  }

  // Arms: links and models first, so that the joint vectors can be sized and checked.
  const YAML::Node arms = r.required(top, "", "arms");
  if (!arms.IsSequence() || arms.size() == 0) {
    r.fail("arms", arms,
           std::string("expected a non-empty list of arms, got ") +
               (arms.IsSequence() ? "an empty list" : node_kind(arms)));
  }
  if (arms.size() > kMaxArms) {
    r.fail(
        "arms", arms,
        std::to_string(arms.size()) + " arms; a scenario has at most " + std::to_string(kMaxArms));
  }
  check_model_files(r, arms, model);
  for (std::size_t i = 0; i < arms.size(); ++i) {
    ArmRobot robot = read_arm_robot(r, arms[i], i, model, sc);
    sc.arms.push_back(std::move(robot.arm));
    sc.warnings.insert(sc.warnings.end(), robot.warnings.begin(), robot.warnings.end());
  }
  const std::vector<std::optional<VecX>> q_init = read_joint_vectors(r, top, arms, "q_init", sc);
  for (std::size_t i = 0; i < arms.size(); ++i) sc.arms[i].q_init = *q_init[i];
  const std::vector<std::optional<VecX>> q_star = read_joint_vectors(r, top, arms, "q_star", sc);
  for (std::size_t i = 0; i < arms.size(); ++i) sc.arms[i].q_star = q_star[i];
  for (std::size_t i = 0; i < arms.size(); ++i) {
    ArmTarget t = read_target(r, arms[i], i, sc.controller, sc.arms[i], sc.joint_convention);
    sc.arms[i].target = std::move(t.target);
    sc.arms[i].next_targets = std::move(t.next);
    sc.arms[i].s_init = std::move(t.s_init);
    sc.arms[i].z_init = std::move(t.z_init);
    sc.warnings.insert(sc.warnings.end(), t.warnings.begin(), t.warnings.end());
  }

  if (top["obstacles"].IsDefined()) {
    const YAML::Node n = top["obstacles"];
    if (!n.IsSequence() && !n.IsNull()) {
      r.fail("obstacles", n, std::string("expected a list of obstacles, got ") + node_kind(n));
    }
    if (n.IsSequence() && n.size() > kMaxObstacles) {
      r.fail("obstacles", n,
             std::to_string(n.size()) + " obstacles; a scenario has at most " +
                 std::to_string(kMaxObstacles));
    }
    for (std::size_t i = 0; n.IsSequence() && i < n.size(); ++i) {
      sc.obstacles.push_back(read_obstacle(r, n[i], index_path("obstacles", i), i));
    }
  }
  sc.controller.clearances = read_clearances(r, top, sc);
  check_controller_size(r, top, sc);
  return sc;
}

}  // namespace vpc::app::detail
