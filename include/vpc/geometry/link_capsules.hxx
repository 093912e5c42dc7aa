/// @file
/// @brief The definitions of <vpc/geometry/link_capsules.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/geometry/link_capsules.hpp>

namespace vpc {

VPC_INLINE LinkGeometry<double> link_capsules(const ArmModel<double>& model,
                                              CollisionModel kind,
                                              double paper_radius,
                                              int max_capsules) {
  if (kind == CollisionModel::PaperSegments) return LinkGeometry<double>(model, paper_radius);
  LinkGeometry<double> out = LinkGeometry<double>::empty(model);
  std::vector<char> shaped(static_cast<std::size_t>(model.dof() + 1), 0);  // per body, base first
  for (const LinkCollision& link : model.chain().links) {
    if (link.shapes.empty()) continue;
    for (const Capsule& c : fit_capsules(link_points(link), max_capsules)) {
      out.add_capsule(link.link, link.body, c.a, c.b, c.radius);
    }
    shaped[static_cast<std::size_t>(link.body + 1)] = 1;
  }
  for (Index body = 0; body < model.dof(); ++body) {
    if (!shaped[static_cast<std::size_t>(body + 1)])
      out.add_paper_segments(model, body, paper_radius);
  }
  return out;
}

}  // namespace vpc
