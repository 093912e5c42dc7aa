#include "scenario_types.hpp"

#include <vpc/constraints/collision.hpp>
#include <vpc/control/collision_setup.hpp>
#include <vpc/geometry/self_collision.hpp>

namespace vpc::app {

const char* to_string(JointConvention c) {
  return c == JointConvention::Pr2Paper ? "pr2_paper" : "urdf";
}

const char* to_string(CameraAxes axes) {
  return axes == CameraAxes::Optical    ? "optical"
         : axes == CameraAxes::XForward ? "x_forward"
                                        : "auto";
}

Index Scenario::total_dof() const {
  Index n = 0;
  for (const ScenarioArm& a : arms) n += a.model->dof();
  return n;
}

VecX Scenario::stacked_q_init() const {
  VecX q(total_dof());
  Index off = 0;
  for (const ScenarioArm& a : arms) {
    q.segment(off, a.q_init.size()) = a.q_init;
    off += a.q_init.size();
  }
  return q;
}

ControllerSize controller_size(const Scenario& sc) {
  const VpcOptions& c = sc.controller;
  const double np = c.horizon;
  std::vector<const ArmModel<double>*> models;
  std::vector<LinkGeometry<double>> links;
  std::vector<std::vector<DisabledPair>> self_disabled;
  double rows_per_step = 0.0, dof = 0.0, predictors = 0.0;
  const bool self = c.self_collision && c.collision_model != CollisionModel::PaperSegments;
  for (const ScenarioArm& a : sc.arms) {
    models.push_back(a.model.get());
    // The distance set of VpcProblem: the same capsules and self-collision pairs.
    links.push_back(detail::arm_link_geometry(*a.model, c));
    if (!self) {
      self_disabled.emplace_back();
    } else if (a.self_disabled) {
      self_disabled.push_back(*a.self_disabled);
    } else {
      self_disabled.push_back(disabled_self_pairs(*a.model, links.back(), c.self_d_min));
    }
    const double n = static_cast<double>(a.model->dof());
    const double f = static_cast<double>(a.target.s_star.size());
    if (c.joint_limits) rows_per_step += 2.0 * n;
    if (c.image_bounds) rows_per_step += 2.0 * f;
    dof += n;
    predictors += (f * np) * (n * np);
  }
  ControllerSize size;
  size.distances = DistanceSet(models, std::move(links), sc.obstacles,
                               detail::distance_set_options(c, self_disabled))
                       .size();
  const double rows = np * (rows_per_step + static_cast<double>(size.distances)) +
                      (c.terminal ? static_cast<double>(sc.arms.size()) : 0.0);
  const double vars = np * dof;
  size.rows = static_cast<Index>(rows);
  size.variables = static_cast<Index>(vars);
  size.bytes = 8.0 * (2.0 * rows * vars + 2.0 * vars * vars + predictors);
  return size;
}

}  // namespace vpc::app
