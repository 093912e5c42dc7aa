/// @file
/// @brief The check of a step's measurement (internal): one per arm, the right sizes, finite
/// values, depths > 0 where the real-depth policy uses them.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/solver/step_result.hpp>

namespace vpc::detail {

/// Index of the first non-finite entry of v, or -1.
VPC_INLINE Index first_non_finite(const VecX& v);

/// @brief Whether the measurements at time t fit the arms' tasks (task(a) for a in 0 .. arms-1;
/// depths are checked only if `real_depth`); if not, `why` names the arm, the field, the value
/// and the expected range (building it allocates; a good measurement does not). A visibility
/// mask has one flag per point; only seen points need finite values, and only where
/// `allow_unseen` (else every flag must be set).
template <typename TaskOf>
bool measurement_valid(const char* where,
                       Index arms,
                       TaskOf task_of,
                       bool real_depth,
                       const std::vector<ArmMeasurement>& m,
                       double t,
                       std::string* why,
                       bool allow_unseen = false) {
  if (!std::isfinite(t)) {
    *why = std::string(where) + "t = " + to_text(t) + "; expected a finite time in s";
    return false;
  }
  if (static_cast<Index>(m.size()) != arms) {
    *why = std::string(where) + "measurements: expected one per arm (" + std::to_string(arms) +
           "), got " + std::to_string(m.size());
    return false;
  }
  for (std::size_t a = 0; a < m.size(); ++a) {
    const ArmTask& task = task_of(static_cast<Index>(a));
    const auto arm = [&] { return std::string(where) + "arm " + std::to_string(a + 1) + ": "; };
    const auto bad_size = [&](const char* field, Index expected, Index got, const char* what) {
      *why = arm() + field + " has " + std::to_string(got) + " values; expected " +
             std::to_string(expected) + " " + what;
      return false;
    };
    const auto bad_value = [&](const char* field, Index i, double v, const std::string& expected) {
      *why = arm() + field + "[" + std::to_string(i) + "] = " + to_text(v) + "; expected " +
             expected + " (check the sensor that fills it)";
      return false;
    };
    if (m[a].q.size() != task.model.dof()) {
      return bad_size("q", task.model.dof(), m[a].q.size(), "joint values (rad)");
    }
    if (const Index i = first_non_finite(m[a].q); i >= 0) {
      return bad_value("q", i, m[a].q(i), "a finite joint value");
    }
    if (m[a].s.size() != task.s_star.size()) {
      return bad_size("s", task.s_star.size(), m[a].s.size(),
                      "feature coordinates (X, Y per point)");
    }
    const std::vector<bool>& seen = m[a].seen;
    const Index points = task.z_star.size();
    if (!seen.empty() && static_cast<Index>(seen.size()) != points) {
      return bad_size("seen", points, static_cast<Index>(seen.size()),
                      "flags, one per point (empty: every point seen)");
    }
    const auto is_seen = [&](Index p) { return seen.empty() || seen[static_cast<std::size_t>(p)]; };
    for (Index p = 0; p < points; ++p) {
      if (!is_seen(p) && !allow_unseen) {
        *why = arm() + "seen[" + std::to_string(p) +
               "] = false; expected every point seen (this controller has no prediction)";
        return false;
      }
      for (Index i = 2 * p; i < 2 * p + 2 && is_seen(p); ++i) {
        if (!std::isfinite(m[a].s(i))) {
          return bad_value("s", i, m[a].s(i),
                           "a finite normalised coordinate (unseen? set seen[" + std::to_string(p) +
                               "] = false)");
        }
      }
    }
    if (!real_depth) continue;
    if (m[a].z.size() != task.z_star.size()) {
      return bad_size("z", task.z_star.size(), m[a].z.size(),
                      "depths, one per point (DepthPolicy::Real, the default; a camera that "
                      "measures no depth sets VpcOptions::depth = DepthPolicy::Desired)");
    }
    for (Index i = 0; i < m[a].z.size(); ++i) {
      if (!is_seen(i)) continue;
      if (!(std::isfinite(m[a].z(i)) && m[a].z(i) > 0)) {
        return bad_value("z", i, m[a].z(i), "a finite depth > 0 m (point in front of the camera)");
      }
    }
  }
  return true;
}

}  // namespace vpc::detail

#ifndef VPC_COMPILED
#include <vpc/perception/measurement_check.hxx>
#endif
