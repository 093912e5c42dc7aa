#include "ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <vpc/constraints/collision.hpp>
#include <vpc/geometry/self_collision.hpp>
#include <vpc/problem/collision_setup.hpp>

namespace vpc::app {

namespace {

double least(const std::vector<double>& v) {
  double m = std::numeric_limits<double>::infinity();
  for (const double x : v) m = std::min(m, x);
  return m;
}

void take_least(std::vector<double>& into, const std::vector<double>& from) {
  if (into.size() < from.size()) into.resize(from.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < from.size(); ++i) into[i] = std::min(into[i], from[i]);
}

// Every field of `into` the smaller of the two.
void take_least(TrueDistances& into, const TrueDistances& from) {
  into.arms = std::min(into.arms, from.arms);
  take_least(into.obstacle, from.obstacle);
  take_least(into.self, from.self);
  into.arms_slack = std::min(into.arms_slack, from.arms_slack);
  into.obstacle_slack = std::min(into.obstacle_slack, from.obstacle_slack);
  into.self_slack = std::min(into.self_slack, from.self_slack);
}

TrueDistances from_shapes(const ShapeClearances& c) {
  TrueDistances d;
  d.arms = c.arms;
  d.obstacle = c.obstacle;
  d.self = c.self;
  d.arms_slack = c.arms_slack;
  d.obstacle_slack = c.obstacle_slack;
  d.self_slack = c.self_slack;
  return d;
}

bool has_shapes(const std::vector<ArmModel<double>>& arms) {
  for (const ArmModel<double>& a : arms) {
    for (const LinkCollision& l : a.chain().links) {
      if (!l.shapes.empty()) return true;
    }
  }
  return false;
}

}  // namespace

double TrueDistances::min_obstacle() const { return least(obstacle); }
double TrueDistances::min_self() const { return least(self); }

TrueDistances smallest_distances(const DistanceSet& set,
                                 const std::vector<const ArmData<double>*>& data,
                                 double t) {
  VecX d(set.size());
  VecX d_min(set.size());
  MatX J(set.size(), set.total_dof());
  set.compute(data, t, d, &d_min, J);
  TrueDistances out;
  out.obstacle.assign(static_cast<std::size_t>(set.arms()),
                      std::numeric_limits<double>::infinity());
  out.self = out.obstacle;
  for (Index i = 0; i < set.size(); ++i) {
    const DistancePair& p = set.pair(i);
    const double slack = d(i) - d_min(i);
    if (p.kind == DistancePairKind::ArmArm) {
      out.arms = std::min(out.arms, d(i));
      out.arms_slack = std::min(out.arms_slack, slack);
    } else if (p.kind == DistancePairKind::ArmObstacle) {
      double& o = out.obstacle[static_cast<std::size_t>(p.arm_a)];
      o = std::min(o, d(i));
      out.obstacle_slack = std::min(out.obstacle_slack, slack);
    } else {
      double& s = out.self[static_cast<std::size_t>(p.arm_a)];
      s = std::min(s, d(i));
      out.self_slack = std::min(out.self_slack, slack);
    }
  }
  return out;
}

double joint_margin(const ArmModel<double>& model, const VecX& q) {
  double m = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < model.dof(); ++i) {
    if (model.is_continuous(i)) continue;
    m = std::min({m, q(i) - model.lower_limits()(i), model.upper_limits()(i) - q(i)});
  }
  return m;
}

double TrueState::min_joint_margin() const {
  double m = std::numeric_limits<double>::infinity();
  for (const double j : joint_margin) m = std::min(m, j);
  return m;
}

std::string describe(const Violation& v) {
  std::string what;
  switch (v.kind) {
    case ViolationKind::ArmDistance:
      what = "inter-arm distance " + std::to_string(v.value) + " m < d_min";
      break;
    case ViolationKind::ObstacleDistance:
      what = "obstacle distance " + std::to_string(v.value) + " m < d_min";
      break;
    case ViolationKind::SelfDistance:
      what = "distance between two links of an arm " + std::to_string(v.value) + " m < self_d_min";
      break;
    case ViolationKind::JointLimit:
      what = "joint beyond its limit by " + std::to_string(v.value) + " rad";
      break;
    case ViolationKind::VelocityBound:
      what = "applied |dq| = " + std::to_string(v.value) + " rad/s > velocity_bound_first";
      break;
  }
  return what + " at t = " + std::to_string(v.t) + " s";
}

Violations& Violations::operator+=(const Violations& o) {
  if (!first && o.first) first = o.first;
  d_min_arms += o.d_min_arms;
  d_min_obstacle += o.d_min_obstacle;
  d_min_self += o.d_min_self;
  joint_limits += o.joint_limits;
  velocity_bound += o.velocity_bound;
  velocity_bound_arms += o.velocity_bound_arms;
  return *this;
}

GroundTruth::GroundTruth(const std::vector<ArmModel<double>>& arms,
                         std::vector<Obstacle> obstacles,
                         const VpcOptions& o,
                         const std::vector<std::optional<std::vector<DisabledPair>>>& self_disabled)
    : options_(o) {
  std::vector<LinkGeometry<double>> links;
  std::vector<std::vector<DisabledPair>> disabled;
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const ArmModel<double>& m = arms[a];
    models_.push_back(&m);
    links.push_back(vpc::detail::arm_link_geometry(m, o));
    const bool self = o.self_collision && o.collision_model != CollisionModel::PaperSegments;
    if (!self) {
      disabled.emplace_back();
    } else if (a < self_disabled.size() && self_disabled[a]) {
      disabled.push_back(*self_disabled[a]);
    } else {
      disabled.push_back(disabled_self_pairs(m, links.back(), o.self_d_min));
    }
    velocity_bound_.push_back(m.velocity_limits().cwiseMin(o.velocity_bound_first));
  }
  set_ = std::make_unique<DistanceSet>(models_, links, obstacles,
                                       vpc::detail::distance_set_options(o, disabled));
  if (has_shapes(arms)) {
    ShapeTruthOptions so;
    so.inter_arm = o.arm_distances;
    so.obstacles = o.obstacle_distances;
    so.self_collision = o.self_collision;
    so.d_min = o.d_min;
    so.self_d_min = o.self_d_min;
    so.paper_radius = o.link_radius;
    so.rules = o.clearances;
    so.self_disabled = disabled;
    shapes_ = std::make_unique<ShapeTruth>(models_, std::move(obstacles), so);
  }
  counts_shapes_ = o.collision_model != CollisionModel::PaperSegments;
}

GroundTruth::~GroundTruth() = default;

TrueState GroundTruth::measure(const Simulator& sim) const {
  std::vector<const ArmData<double>*> data;
  TrueState s;
  s.t = sim.time();
  for (Index a = 0; a < sim.arms(); ++a) {
    data.push_back(&sim.data(a));
    s.joint_margin.push_back(joint_margin(sim.model(a), sim.q(a)));
  }
  s.model = smallest_distances(*set_, data, sim.time());
  if (shapes_) s.shapes = from_shapes(shapes_->measure(data, sim.time()));
  s.d = on_shapes() ? s.shapes : s.model;
  return s;
}

Violations GroundTruth::check_state(const TrueState& s) const {
  Violations v;
  const auto note = [&](ViolationKind kind, double value) {
    if (!v.first) v.first = Violation{kind, value, s.t};
  };
  if (options_.arm_distances && s.d.arms_slack < -kDistanceTolerance) {
    ++v.d_min_arms;
    note(ViolationKind::ArmDistance, s.d.arms);
  }
  if (options_.obstacle_distances && s.d.obstacle_slack < -kDistanceTolerance) {
    ++v.d_min_obstacle;
    note(ViolationKind::ObstacleDistance, s.d.min_obstacle());
  }
  if (s.d.self_slack < -kDistanceTolerance) {
    ++v.d_min_self;
    note(ViolationKind::SelfDistance, s.d.min_self());
  }
  if (options_.joint_limits && s.min_joint_margin() < -kJointTolerance) {
    ++v.joint_limits;
    note(ViolationKind::JointLimit, -s.min_joint_margin());
  }
  return v;
}

CommandCheck GroundTruth::check_command(const std::vector<VecX>& dq, double t) const {
  CommandCheck c;
  double excess = -std::numeric_limits<double>::infinity();  // the worst |dq_i| - bound_i
  for (std::size_t a = 0; a < dq.size(); ++a) {
    const VecX& d = dq[a];
    const bool finite = d.allFinite();
    const double m = !finite        ? std::numeric_limits<double>::infinity()
                     : d.size() > 0 ? d.cwiseAbs().maxCoeff()
                                    : 0.0;
    c.max_abs_dq = std::max(c.max_abs_dq, m);
    const bool sized = a < velocity_bound_.size() && velocity_bound_[a].size() == d.size();
    const double over = !finite        ? std::numeric_limits<double>::infinity()
                        : !sized       ? m - options_.velocity_bound_first
                        : d.size() > 0 ? (d.cwiseAbs() - velocity_bound_[a]).maxCoeff()
                                       : -1.0;
    excess = std::max(excess, over);
    if (over > kVelocityTolerance) ++c.violations.velocity_bound_arms;
  }
  if (excess > kVelocityTolerance) {
    ++c.violations.velocity_bound;
    c.violations.first = Violation{ViolationKind::VelocityBound, c.max_abs_dq, t};
  }
  return c;
}

void GroundTruthRecord::add(const TrueState& s, const Violations& v) {
  violations += v;
  min_d_arms = std::min(min_d_arms, s.d.arms);
  min_d_obstacle = std::min(min_d_obstacle, s.d.min_obstacle());
  min_d_self = std::min(min_d_self, s.d.min_self());
  take_least(shapes, s.shapes);
  take_least(model, s.model);
  min_joint_margin = std::min(min_joint_margin, s.min_joint_margin());
}

void GroundTruthRecord::add(const CommandCheck& c) {
  violations += c.violations;
  max_abs_dq = std::max(max_abs_dq, c.max_abs_dq);
}

GroundTruthRecord& GroundTruthRecord::operator+=(const GroundTruthRecord& o) {
  violations += o.violations;
  min_d_arms = std::min(min_d_arms, o.min_d_arms);
  min_d_obstacle = std::min(min_d_obstacle, o.min_d_obstacle);
  min_d_self = std::min(min_d_self, o.min_d_self);
  take_least(shapes, o.shapes);
  take_least(model, o.model);
  min_joint_margin = std::min(min_joint_margin, o.min_joint_margin);
  max_abs_dq = std::max(max_abs_dq, o.max_abs_dq);
  return *this;
}

}  // namespace vpc::app
