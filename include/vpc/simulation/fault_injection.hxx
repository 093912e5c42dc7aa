/// @file
/// @brief The definitions of <vpc/simulation/fault_injection.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/simulation/fault_injection.hpp>

namespace vpc {

VPC_INLINE FaultCounts& FaultCounts::operator+=(const FaultCounts& o) {
  frames += o.frames;
  occlusions += o.occlusions;
  occluded_point_periods += o.occluded_point_periods;
  losses += o.losses;
  lost_periods += o.lost_periods;
  outliers += o.outliers;
  delayed_frames += o.delayed_frames;
  delay_periods += o.delay_periods;
  return *this;
}

VPC_INLINE bool FaultCounts::operator==(const FaultCounts& o) const {
  return frames == o.frames && occlusions == o.occlusions &&
         occluded_point_periods == o.occluded_point_periods && losses == o.losses &&
         lost_periods == o.lost_periods && outliers == o.outliers &&
         delayed_frames == o.delayed_frames && delay_periods == o.delay_periods;
}

VPC_INLINE FaultInjector::FaultInjector(FaultOptions options,
                                        const std::vector<Index>& points,
                                        std::uint64_t seed)
    : options_(options), rng_(seed) {
  detail::validate(options_);
  VPC_CHECK(!points.empty(), "FaultInjector", "no arm; expected the points of each arm");
  for (std::size_t a = 0; a < points.size(); ++a) {
    VPC_CHECK(points[a] >= 1, "FaultInjector",
              "points[" + std::to_string(a) + "] = " + std::to_string(points[a]) +
                  "; expected at least one target point per arm");
    ArmState st;
    st.occluded.assign(static_cast<std::size_t>(points[a]), 0);
    st.was_occluded.assign(static_cast<std::size_t>(points[a]), false);
    arms_.push_back(std::move(st));
  }
}

VPC_INLINE ArmMeasurement FaultInjector::apply(Index arm,
                                               const CameraMeasurement& truth,
                                               const VecX& q,
                                               double t) {
  constexpr const char* kWhere = "FaultInjector::apply";
  VPC_CHECK(arm >= 0 && arm < static_cast<Index>(arms_.size()), kWhere,
            "arm " + std::to_string(arm) + " out of range; expected 0 .. " +
                std::to_string(arms_.size() - 1));
  ArmState& st = arms_[static_cast<std::size_t>(arm)];
  const Index n = static_cast<Index>(st.occluded.size());
  VPC_CHECK_SIZE(kWhere, "truth.s (2 per target point)", 2 * n, truth.s.size());
  VPC_CHECK_SIZE(kWhere, "truth.z (1 per target point)", n, truth.z.size());
  VPC_CHECK(std::isfinite(t) && t > st.last_t, kWhere,
            "t = " + detail::to_text(t) + " s; expected a finite time after the last call's " +
                detail::to_text(st.last_t) + " s for arm " + std::to_string(arm));
  st.last_t = t;
  ++counts_.frames;

  ArmMeasurement m{q, truth.s, truth.z};
  choose_frame(st, truth, t, m);
  std::vector<bool> hidden(static_cast<std::size_t>(n), false);
  lose(st, hidden);
  occlude(st, m, hidden);
  displace(m, hidden);
  for (Index i = 0; i < n; ++i) {
    if (!hidden[static_cast<std::size_t>(i)]) continue;
    if (m.seen.empty()) m.seen.assign(static_cast<std::size_t>(n), true);
    m.seen[static_cast<std::size_t>(i)] = false;
    m.s.segment<2>(2 * i).setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  if (options_.joint_noise_std > 0.0) {
    for (Index j = 0; j < m.q.size(); ++j) m.q(j) += options_.joint_noise_std * normal();
  }
  return m;
}

VPC_INLINE void FaultInjector::measure(Simulator& sim, std::vector<ArmMeasurement>& out) {
  VPC_CHECK_SIZE("FaultInjector::measure", "sim.arms() (the arms of the injector)", arms_.size(),
                 sim.arms());
  out.resize(arms_.size());
  for (Index a = 0; a < sim.arms(); ++a) {
    out[static_cast<std::size_t>(a)] = apply(a, sim.measure(a), sim.q(a), sim.time());
  }
}

VPC_INLINE void FaultInjector::choose_frame(ArmState& st,
                                            const CameraMeasurement& truth,
                                            double t,
                                            ArmMeasurement& m) {
  if (options_.delay_rate <= 0.0) return;
  if (!st.history.empty() && chance(options_.delay_rate)) {
    const int kept = static_cast<int>(st.history.size());
    const int d = std::min(integer(1, options_.delay_max_periods), kept);
    const Frame& f = st.history[static_cast<std::size_t>(kept - d)];
    m.s = f.s;
    m.z = f.z;
    m.captured_at = f.t;
    ++counts_.delayed_frames;
    counts_.delay_periods += d;
  }
  st.history.push_back({t, truth.s, truth.z});
  if (static_cast<int>(st.history.size()) > options_.delay_max_periods) st.history.pop_front();
}

VPC_INLINE void FaultInjector::lose(ArmState& st, std::vector<bool>& hidden) {
  if (st.lost == 0 && !st.was_lost && chance(options_.loss_rate)) {
    st.lost = integer(1, options_.loss_max_periods);
    ++counts_.losses;
  }
  st.was_lost = st.lost > 0;
  if (st.lost == 0) return;
  --st.lost;
  ++counts_.lost_periods;
  hidden.assign(hidden.size(), true);
}

VPC_INLINE void FaultInjector::occlude(ArmState& st,
                                       const ArmMeasurement& m,
                                       std::vector<bool>& hidden) {
  for (std::size_t i = 0; i < st.occluded.size(); ++i) {
    const Index k = 2 * static_cast<Index>(i);
    const bool visible = std::isfinite(m.s(k)) && std::isfinite(m.s(k + 1));
    if (st.occluded[i] == 0 && !st.was_occluded[i] && visible && chance(options_.occlusion_rate)) {
      st.occluded[i] = integer(1, options_.occlusion_max_periods);
      ++counts_.occlusions;
    }
    st.was_occluded[i] = st.occluded[i] > 0;
    if (st.occluded[i] == 0) continue;
    --st.occluded[i];
    ++counts_.occluded_point_periods;
    hidden[i] = true;
  }
}

VPC_INLINE void FaultInjector::displace(ArmMeasurement& m, const std::vector<bool>& hidden) {
  if (options_.outlier_rate <= 0.0) return;
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    const Index k = 2 * static_cast<Index>(i);
    if (hidden[i] || !std::isfinite(m.s(k)) || !std::isfinite(m.s(k + 1))) continue;
    if (!chance(options_.outlier_rate)) continue;
    const double angle = 6.283185307179586 * uniform();
    const double size =
        options_.outlier_min + (options_.outlier_max - options_.outlier_min) * uniform();
    m.s(k) += size * std::cos(angle);
    m.s(k + 1) += size * std::sin(angle);
    ++counts_.outliers;
  }
}

}  // namespace vpc

namespace vpc::detail {

VPC_INLINE void validate(const FaultOptions& o) {
  const char* w = "FaultOptions";
  const auto rate = [w](double v, const char* name, const char* what) {
    VPC_CHECK(std::isfinite(v) && v >= 0.0 && v <= 1.0, w,
              std::string(name) + " = " + to_text(v) + "; expected a probability in [0, 1] " +
                  what + " (0: none)");
  };
  const auto periods = [w](int v, const char* name, int hi) {
    VPC_CHECK(v >= 1 && v <= hi, w,
              std::string(name) + " = " + std::to_string(v) + "; expected an integer in [1, " +
                  std::to_string(hi) + "] periods");
  };
  rate(o.occlusion_rate, "occlusion_rate", "per point and period");
  periods(o.occlusion_max_periods, "occlusion_max_periods", 100000);
  rate(o.loss_rate, "loss_rate", "per arm and period");
  periods(o.loss_max_periods, "loss_max_periods", 100000);
  rate(o.outlier_rate, "outlier_rate", "per seen point and period");
  VPC_CHECK(std::isfinite(o.outlier_min) && o.outlier_min > 0.0, w,
            "outlier_min = " + to_text(o.outlier_min) +
                "; expected a finite displacement > 0 (normalised units)");
  VPC_CHECK(std::isfinite(o.outlier_max) && o.outlier_max >= o.outlier_min, w,
            "outlier_max = " + to_text(o.outlier_max) +
                "; expected a finite displacement >= outlier_min = " + to_text(o.outlier_min) +
                " (normalised units)");
  rate(o.delay_rate, "delay_rate", "per frame");
  periods(o.delay_max_periods, "delay_max_periods", kMaxFaultDelay);
  VPC_CHECK(std::isfinite(o.joint_noise_std) && o.joint_noise_std >= 0.0, w,
            "joint_noise_std = " + to_text(o.joint_noise_std) +
                "; expected a finite standard deviation >= 0 rad (0: none)");
}

}  // namespace vpc::detail
