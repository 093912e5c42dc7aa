#include "ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <vpc/constraints/collision.hpp>

namespace vpc::app {

double TrueDistances::min_obstacle() const {
  double m = std::numeric_limits<double>::infinity();
  for (const double d : obstacle) m = std::min(m, d);
  return m;
}

TrueDistances smallest_distances(const DistanceSet& set,
                                 const std::vector<const ArmData<double>*>& data,
                                 double t) {
  VecX d(set.size());
  MatX J(set.size(), set.total_dof());
  set.compute(data, t, d, J);
  TrueDistances out;
  out.obstacle.assign(static_cast<std::size_t>(set.arms()),
                      std::numeric_limits<double>::infinity());
  for (Index i = 0; i < set.size(); ++i) {
    const DistancePair& p = set.pair(i);
    if (p.kind == DistancePairKind::ArmArm) {
      out.arms = std::min(out.arms, d(i));
    } else {
      double& o = out.obstacle[static_cast<std::size_t>(p.arm_a)];
      o = std::min(o, d(i));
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
  joint_limits += o.joint_limits;
  velocity_bound += o.velocity_bound;
  velocity_bound_arms += o.velocity_bound_arms;
  return *this;
}

GroundTruth::GroundTruth(const std::vector<ArmModel<double>>& arms,
                         std::vector<Obstacle> obstacles,
                         const VpcOptions& o)
    : options_(o) {
  DistanceSetOptions dopt;
  dopt.inter_arm = o.arm_distances;
  dopt.obstacles = o.obstacle_distances;
  dopt.link_radius = o.link_radius;
  std::vector<const ArmModel<double>*> models;
  for (const auto& a : arms) models.push_back(&a);
  set_ = std::make_unique<DistanceSet>(models, std::move(obstacles), dopt);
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
  s.d = smallest_distances(*set_, data, sim.time());
  return s;
}

Violations GroundTruth::check_state(const TrueState& s) const {
  Violations v;
  const auto note = [&](ViolationKind kind, double value) {
    if (!v.first) v.first = Violation{kind, value, s.t};
  };
  const double d_lim = options_.d_min - kDistanceTolerance;
  if (options_.arm_distances && s.d.arms < d_lim) {
    ++v.d_min_arms;
    note(ViolationKind::ArmDistance, s.d.arms);
  }
  if (options_.obstacle_distances && s.d.min_obstacle() < d_lim) {
    ++v.d_min_obstacle;
    note(ViolationKind::ObstacleDistance, s.d.min_obstacle());
  }
  if (options_.joint_limits && s.min_joint_margin() < -kJointTolerance) {
    ++v.joint_limits;
    note(ViolationKind::JointLimit, -s.min_joint_margin());
  }
  return v;
}

CommandCheck GroundTruth::check_command(const std::vector<VecX>& dq, double t) const {
  CommandCheck c;
  const double bound = options_.velocity_bound_first + kVelocityTolerance;
  for (const VecX& d : dq) {
    const double m = !d.allFinite() ? std::numeric_limits<double>::infinity()
                     : d.size() > 0 ? d.cwiseAbs().maxCoeff()
                                    : 0.0;
    c.max_abs_dq = std::max(c.max_abs_dq, m);
    if (m > bound) ++c.violations.velocity_bound_arms;
  }
  if (c.max_abs_dq > bound) {
    ++c.violations.velocity_bound;
    c.violations.first = Violation{ViolationKind::VelocityBound, c.max_abs_dq, t};
  }
  return c;
}

void GroundTruthRecord::add(const TrueState& s, const Violations& v) {
  violations += v;
  min_d_arms = std::min(min_d_arms, s.d.arms);
  min_d_obstacle = std::min(min_d_obstacle, s.d.min_obstacle());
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
  min_joint_margin = std::min(min_joint_margin, o.min_joint_margin);
  max_abs_dq = std::max(max_abs_dq, o.max_abs_dq);
  return *this;
}

}  // namespace vpc::app
