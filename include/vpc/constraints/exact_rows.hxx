/// @file
/// @brief The definitions of <vpc/constraints/exact_rows.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/constraints/exact_rows.hpp>

namespace vpc {

VPC_INLINE ExactRows::ExactRows(const std::vector<const ArmModel<double>*>& models,
                                const std::vector<Obstacle>& obstacles,
                                const std::vector<ExactRowSpec>& rows,
                                ExactRowsOptions options)
    : options_(std::move(options)) {
  for (const ArmModel<double>* m : models) pieces_.push_back(convex_pieces(*m, options_.fcl));
  for (const Obstacle& o : obstacles) {
    obstacle_shapes_.push_back(FclLinkShapes::from_obstacle(o, options_.fcl));
    obstacles_.push_back(o);
  }
  for (const ExactRowSpec& r : rows) {
    specs_.push_back(r);
    members_.push_back(make_members(r));
  }
}

VPC_INLINE bool ExactRows::evaluate(std::size_t i,
                                    const std::vector<const ArmData<double>*>& data,
                                    double t,
                                    ExactMember* out) const {
  if (!has(i)) return false;
  const ExactRowSpec& r = specs_[i];
  const ArmData<double>& da = *data[static_cast<std::size_t>(r.arm_a)];
  const std::vector<ConvexPiece>& pa = pieces_[static_cast<std::size_t>(r.arm_a)];
  const Pose wa_body = LinkGeometry<double>::frame(da, r.body_a);
  Pose wb_body = Pose::Identity();
  if (r.obstacle >= 0) {
    wb_body = obstacles_[static_cast<std::size_t>(r.obstacle)].pose_at(t);
  } else {
    wb_body = LinkGeometry<double>::frame(*data[static_cast<std::size_t>(r.arm_b)], r.body_b);
  }
  const std::vector<Member>& members = members_[i];
  // A lower bound on member m's signed distance (an overlap of two pieces is no deeper than
  // that of the capsules or spheres that contain them).
  const auto bound = [&](const Member& m) {
    const ConvexPiece& a = pa[static_cast<std::size_t>(m.a)];
    if (m.b < 0) {
      return fcl_lower_bound(a.shapes, wa_body * a.body_T_piece,
                             obstacle_shapes_[static_cast<std::size_t>(r.obstacle)], wb_body);
    }
    const ConvexPiece& b = piece(r.arm_b, m.b);
    return segment_segment_distance(Vec3(wa_body * a.bound.a), Vec3(wa_body * a.bound.b),
                                    Vec3(wb_body * b.bound.a), Vec3(wb_body * b.bound.b))
               .distance -
           a.bound.radius - b.bound.radius;
  };
  double best = std::numeric_limits<double>::infinity();
  bool normal = false;
  const auto measure = [&](const Member& m) {
    const ConvexPiece& a = pa[static_cast<std::size_t>(m.a)];
    const FclLinkShapes* b = nullptr;
    Pose wb = wb_body;
    if (m.b >= 0) {
      b = &piece(r.arm_b, m.b).shapes;
      wb = wb_body * piece(r.arm_b, m.b).body_T_piece;
    } else {
      b = &obstacle_shapes_[static_cast<std::size_t>(r.obstacle)];
    }
    const FclShapeDistance d =
        fcl_link_distance(a.shapes, wa_body * a.body_T_piece, *b, wb, options_.fcl, best + m.d_min);
    if (d.shape_a < 0 || !(d.distance - m.d_min < best)) return;
    best = d.distance - m.d_min;
    normal = d.normal_defined;
    out->distance = d.distance;
    out->d_min = m.d_min;
    out->point_a = d.point_a;
    out->point_b = d.point_b;
    out->normal = d.normal;
    out->body_a = a.body;
    out->body_b = r.body_b;
  };
  // Best first: the members in increasing order of their bounds' slack, until that reaches the
  // best slack measured (rows of up to kOrdered members; larger ones in their own order).
  constexpr std::size_t kOrdered = 64;
  std::array<double, kOrdered> slack_bound{};
  const std::size_t n = members.size();
  if (n > kOrdered) {
    for (const Member& m : members) {
      if (bound(m) - m.d_min < best) measure(m);
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) slack_bound[k] = bound(members[k]) - members[k].d_min;
    for (std::size_t done = 0; done < n; ++done) {
      std::size_t next = 0;
      for (std::size_t k = 1; k < n; ++k) {
        if (slack_bound[k] < slack_bound[next]) next = k;
      }
      if (!(slack_bound[next] < best)) break;
      slack_bound[next] = std::numeric_limits<double>::infinity();
      measure(members[next]);
    }
  }
  return std::isfinite(best) && normal;
}

VPC_INLINE bool ExactRows::disabled(Index arm, const std::string& l1, const std::string& l2) const {
  if (options_.self_disabled.empty()) return false;
  for (const DisabledPair& p : options_.self_disabled[static_cast<std::size_t>(arm)]) {
    if ((p.link1 == l1 && p.link2 == l2) || (p.link1 == l2 && p.link2 == l1)) return true;
  }
  return false;
}

VPC_INLINE std::vector<ExactRows::Member> ExactRows::make_members(const ExactRowSpec& r) const {
  std::vector<Member> out;
  const std::vector<ConvexPiece>& pa = pieces_[static_cast<std::size_t>(r.arm_a)];
  for (std::size_t i = 0; i < pa.size(); ++i) {
    if (pa[i].body != r.body_a) continue;
    if (r.obstacle >= 0) {
      const std::string& name = obstacles_[static_cast<std::size_t>(r.obstacle)].name;
      const std::optional<double> dmin = detail::rule_clearance(options_.rules, r.arm_a, pa[i].link,
                                                                -1, "", &name, options_.d_min);
      if (dmin) out.push_back({static_cast<Index>(i), -1, *dmin});
      continue;
    }
    const std::vector<ConvexPiece>& pb = pieces_[static_cast<std::size_t>(r.arm_b)];
    for (std::size_t j = 0; j < pb.size(); ++j) {
      if (pb[j].body != r.body_b) continue;
      if (r.self && disabled(r.arm_a, pa[i].link, pb[j].link)) continue;
      const std::optional<double> dmin =
          detail::rule_clearance(options_.rules, r.arm_a, pa[i].link, r.arm_b, pb[j].link, nullptr,
                                 r.self ? options_.self_d_min : options_.d_min);
      if (dmin) out.push_back({static_cast<Index>(i), static_cast<Index>(j), *dmin});
    }
  }
  return out;
}

}  // namespace vpc
