/// @file
/// @brief The definitions of <vpc/constraints/pair_rules.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/constraints/pair_rules.hpp>

namespace vpc::detail {

VPC_INLINE std::string rule_text(const std::vector<PairRule>& rules, std::size_t r) {
  const PairRule& rule = rules[r];
  const auto side = [](const LinkMatch& m) {
    return (m.arm < 0 ? std::string("any arm") : "arm " + std::to_string(m.arm + 1)) + " / " +
           (m.link.empty() ? std::string("any link") : "'" + m.link + "'");
  };
  return "clearances[" + std::to_string(r) + "] (" + side(rule.a) + " with " +
         (rule.obstacle.empty() ? side(rule.b) : "obstacle '" + rule.obstacle + "'") + ")";
}

VPC_INLINE std::optional<double> rule_clearance(const std::vector<PairRule>& rules,
                                                Index arm_a,
                                                const std::string& link_a,
                                                Index arm_b,
                                                const std::string& link_b,
                                                const std::string* obstacle,
                                                double fallback) {
  std::optional<double> out = fallback;
  for (const PairRule& r : rules) {
    bool hit = false;
    if (obstacle != nullptr) {
      hit = !r.obstacle.empty() && matches(r.a, arm_a, link_a) &&
            (r.obstacle == "*" || r.obstacle == *obstacle);
    } else if (r.obstacle.empty()) {
      hit = (matches(r.a, arm_a, link_a) && matches(r.b, arm_b, link_b)) ||
            (matches(r.a, arm_b, link_b) && matches(r.b, arm_a, link_a));
    }
    if (hit) out = r.d_min;
  }
  return out;
}

}  // namespace vpc::detail
