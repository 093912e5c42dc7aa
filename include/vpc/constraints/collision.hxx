/// @file
/// @brief The definitions of <vpc/constraints/collision.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/constraints/collision.hpp>

namespace vpc {

VPC_INLINE DistanceSet::DistanceSet(std::vector<const ArmModel<double>*> models,
                                    std::vector<LinkGeometry<double>> links,
                                    std::vector<Obstacle> obstacles,
                                    const DistanceSetOptions& options)
    : models_(std::move(models)), links_(std::move(links)), options_(options) {
  const char* where = "DistanceSet";
  VPC_CHECK_SIZE(where, "link geometries (one per arm)", static_cast<long>(models_.size()),
                 static_cast<long>(links_.size()));
  Index offset = 0;
  for (std::size_t a = 0; a < models_.size(); ++a) {
    VPC_CHECK(models_[a] != nullptr, where, "model of arm " + std::to_string(a + 1) + " is null");
    VPC_CHECK_SIZE(where, ("joints of the link geometry of arm " + std::to_string(a + 1)).c_str(),
                   models_[a]->dof(), links_[a].dof());
    offsets_.push_back(offset);
    offset += models_[a]->dof();
    groups_.push_back(make_groups(links_[a]));
  }
  total_dof_ = offset;
  for (Obstacle& o : obstacles) obstacles_.emplace_back(std::move(o), options_.fcl);
  validate_options();
  build_pairs();
  if (options_.exact_shapes) build_exact();
}

VPC_INLINE void DistanceSet::compute(const std::vector<const ArmData<double>*>& data,
                                     double t,
                                     Eigen::Ref<VecX> d,
                                     VecX* d_min,
                                     Eigen::Ref<MatX> J_d_q) const {
  check_compute(data, t, d, J_d_q);
  if (d_min != nullptr) VPC_CHECK_SIZE("DistanceSet::compute", "d_min", size(), d_min->size());
  J_d_q.setZero();
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const Member m = active_member(p, data, t);
    const Index row = static_cast<Index>(p);
    d(row) = m.distance;
    if (d_min != nullptr) (*d_min)(row) = m.d_min;
    if (exact_ && m.distance - m.d_min < options_.exact_screen &&
        exact_row(p, data, t, row, d, d_min, J_d_q)) {
      continue;
    }
    if (!m.normal_defined) continue;
    const std::size_t a = static_cast<std::size_t>(m.arm_a);
    add_link_point_gradient(*models_[a], *data[a], capsule(a, m.capsule_a), m.s, m.x_a, m.normal,
                            1.0, J_d_q.row(row).segment(offsets_[a], models_[a]->dof()));
    if (m.obstacle >= 0) continue;
    const std::size_t b = static_cast<std::size_t>(m.arm_b);
    add_link_point_gradient(*models_[b], *data[b], capsule(b, m.capsule_b), m.t, m.x_b, m.normal,
                            -1.0, J_d_q.row(row).segment(offsets_[b], models_[b]->dof()));
  }
}

VPC_INLINE bool DistanceSet::exact_row(std::size_t p,
                                       const std::vector<const ArmData<double>*>& data,
                                       double t,
                                       Index row,
                                       Eigen::Ref<VecX>& d,
                                       VecX* d_min,
                                       Eigen::Ref<MatX>& J_d_q) const {
  ExactMember e;
  if (!exact_->evaluate(p, data, t, &e)) return false;
  const DistancePair& pr = pairs_[p];
  d(row) = e.distance;
  if (d_min != nullptr) (*d_min)(row) = e.d_min;
  const std::size_t a = static_cast<std::size_t>(pr.arm_a);
  add_body_point_gradient(*models_[a], *data[a], e.body_a, e.point_a, e.normal, 1.0,
                          J_d_q.row(row).segment(offsets_[a], models_[a]->dof()));
  if (pr.obstacle >= 0) return true;
  const std::size_t b = static_cast<std::size_t>(pr.arm_b);
  add_body_point_gradient(*models_[b], *data[b], e.body_b, e.point_b, e.normal, -1.0,
                          J_d_q.row(row).segment(offsets_[b], models_[b]->dof()));
  return true;
}

VPC_INLINE void DistanceSet::build_exact() {
  const auto body = [&](Index arm, Index group) {
    const LinkGroup& g = groups_[static_cast<std::size_t>(arm)][static_cast<std::size_t>(group)];
    return capsule(static_cast<std::size_t>(arm), g.members.front()).start_joint < 0 ? g.body
                                                                                     : Index{-2};
  };
  std::vector<ExactRowSpec> specs;
  for (const DistancePair& p : pairs_) {
    ExactRowSpec s;
    s.self = p.kind == DistancePairKind::SelfCollision;
    s.arm_a = p.arm_a;
    s.body_a = body(p.arm_a, p.link_a);
    s.arm_b = p.arm_b;
    s.body_b = p.arm_b >= 0 ? body(p.arm_b, p.link_b) : -1;
    s.obstacle = p.obstacle;
    specs.push_back(s);
  }
  std::vector<Obstacle> obstacles;
  for (const FclObstacle& o : obstacles_) obstacles.push_back(o.obstacle());
  exact_ = std::make_shared<const ExactRows>(
      models_, obstacles, specs,
      ExactRowsOptions{options_.d_min, options_.self_d_min, options_.rules, options_.self_disabled,
                       FclShapesOptions{}});
}

VPC_INLINE void DistanceSet::check_compute(const std::vector<const ArmData<double>*>& data,
                                           double t,
                                           const Eigen::Ref<VecX>& d,
                                           const Eigen::Ref<MatX>& J_d_q) const {
  const char* where = "DistanceSet::compute";
  VPC_CHECK(std::isfinite(t), where, "t = " + detail::to_text(t) + "; expected a finite time in s");
  VPC_CHECK_SIZE(where, "arm data (one per arm)", static_cast<long>(models_.size()),
                 static_cast<long>(data.size()));
  VPC_CHECK_SIZE(where, "distance vector d", size(), d.size());
  VPC_CHECK_SIZE(where, "rows of J_d_q", size(), J_d_q.rows());
  VPC_CHECK_SIZE(where, "columns of J_d_q", total_dof_, J_d_q.cols());
  for (std::size_t a = 0; a < data.size(); ++a) {
    VPC_CHECK(data[a] != nullptr, where, "data of arm " + std::to_string(a + 1) + " is null");
    VPC_CHECK_SIZE(where, "joints of the arm data", models_[a]->dof(), data[a]->q.size());
  }
}

VPC_INLINE DistanceSet::Member DistanceSet::active_member(
    std::size_t p, const std::vector<const ArmData<double>*>& data, double t) const {
  const DistancePair& pr = pairs_[p];
  const std::size_t a = static_cast<std::size_t>(pr.arm_a);
  const ArmData<double>& da = *data[a];
  Member best;
  double best_slack = std::numeric_limits<double>::infinity();
  bool first = true;
  for (const MemberPair& mp : rows_[p].members) {
    const LinkSegment& la = capsule(a, mp.capsule_a);
    const Vec3 a0 = links_[a].start(da, mp.capsule_a), a1 = links_[a].end(da, mp.capsule_a);
    Member m;
    m.arm_a = pr.arm_a;
    m.capsule_a = mp.capsule_a;
    m.d_min = mp.d_min;
    if (pr.kind == DistancePairKind::ArmObstacle) {
      const LinkObstacleDistance r =
          obstacles_[static_cast<std::size_t>(pr.obstacle)].distance(a0, a1, la.radius, t);
      m.obstacle = pr.obstacle;
      m.distance = r.distance;
      m.s = r.t;
      m.x_a = r.link_p;
      m.normal = r.normal;
      m.normal_defined = r.normal_defined;
    } else {
      const std::size_t b = static_cast<std::size_t>(pr.arm_b);
      const ArmData<double>& db = *data[b];
      const LinkSegment& lb = capsule(b, mp.capsule_b);
      const SegmentDistance<double> r = segment_segment_distance(
          a0, a1, links_[b].start(db, mp.capsule_b), links_[b].end(db, mp.capsule_b));
      m.arm_b = pr.arm_b;
      m.capsule_b = mp.capsule_b;
      m.distance = r.distance - la.radius - lb.radius;
      m.s = r.s;
      m.t = r.t;
      m.x_a = r.closest_a;
      m.x_b = r.closest_b;
      m.normal_defined = distance_normal(r.closest_a, r.closest_b, &m.normal);
    }
    const double slack = m.distance - m.d_min;
    if (first || slack < best_slack || std::isnan(slack)) {
      best = m;
      best_slack = slack;
      first = false;
      if (std::isnan(slack)) break;  // a non-finite configuration: report it as such
    }
  }
  return best;
}

VPC_INLINE std::size_t DistanceSet::checked(Index i, Index n, const char* where, const char* what) {
  VPC_CHECK(i >= 0 && i < n, where,
            std::string(what) + " index " + std::to_string(i) + " out of range; expected 0 .. " +
                std::to_string(n - 1));
  return static_cast<std::size_t>(i);
}

VPC_INLINE std::vector<LinkGeometry<double>> DistanceSet::make_links(
    const std::vector<const ArmModel<double>*>& m, double radius) {
  VPC_CHECK(std::isfinite(radius) && radius >= 0.0, "DistanceSet",
            "options.link_radius = " + detail::to_text(radius) +
                "; expected a finite radius >= 0 m (0 for bare segments)");
  std::vector<LinkGeometry<double>> links;
  for (std::size_t a = 0; a < m.size(); ++a) {
    VPC_CHECK(m[a] != nullptr, "DistanceSet", "model of arm " + std::to_string(a + 1) + " is null");
    links.emplace_back(*m[a], radius);
  }
  return links;
}

VPC_INLINE std::vector<LinkGroup> DistanceSet::make_groups(const LinkGeometry<double>& links) {
  std::vector<LinkGroup> groups;
  for (Index i = 0; i < links.size(); ++i) {
    const LinkSegment& l = links.links()[static_cast<std::size_t>(i)];
    auto g = std::find_if(groups.begin(), groups.end(), [&](const LinkGroup& x) {
      return l.start_joint < 0 && x.body == l.body &&
             links.links()[static_cast<std::size_t>(x.members.front())].start_joint < 0;
    });
    if (g == groups.end()) {
      groups.push_back({l.name, l.body, {}});
      g = groups.end() - 1;
    }
    g->members.push_back(i);
  }
  return groups;
}

VPC_INLINE void DistanceSet::validate_options() const {
  const char* where = "DistanceSet";
  VPC_CHECK(
      std::isfinite(options_.d_min) && options_.d_min >= 0.0, where,
      "options.d_min = " + detail::to_text(options_.d_min) + "; expected a finite value >= 0 m");
  VPC_CHECK(std::isfinite(options_.self_d_min) && options_.self_d_min >= 0.0, where,
            "options.self_d_min = " + detail::to_text(options_.self_d_min) +
                "; expected a finite value >= 0 m");
  VPC_CHECK(options_.self_disabled.empty() || options_.self_disabled.size() == models_.size(),
            where,
            "options.self_disabled has " + std::to_string(options_.self_disabled.size()) +
                " lists; expected none or one per arm (" + std::to_string(models_.size()) + ")");
  const auto has_link = [&](const LinkMatch& m) {
    if (m.link.empty()) return true;
    for (std::size_t a = 0; a < links_.size(); ++a) {
      if (m.arm >= 0 && static_cast<std::size_t>(m.arm) != a) continue;
      for (const LinkSegment& l : links_[a].links()) {
        if (l.link == m.link) return true;
      }
    }
    return false;
  };
  for (std::size_t r = 0; r < options_.rules.size(); ++r) {
    const PairRule& rule = options_.rules[r];
    const std::string what = detail::rule_text(options_.rules, r);
    VPC_CHECK(!rule.d_min || (std::isfinite(*rule.d_min) && *rule.d_min >= 0.0), where,
              what + ": d_min = " + detail::to_text(rule.d_min ? *rule.d_min : 0.0) +
                  "; expected a finite clearance >= 0 m, or none to leave the pairs out");
    for (const LinkMatch* m : {&rule.a, &rule.b}) {
      VPC_CHECK(m->arm >= -1 && m->arm < arms(), where,
                what + ": arm " + std::to_string(m->arm) + " out of range; expected -1 (any) .. " +
                    std::to_string(arms() - 1));
      VPC_CHECK(has_link(*m), where,
                what + ": no arm" + (m->arm >= 0 ? " " + std::to_string(m->arm + 1) : "") +
                    " has a link '" + m->link +
                    "' with collision geometry; expected a URDF "
                    "link name of the arm's chain (" +
                    link_names(m->arm) + ")");
    }
    if (!rule.obstacle.empty() && rule.obstacle != "*") {
      bool found = false;
      for (const FclObstacle& o : obstacles_) found = found || o.obstacle().name == rule.obstacle;
      VPC_CHECK(found, where,
                what + ": no obstacle is named '" + rule.obstacle +
                    "'; expected the name of an obstacle, or \"*\" for any");
    }
  }
  for (std::size_t a = 0; a < options_.self_disabled.size(); ++a) {
    for (const DisabledPair& dp : options_.self_disabled[a]) {
      for (const std::string* l : {&dp.link1, &dp.link2}) {
        VPC_CHECK(has_link({static_cast<Index>(a), *l}), where,
                  "arm " + std::to_string(a + 1) + ": disabled self-collision pair '" + dp.link1 +
                      "' / '" + dp.link2 + "' names link '" + *l +
                      "', which the arm does not have; expected one of " +
                      link_names(static_cast<Index>(a)));
      }
    }
  }
}

VPC_INLINE std::string DistanceSet::link_names(Index arm) const {
  std::string s;
  for (std::size_t a = 0; a < links_.size(); ++a) {
    if (arm >= 0 && static_cast<std::size_t>(arm) != a) continue;
    for (const LinkSegment& l : links_[a].links()) {
      const std::string q = "'" + l.link + "'";
      if (s.find(q) == std::string::npos) s += (s.empty() ? "" : ", ") + q;
    }
  }
  return s.empty() ? "none" : s;
}

VPC_INLINE bool DistanceSet::shared_base(Index a, Index b) const {
  const ArmModel<double>& ma = *models_[static_cast<std::size_t>(a)];
  const ArmModel<double>& mb = *models_[static_cast<std::size_t>(b)];
  return ma.base_link() == mb.base_link() &&
         ma.world_T_base().matrix() == mb.world_T_base().matrix();
}

VPC_INLINE bool DistanceSet::self_disabled(std::size_t arm,
                                           const std::string& l1,
                                           const std::string& l2) const {
  if (options_.self_disabled.empty()) return false;
  for (const DisabledPair& dp : options_.self_disabled[arm]) {
    if ((dp.link1 == l1 && dp.link2 == l2) || (dp.link1 == l2 && dp.link2 == l1)) return true;
  }
  return false;
}

VPC_INLINE void DistanceSet::add_link_row(
    DistancePairKind kind, Index a, Index i, Index b, Index j) {
  const LinkGroup& ga = groups_[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)];
  const LinkGroup& gb = groups_[static_cast<std::size_t>(b)][static_cast<std::size_t>(j)];
  if (ga.body < 0 && gb.body < 0) return;  // two bases: nothing moves them
  // Arms on one base (the two arms of one robot, rooted at its torso) share the base's shapes:
  // an arm against the other's base is against its own, a self-collision pair.
  const bool self = kind == DistancePairKind::SelfCollision;
  if (!self && (ga.body < 0 || gb.body < 0) && shared_base(a, b)) return;
  Row row;
  for (const Index ca : ga.members) {
    for (const Index cb : gb.members) {
      const LinkSegment& sa = capsule(static_cast<std::size_t>(a), ca);
      const LinkSegment& sb = capsule(static_cast<std::size_t>(b), cb);
      const std::string &la = sa.link, &lb = sb.link;
      // The paper's segments have no volume to collide with their own arm.
      if (self && (sa.start_joint >= 0 || sb.start_joint >= 0)) continue;
      if (self && self_disabled(static_cast<std::size_t>(a), la, lb)) continue;
      const std::optional<double> dmin = detail::rule_clearance(
          options_.rules, a, la, b, lb, nullptr, self ? options_.self_d_min : options_.d_min);
      if (dmin) row.members.push_back({ca, cb, *dmin});
    }
  }
  if (row.members.empty()) return;
  DistancePair p;
  p.kind = kind;
  p.arm_a = a;
  p.link_a = i;
  p.arm_b = b;
  p.link_b = j;
  p.label = ga.name + "|" + gb.name;
  pairs_.push_back(std::move(p));
  rows_.push_back(std::move(row));
}

VPC_INLINE void DistanceSet::build_pairs() {
  const Index n = arms();
  const auto group_count = [&](Index a) {
    return static_cast<Index>(groups_[static_cast<std::size_t>(a)].size());
  };
  for (Index a = 0; options_.inter_arm && a < n; ++a) {
    for (Index b = a + 1; b < n; ++b) {
      for (Index i = 0; i < group_count(a); ++i) {
        for (Index j = 0; j < group_count(b); ++j) {
          add_link_row(DistancePairKind::ArmArm, a, i, b, j);
        }
      }
    }
  }
  for (Index a = 0; options_.obstacles && a < n; ++a) {
    for (Index i = 0; i < group_count(a); ++i) {
      const LinkGroup& g = groups_[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)];
      for (std::size_t o = 0; o < obstacles_.size(); ++o) {
        const Obstacle& obstacle = obstacles_[o].obstacle();
        if (g.body < 0 && !obstacle.motion) continue;  // a base and a static obstacle
        Row row;
        for (const Index c : g.members) {
          const std::string& l = capsule(static_cast<std::size_t>(a), c).link;
          const std::optional<double> dmin =
              detail::rule_clearance(options_.rules, a, l, -1, "", &obstacle.name, options_.d_min);
          if (dmin) row.members.push_back({c, -1, *dmin});
        }
        if (row.members.empty()) continue;
        DistancePair p;
        p.kind = DistancePairKind::ArmObstacle;
        p.arm_a = a;
        p.link_a = i;
        p.obstacle = static_cast<Index>(o);
        p.label = g.name + "|" + obstacle.name;
        pairs_.push_back(std::move(p));
        rows_.push_back(std::move(row));
      }
    }
  }
  for (Index a = 0; options_.self_collision && a < n; ++a) {
    for (Index i = 0; i < group_count(a); ++i) {
      for (Index j = i + 1; j < group_count(a); ++j) {
        add_link_row(DistancePairKind::SelfCollision, a, i, a, j);
      }
    }
  }
}

}  // namespace vpc
