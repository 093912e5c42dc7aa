/// @file
/// @brief Clearances per pair of the distance set: rules that give some pairs of links, or of a
/// link and an obstacle, their own d_min, or leave them out (a base link standing on its table).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>

namespace vpc {

/// @brief One side of a PairRule: the links it matches.
struct LinkMatch {
  Index arm = -1;    ///< the arm (0-based, in the order of the tasks); -1: any arm.
  std::string link;  ///< a URDF link name of that arm; "": any link of it.
};

/// @brief A clearance rule of the distance set (VpcOptions::clearances): every pair of links (of
/// two arms, or of one arm for self-collision) or of a link and an obstacle that it matches gets
/// its own `d_min`, or is left out of the rows when `d_min` is empty. A pair matches when one of
/// its links matches `a` and the other matches `b` (either order), or, with `obstacle` set, its
/// link matches `a` and its obstacle has that name ("*": any obstacle). Later rules override
/// earlier ones; a pair no rule matches keeps VpcOptions::d_min (self_d_min for the links of one
/// arm).
struct PairRule {
  LinkMatch a;                  ///< the first side: a link.
  LinkMatch b;                  ///< the second side: a link (unused with `obstacle`).
  std::string obstacle;         ///< an obstacle's name, or "*" for any; "": b is a link.
  std::optional<double> d_min;  ///< the pairs' clearance, metres, >= 0; empty: left out.

  /// A rule that leaves out the pairs of two links (either may be "", any link of its arm).
  static PairRule exclude(LinkMatch a, LinkMatch b) { return {std::move(a), std::move(b), "", {}}; }
  /// A rule that leaves out the pairs of a link and an obstacle ("*": any obstacle).
  static PairRule exclude(LinkMatch a, std::string obstacle) {
    return {std::move(a), {}, std::move(obstacle), {}};
  }
  /// A rule that gives two links their own clearance.
  static PairRule clearance(LinkMatch a, LinkMatch b, double d_min) {
    return {std::move(a), std::move(b), "", d_min};
  }
  /// A rule that gives a link and an obstacle ("*": any) their own clearance.
  static PairRule clearance(LinkMatch a, std::string obstacle, double d_min) {
    return {std::move(a), {}, std::move(obstacle), d_min};
  }
};

namespace detail {

/// Whether side `m` matches `link` of `arm`.
inline bool matches(const LinkMatch& m, Index arm, const std::string& link) {
  return (m.arm < 0 || m.arm == arm) && (m.link.empty() || m.link == link);
}

/// Rule r of `rules` as text, for messages.
VPC_INLINE std::string rule_text(const std::vector<PairRule>& rules, std::size_t r);

/// @brief The clearance the rules give a pair of links (arm_a, link_a) and (arm_b, link_b), or
/// of a link and an obstacle (`obstacle` not null): `fallback` when no rule matches; empty when
/// the last matching rule leaves the pair out.
VPC_INLINE std::optional<double> rule_clearance(const std::vector<PairRule>& rules,
                                                Index arm_a,
                                                const std::string& link_a,
                                                Index arm_b,
                                                const std::string& link_b,
                                                const std::string* obstacle,
                                                double fallback);

}  // namespace detail
}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/constraints/pair_rules.hxx>
#endif
