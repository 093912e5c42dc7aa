#include "scenario_types.hpp"

#include <vpc/constraints/collision.hpp>
#include <vpc/geometry/link_geometry.hpp>
#include <vpc/problem/collision_setup.hpp>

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

namespace {

// The link geometry of `model`'s distance rows under `c`, for counting them: the bodies and link
// names of arm_link_geometry(), a point per link with collision shapes instead of its fitted
// capsules (rows are per pair of bodies and rules match link names; fitting takes seconds under
// a sanitizer).
LinkGeometry<double> row_geometry(const ArmModel<double>& model, const VpcOptions& c) {
  if (c.collision_model == CollisionModel::PaperSegments) {
    return LinkGeometry<double>(model, c.link_radius);
  }
  LinkGeometry<double> out = LinkGeometry<double>::empty(model);
  std::vector<char> shaped(static_cast<std::size_t>(model.dof() + 1), 0);  // per body, base first
  for (const LinkCollision& link : model.chain().links) {
    if (link.shapes.empty()) continue;
    out.add_capsule(link.link, link.body, Vec3::Zero(), Vec3::Zero(), 0.0);
    shaped[static_cast<std::size_t>(link.body + 1)] = 1;
  }
  for (Index body = 0; body < model.dof(); ++body) {
    if (!shaped[static_cast<std::size_t>(body + 1)]) {
      out.add_paper_segments(model, body, c.link_radius);
    }
  }
  return out;
}

}  // namespace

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
    // The distance set of VpcProblem: its rows, per pair of bodies, without fitting capsules.
    links.push_back(row_geometry(*a.model, c));
    if (!self) {
      self_disabled.emplace_back();
    } else {
      // The SRDF's pairs, or none: the pairs the controller computes from the model (2000
      // sampled configurations, seconds under a sanitizer) are counted, an upper bound.
      self_disabled.push_back(a.self_disabled ? *a.self_disabled : std::vector<DisabledPair>{});
    }
    const double n = static_cast<double>(a.model->dof());
    const double f = static_cast<double>(a.target.s_star.size());
    if (c.joint_limits) rows_per_step += 2.0 * n;
    if (c.image_bounds) rows_per_step += 2.0 * f;
    dof += n;
    predictors += (f * np) * (n * np);
  }
  ControllerSize size;
  DistanceSetOptions set = vpc::detail::distance_set_options(c, self_disabled);
  set.exact_shapes = false;  // the same rows, measured otherwise
  size.distances = DistanceSet(models, std::move(links), sc.obstacles, set).size();
  const double rows = np * (rows_per_step + static_cast<double>(size.distances)) +
                      (c.terminal ? static_cast<double>(sc.arms.size()) : 0.0);
  const double vars = np * dof;
  size.rows = static_cast<Index>(rows);
  size.variables = static_cast<Index>(vars);
  size.bytes = 8.0 * (2.0 * rows * vars + 2.0 * vars * vars + predictors);
  return size;
}

}  // namespace vpc::app
