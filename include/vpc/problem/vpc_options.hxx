/// @file
/// @brief The definitions of <vpc/problem/vpc_options.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/problem/vpc_options.hpp>

namespace vpc::detail {

VPC_INLINE void validate(const VpcOptions& o) {
  const char* w = "VpcOptions";
  VPC_CHECK(o.horizon >= 1, w, "horizon = " + std::to_string(o.horizon) + "; expected >= 1");
  VPC_CHECK(o.control_horizon >= 0 && o.control_horizon <= o.horizon, w,
            "control_horizon = " + std::to_string(o.control_horizon) + "; expected 1 .. horizon (" +
                std::to_string(o.horizon) + "), or 0 for every input free (3 by default)");
  VPC_CHECK(std::isfinite(o.dt) && o.dt > 0, w,
            "dt = " + to_text(o.dt) + "; expected a finite period > 0 s");
  VPC_CHECK(std::isfinite(o.velocity_bound_first) && o.velocity_bound_first > 0, w,
            "velocity_bound_first = " + to_text(o.velocity_bound_first) +
                "; expected a finite value > 0 rad/s");
  VPC_CHECK(std::isfinite(o.velocity_bound_later) && o.velocity_bound_later > 0, w,
            "velocity_bound_later = " + to_text(o.velocity_bound_later) +
                "; expected a finite value > 0 rad/s");
  VPC_CHECK(o.image_min.allFinite() && o.image_max.allFinite() &&
                (o.image_min.array() < o.image_max.array()).all(),
            w, "image bounds: expected finite image_min < image_max in X and Y");
  VPC_CHECK(std::isfinite(o.d_min) && o.d_min >= 0, w,
            "d_min = " + to_text(o.d_min) + "; expected a finite value >= 0 m");
  VPC_CHECK(
      std::isfinite(o.terminal_tolerance) && o.terminal_tolerance >= 0, w,
      "terminal_tolerance = " + to_text(o.terminal_tolerance) + "; expected a finite value >= 0");
  VPC_CHECK(std::isfinite(o.input_weight) && o.input_weight >= 0, w,
            "input_weight = " + to_text(o.input_weight) + "; expected a finite value >= 0");
  VPC_CHECK(
      std::isfinite(o.input_rate_weight) && o.input_rate_weight >= 0, w,
      "input_rate_weight = " + to_text(o.input_rate_weight) + "; expected a finite value >= 0");
  VPC_CHECK(std::isfinite(o.link_radius) && o.link_radius >= 0, w,
            "link_radius = " + to_text(o.link_radius) + "; expected a finite value >= 0");
  VPC_CHECK(std::isfinite(o.self_d_min) && o.self_d_min >= 0, w,
            "self_d_min = " + to_text(o.self_d_min) + "; expected a finite value >= 0 m");
  VPC_CHECK(std::isfinite(o.joint_noise_std) && o.joint_noise_std >= 0, w,
            "joint_noise_std = " + to_text(o.joint_noise_std) +
                "; expected a finite standard deviation >= 0 rad (0: exact joints)");
}

VPC_INLINE void validate_target(
    const char* where, Index arm, const VecX& s_star, const VecX& z_star, const VpcOptions& o) {
  const std::string a = "arm " + std::to_string(arm + 1) + ": ";
  VPC_CHECK(s_star.size() >= 2 && s_star.size() % 2 == 0, where,
            a + "s_star has " + std::to_string(s_star.size()) +
                " values; expected 2 per target point (X, Y), at least one point");
  VPC_CHECK_SIZE(where, (a + "z_star (one depth per target point)").c_str(), s_star.size() / 2,
                 z_star.size());
  VPC_CHECK(s_star.allFinite(), where, a + "s_star is not finite");
  if (o.image_bounds) {
    for (Index f = 0; f < s_star.size(); ++f) {
      VPC_CHECK(s_star(f) >= o.image_min(f % 2) && s_star(f) <= o.image_max(f % 2), where,
                a + "s_star[" + std::to_string(f) + "] = " + to_text(s_star(f)) +
                    " is outside the image bounds [" + to_text(o.image_min(f % 2)) + ", " +
                    to_text(o.image_max(f % 2)) +
                    "]: the target can never be reached; move the target or widen the bounds");
    }
  }
  VPC_CHECK(z_star.allFinite() && (z_star.array() > 0).all(), where,
            a + "z_star: expected finite depths > 0 m");
}

VPC_INLINE void validate(const std::vector<ArmTask>& tasks, const VpcOptions& o) {
  const char* w = "VpcProblem";
  VPC_CHECK(!tasks.empty(), w, "no arm; expected at least one ArmTask");
  for (std::size_t a = 0; a < tasks.size(); ++a) {
    const ArmTask& t = tasks[a];
    validate_target(w, static_cast<Index>(a), t.s_star, t.z_star, o);
    VPC_CHECK(t.model.base_link() == tasks[0].model.base_link() || !t.model.at_origin() ||
                  !tasks[0].model.at_origin(),
              w,
              "arm " + std::to_string(a + 1) + ": base link '" + t.model.base_link() +
                  "' differs from arm 1's '" + tasks[0].model.base_link() +
                  "' and neither arm is placed; expected one common base frame F_b, or each "
                  "arm's base placed in it (ArmModel::placed(world_T_base))");
    const double margin = kNoiseSigmas * o.joint_noise_std;  // VpcProblem::joint_margin()
    for (Index i = 0; o.joint_limits && margin > 0 && i < t.model.dof(); ++i) {
      const double lo = t.model.lower_limits()(i), hi = t.model.upper_limits()(i);
      VPC_CHECK(t.model.is_continuous(i) || 2.0 * margin < hi - lo, w,
                "arm " + std::to_string(a + 1) +
                    ": joint_noise_std = " + to_text(o.joint_noise_std) + " rad keeps " +
                    to_text(margin) + " rad inside each limit, which leaves no " +
                    "room inside joint " + t.model.joint_name(i) + "'s limits [" + to_text(lo) +
                    ", " + to_text(hi) + "]; expected a noise below " +
                    to_text((hi - lo) / (2.0 * kNoiseSigmas)) + " rad");
    }
  }
}

}  // namespace vpc::detail
