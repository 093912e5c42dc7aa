#include "scenario_json.hpp"

#include <vpc/kinematics/pr2_convention.hpp>

#include "json_writer.hpp"
#include "options.hpp"

namespace vpc::app {

namespace {

using Layout = JsonWriter::Layout;

/// A side of a clearance: the arm's name and the link, null for any.
void write_side(JsonWriter& w, const Scenario& sc, const LinkMatch& m) {
  w.key("arm");
  if (m.arm < 0) {
    w.null();
  } else {
    w.value(sc.arms[static_cast<std::size_t>(m.arm)].name);
  }
  w.key("link");
  if (m.link.empty()) {
    w.null();
  } else {
    w.value(m.link);
  }
}

/// `clearances`, each with its arms by name.
void write_clearances(JsonWriter& w, const Scenario& sc) {
  w.key("clearances");
  w.begin_array();
  for (const PairRule& rule : sc.controller.clearances) {
    w.begin_object(Layout::Inline);
    write_side(w, sc, rule.a);
    if (rule.obstacle.empty()) {
      w.key("with");
      w.begin_object(Layout::Inline);
      write_side(w, sc, rule.b);
      w.end_object();
    } else {
      w.member("obstacle", rule.obstacle);
    }
    if (rule.d_min) {
      w.member("d_min", *rule.d_min);
    } else {
      w.member("exclude", true);
    }
    w.end_object();
  }
  w.end_array();
}

}  // namespace

std::string to_json(const Scenario& sc) {
  JsonWriter w;
  w.begin_object();
  w.member("name", sc.name);
  w.member("description", sc.description);
  w.member("source_file", sc.source_file);
  w.member("model_file", sc.model_file);
  w.key("packages");
  w.begin_object(Layout::Inline);
  for (const auto& [name, folder] : sc.packages) w.member(name, folder);
  w.end_object();
  w.member("joint_convention", to_string(sc.joint_convention));
  w.member("model_comparison", sc.model_comparison);
  w.member("total_dof", static_cast<long long>(sc.total_dof()));

  w.key("arms");
  w.begin_array();
  for (const ScenarioArm& a : sc.arms) {
    const ArmModel<double>& m = *a.model;
    w.begin_object();
    w.member("name", a.name);
    w.member("model_file", a.model_file);
    w.member("robot", a.robot);
    w.member("base_link", a.base_link);
    w.member("camera_link", a.camera_link);
    w.member("camera_axes", to_string(a.camera_axes));
    w.key("base_pose");
    w.begin_object(Layout::Inline);
    w.key("xyz");
    w.numbers(a.base_xyz);
    w.key("rpy");
    w.numbers(a.base_rpy);
    w.end_object();
    w.key("srdf");
    if (a.srdf.empty()) {
      w.null();
    } else {
      w.value(a.srdf);
    }
    w.key("self_disabled");  // the SRDF's pairs of this arm; null: computed by the controller
    if (a.self_disabled) {
      w.begin_array();
      for (const DisabledPair& d : *a.self_disabled) {
        w.begin_object(Layout::Inline);
        w.member("link1", d.link1);
        w.member("link2", d.link2);
        w.member("reason", d.reason);
        w.end_object();
      }
      w.end_array();
    } else {
      w.null();
    }
    w.member("dof", static_cast<long long>(m.dof()));
    w.key("joint_names");
    std::vector<std::string> names;
    for (Index i = 0; i < m.dof(); ++i) names.push_back(m.joint_name(i));
    w.strings(names);
    w.key("lower_limits");
    w.numbers(m.lower_limits());
    w.key("upper_limits");
    w.numbers(m.upper_limits());
    w.key("velocity_limits");
    w.numbers(m.velocity_limits());
    w.key("q_init");
    w.numbers(a.q_init);
    w.key("q_star");
    if (a.q_star) {
      w.numbers(*a.q_star);
    } else {
      w.null();
    }
    if (sc.joint_convention == JointConvention::Pr2Paper) {
      w.key("q_init_paper");
      w.numbers(urdf_to_paper(a.q_init));
      w.key("q_star_paper");
      if (a.q_star) {
        w.numbers(urdf_to_paper(*a.q_star));
      } else {
        w.null();
      }
    }
    const auto write_target = [&w](const ScenarioTarget& t) {
      w.begin_object();
      w.member("kind", t.kind == TargetKind::Square ? "square" : "points");
      if (t.kind == TargetKind::Square) {
        w.member("side", t.side);
        w.member("depth", t.depth);
      }
      w.key("points");
      w.begin_array();
      for (const Vec3& p : t.points) w.numbers(p);
      w.end_array();
      w.key("s_star");
      w.numbers(t.s_star);
      w.key("z_star");
      w.numbers(t.z_star);
      w.end_object();
    };
    w.key("target");
    write_target(a.target);
    w.key("next_targets");
    w.begin_array();
    for (const ScenarioTarget& t : a.next_targets) write_target(t);
    w.end_array();
    w.key("s_init");
    w.numbers(a.s_init);
    w.key("z_init");
    w.numbers(a.z_init);
    w.end_object();
  }
  w.end_array();

  w.key("obstacles");
  w.begin_array();
  for (const Obstacle& o : sc.obstacles) {
    w.begin_object();
    w.member("name", o.name);
    w.member("shape", to_string(o.shape));
    w.key("center");
    w.numbers(o.base_T_obstacle.translation());
    w.key("rotation");
    w.begin_array();
    for (Index r = 0; r < 3; ++r) w.numbers(o.base_T_obstacle.linear().row(r));
    w.end_array();
    w.member("radius", o.radius);
    w.key("half_extents");
    w.numbers(o.half_extents);
    w.member("length", o.length);
    w.end_object();
  }
  w.end_array();

  write_clearances(w, sc);
  w.member("preset", sc.preset);
  write_controller(w, "controller", sc);
  write_solver(w, "solver", sc.solver);
  write_simulation(w, "simulation", sc.simulation);

  w.key("overrides");
  w.strings(sc.overrides);
  w.key("warnings");
  w.strings(sc.warnings);
  w.end_object();
  return w.str();
}

}  // namespace vpc::app
