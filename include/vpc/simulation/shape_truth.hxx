/// @file
/// @brief The definitions of <vpc/simulation/shape_truth.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/simulation/shape_truth.hpp>

namespace vpc {

VPC_INLINE double ShapeClearances::least(const std::vector<double>& v) {
  double m = std::numeric_limits<double>::infinity();
  for (const double x : v) m = std::min(m, x);
  return m;
}

VPC_INLINE ShapeTruth::ShapeTruth(std::vector<const ArmModel<double>*> models,
                                  std::vector<Obstacle> obstacles,
                                  ShapeTruthOptions options)
    : models_(std::move(models)), options_(std::move(options)) {
  const char* where = "ShapeTruth";
  VPC_CHECK(options_.self_disabled.empty() || options_.self_disabled.size() == models_.size(),
            where,
            "options.self_disabled has " + std::to_string(options_.self_disabled.size()) +
                " lists; expected none or one per arm (" + std::to_string(models_.size()) + ")");
  for (std::size_t a = 0; a < models_.size(); ++a) {
    VPC_CHECK(models_[a] != nullptr, where, "model of arm " + std::to_string(a + 1) + " is null");
    links_.push_back(arm_links(*models_[a]));
  }
  for (const Obstacle& o : obstacles) {
    obstacle_shapes_.push_back(FclLinkShapes::from_obstacle(o, options_.fcl));
  }
  obstacles_ = std::move(obstacles);
  build_groups();
}

VPC_INLINE Index ShapeTruth::pairs() const {
  Index n = 0;
  for (const Group& g : groups_) n += static_cast<Index>(g.pairs.size());
  return n;
}

VPC_INLINE ShapeClearances ShapeTruth::measure(const std::vector<const ArmData<double>*>& data,
                                               double t) const {
  const char* where = "ShapeTruth::measure";
  VPC_CHECK_SIZE(where, "arm data (one per arm)", static_cast<long>(models_.size()),
                 static_cast<long>(data.size()));
  for (std::size_t a = 0; a < data.size(); ++a) {
    VPC_CHECK(data[a] != nullptr, where, "data of arm " + std::to_string(a + 1) + " is null");
  }
  std::vector<Pose> obstacle_poses;
  for (const Obstacle& o : obstacles_) obstacle_poses.push_back(o.pose_at(t));
  ShapeClearances out;
  out.obstacle.assign(models_.size(), std::numeric_limits<double>::infinity());
  out.self.assign(models_.size(), std::numeric_limits<double>::infinity());
  std::vector<FclLinkPair> posed;
  for (const Group& g : groups_) {
    posed.clear();
    for (const Pair& p : g.pairs) posed.push_back(pose(p, data, obstacle_poses));
    const FclMinimumDistance m = fcl_minimum_distance(posed, options_.fcl);
    if (m.pair < 0) continue;
    const double d = m.closest.distance;
    const double slack = d - g.d_min;
    double* kind_slack = g.kind == Kind::Arms       ? &out.arms_slack
                         : g.kind == Kind::Obstacle ? &out.obstacle_slack
                                                    : &out.self_slack;
    *kind_slack = std::min(*kind_slack, slack);
    if (slack < out.slack) {
      out.slack = slack;
      out.slack_pair = label(g.pairs[static_cast<std::size_t>(m.pair)]);
    }
    least_per_arm(g, d, out);
  }
  return out;
}

VPC_INLINE std::vector<ShapeTruth::Link> ShapeTruth::arm_links(
    const ArmModel<double>& model) const {
  std::vector<Link> out;
  std::vector<char> shaped(static_cast<std::size_t>(model.dof() + 1), 0);
  for (const LinkCollision& l : model.chain().links) {
    if (l.shapes.empty()) continue;
    out.push_back({l.link, FclLinkShapes::from_collision(l, options_.fcl)});
    shaped[static_cast<std::size_t>(l.body + 1)] = 1;
  }
  // A shapeless body: its rigid paper segments, each a capsule in its body frame at q = 0
  // (every joint between its ends shares their origin, so the segment is fixed in `body`).
  const LinkGeometry<double> paper(model, options_.paper_radius);
  ArmData<double> zero(model);
  forward_kinematics(model, VecX::Zero(model.dof()), zero);
  for (Index i = 0; i < paper.size(); ++i) {
    const LinkSegment& s = paper.link(i);
    if (s.body < 0 || shaped[static_cast<std::size_t>(s.body + 1)] || !s.rigid) continue;
    const Pose body_T_world = zero.base_T_joint[static_cast<std::size_t>(s.body)].inverse();
    const Vec3 p = body_T_world * paper.start(zero, i), q = body_T_world * paper.end(zero, i);
    // The capsule as the union of a cylinder and two balls, in the body frame.
    const double r = std::max(s.radius, 1e-9);
    LinkCollision capsule;
    capsule.link = s.link;
    capsule.body = s.body;
    CollisionShape ball;
    ball.kind = ShapeKind::Sphere;
    ball.radius = r;
    for (const Vec3& end : {p, q}) {
      ball.link_T_shape = Pose(Eigen::Translation3d(end));
      capsule.shapes.push_back(ball);
    }
    const Vec3 axis = q - p;
    if (axis.norm() > 0.0) {
      CollisionShape tube;
      tube.kind = ShapeKind::Cylinder;
      tube.radius = r;
      tube.length = axis.norm();
      tube.link_T_shape = Pose(Eigen::Translation3d(0.5 * (p + q)));
      tube.link_T_shape.linear() =
          Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis.normalized()).toRotationMatrix();
      capsule.shapes.push_back(tube);
    }
    out.push_back({s.link, FclLinkShapes::from_collision(capsule, options_.fcl)});
  }
  return out;
}

VPC_INLINE bool ShapeTruth::self_disabled(std::size_t arm,
                                          const std::string& l1,
                                          const std::string& l2) const {
  if (options_.self_disabled.empty()) return false;
  for (const DisabledPair& dp : options_.self_disabled[arm]) {
    if ((dp.link1 == l1 && dp.link2 == l2) || (dp.link1 == l2 && dp.link2 == l1)) return true;
  }
  return false;
}

VPC_INLINE void ShapeTruth::add(Kind kind, Index arm, double d_min, const Pair& p) {
  for (Group& g : groups_) {
    if (g.kind == kind && g.arm == arm && g.d_min == d_min) {
      g.pairs.push_back(p);
      return;
    }
  }
  groups_.push_back({kind, d_min, arm, {p}});
}

VPC_INLINE void ShapeTruth::build_groups() {
  const Index n = arms();
  const auto link = [&](Index a, Index i) -> const Link& {
    return links_[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)];
  };
  const auto count = [&](Index a) {
    return static_cast<Index>(links_[static_cast<std::size_t>(a)].size());
  };
  for (Index a = 0; options_.inter_arm && a < n; ++a) {
    for (Index b = a + 1; b < n; ++b) {
      const bool shared =
          shared_base(*models_[static_cast<std::size_t>(a)], *models_[static_cast<std::size_t>(b)]);
      for (Index i = 0; i < count(a); ++i) {
        for (Index j = 0; j < count(b); ++j) {
          const bool base_a = link(a, i).shapes.body() < 0, base_b = link(b, j).shapes.body() < 0;
          if ((base_a && base_b) || (shared && (base_a || base_b))) continue;
          const std::optional<double> c = detail::rule_clearance(
              options_.rules, a, link(a, i).name, b, link(b, j).name, nullptr, options_.d_min);
          if (c) add(Kind::Arms, -1, *c, {a, i, b, j});
        }
      }
    }
  }
  for (Index a = 0; options_.obstacles && a < n; ++a) {
    for (Index i = 0; i < count(a); ++i) {
      for (std::size_t o = 0; o < obstacles_.size(); ++o) {
        if (link(a, i).shapes.body() < 0 && !obstacles_[o].motion) continue;
        const std::optional<double> c = detail::rule_clearance(
            options_.rules, a, link(a, i).name, -1, "", &obstacles_[o].name, options_.d_min);
        if (c) add(Kind::Obstacle, a, *c, {a, i, -1, static_cast<Index>(o)});
      }
    }
  }
  for (Index a = 0; options_.self_collision && a < n; ++a) {
    for (Index i = 0; i < count(a); ++i) {
      for (Index j = i + 1; j < count(a); ++j) {
        if (link(a, i).shapes.body() == link(a, j).shapes.body()) continue;
        if (self_disabled(static_cast<std::size_t>(a), link(a, i).name, link(a, j).name)) {
          continue;
        }
        const std::optional<double> c = detail::rule_clearance(
            options_.rules, a, link(a, i).name, a, link(a, j).name, nullptr, options_.self_d_min);
        if (c) add(Kind::Self, a, *c, {a, i, a, j});
      }
    }
  }
}

VPC_INLINE FclLinkPair ShapeTruth::pose(const Pair& p,
                                        const std::vector<const ArmData<double>*>& data,
                                        const std::vector<Pose>& obstacle_poses) const {
  const Link& la = links_[static_cast<std::size_t>(p.arm_a)][static_cast<std::size_t>(p.link_a)];
  FclLinkPair out;
  out.a = &la.shapes;
  out.world_T_a =
      LinkGeometry<double>::frame(*data[static_cast<std::size_t>(p.arm_a)], la.shapes.body());
  if (p.arm_b < 0) {
    out.b = &obstacle_shapes_[static_cast<std::size_t>(p.link_b)];
    out.world_T_b = obstacle_poses[static_cast<std::size_t>(p.link_b)];
  } else {
    const Link& lb = links_[static_cast<std::size_t>(p.arm_b)][static_cast<std::size_t>(p.link_b)];
    out.b = &lb.shapes;
    out.world_T_b =
        LinkGeometry<double>::frame(*data[static_cast<std::size_t>(p.arm_b)], lb.shapes.body());
  }
  return out;
}

VPC_INLINE std::string ShapeTruth::label(const Pair& p) const {
  const auto name = [&](Index a, Index i) {
    return "arm " + std::to_string(a + 1) + " " +
           links_[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)].name;
  };
  return name(p.arm_a, p.link_a) + " | " +
         (p.arm_b < 0 ? "obstacle " + obstacles_[static_cast<std::size_t>(p.link_b)].name
                      : name(p.arm_b, p.link_b));
}

VPC_INLINE void ShapeTruth::least_per_arm(const Group& g, double d, ShapeClearances& out) {
  if (g.kind == Kind::Arms) {
    out.arms = std::min(out.arms, d);
  } else if (g.kind == Kind::Obstacle) {
    double& o = out.obstacle[static_cast<std::size_t>(g.arm)];
    o = std::min(o, d);
  } else {
    double& s = out.self[static_cast<std::size_t>(g.arm)];
    s = std::min(s, d);
  }
}

}  // namespace vpc
