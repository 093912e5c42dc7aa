/// @file
/// @brief Faults of the vision and joint sensors, injected between the ground-truth simulator and
/// a controller: per-point occlusion episodes, whole-target losses, outliers, late frames and
/// joint-state noise, each with its own rate, from a seeded random stream of its own. The truth
/// (the simulator's state) is never touched: only the measurement the controller gets.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <vpc/control/step_result.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/simulation/simulator.hpp>

namespace vpc {

/// @brief The rates of each kind of fault (every rate 0 by default: no fault) and the ranges of
/// their sizes. A rate is a probability per period (and per point where it says so).
struct FaultOptions {
  /// A point with an image, not occluded in the previous period, starts an occlusion episode with
  /// this probability per period: it is unseen for a length uniform in [1, occlusion_max_periods].
  double occlusion_rate = 0.0;
  int occlusion_max_periods = 10;
  /// An arm whose target was not lost in the previous period loses it with this probability per
  /// period: every point unseen for a length uniform in [1, loss_max_periods] (above
  /// ControllerOptions::max_lost_periods = 10 by default, so that the longest losses hold the
  /// arm).
  double loss_rate = 0.0;
  int loss_max_periods = 15;
  /// A seen point is displaced with this probability per period, by a uniform random direction
  /// in the image times a magnitude uniform in [outlier_min, outlier_max] (normalised units); it
  /// stays seen (the controller's ControllerOptions::outlier_gate is what catches it).
  double outlier_rate = 0.0;
  double outlier_min = 0.3;
  double outlier_max = 1.0;
  /// A frame is delivered late with this probability: the features of d periods earlier, d
  /// uniform in [1, delay_max_periods] (at most the frames kept so far), with
  /// ArmMeasurement::captured_at their capture time. At most 10, the oldest capture
  /// VpcController brings forward.
  double delay_rate = 0.0;
  int delay_max_periods = 2;
  /// Std of the Gaussian noise on each measured joint, rad (the true joints are untouched).
  double joint_noise_std = 0.0;

  /// Whether any fault is on.
  bool any() const {
    return occlusion_rate > 0 || loss_rate > 0 || outlier_rate > 0 || delay_rate > 0 ||
           joint_noise_std > 0;
  }
};

/// The faults a FaultInjector injected, by kind. Counts add up over injectors (operator+=).
struct FaultCounts {
  long frames = 0;                  ///< measurements delivered (one per arm and period).
  long occlusions = 0;              ///< occlusion episodes started.
  long occluded_point_periods = 0;  ///< points hidden by an occlusion, summed over the periods.
  long losses = 0;                  ///< whole-target losses started.
  long lost_periods = 0;            ///< periods of a lost target, summed over the arms.
  long outliers = 0;                ///< points displaced, summed over the periods.
  long delayed_frames = 0;          ///< frames delivered late.
  long delay_periods = 0;           ///< their delays, summed, periods.

  FaultCounts& operator+=(const FaultCounts& o) {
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
  bool operator==(const FaultCounts& o) const {
    return frames == o.frames && occlusions == o.occlusions &&
           occluded_point_periods == o.occluded_point_periods && losses == o.losses &&
           lost_periods == o.lost_periods && outliers == o.outliers &&
           delayed_frames == o.delayed_frames && delay_periods == o.delay_periods;
  }
};

namespace detail {

/// The largest FaultOptions::delay_max_periods: the oldest capture VpcController brings forward
/// (detail::CommandHistory::kPeriods).
inline constexpr int kMaxFaultDelay = 10;

/// @throws vpc::InvalidArgument naming the first option out of range and the expected range.
inline void validate(const FaultOptions& o) {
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

}  // namespace detail

/// @brief Turns the true measurement of each arm (a Simulator's CameraMeasurement and its true
/// joints) into the ArmMeasurement a controller gets, with the faults of FaultOptions.
///
/// Call apply() once per arm and period, in increasing time. Per call, in this order: the frame
/// is chosen (the true one, or with probability delay_rate one of the frames kept, d periods
/// old); a loss starts or goes on; each point's occlusion starts or goes on; each seen point may
/// become an outlier; the joints get their noise. A hidden point is unseen
/// (ArmMeasurement::seen false) and its features are NaN; `seen` is empty and `captured_at`
/// nullopt when every point is seen and the frame is on time, so that with every rate 0 the
/// measurement is the true one, unchanged.
///
/// State kept between calls, per arm: the periods left of each point's occlusion episode and of
/// the target's loss, whether each point was occluded and the target lost in the previous period
/// (an episode starts only after a period without one), the last delay_max_periods true frames
/// (only with delay_rate > 0), and the time of the last call; and for all arms the random stream
/// (std::mt19937_64 seeded with `seed`; the numbers are built from its raw output, so the faults
/// are the same with any standard library) and the counts.
class FaultInjector {
 public:
  /// @param[in] options  the rates and sizes (validated).
  /// @param[in] points   the number of target points of each arm (each >= 1).
  /// @param[in] seed     seed of the random stream.
  /// @throws vpc::InvalidArgument naming the option or the arm.
  FaultInjector(FaultOptions options, const std::vector<Index>& points, std::uint64_t seed)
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

  /// @brief The measurement of arm `arm` at time t, from its true camera measurement and joints.
  /// @throws vpc::InvalidArgument for an arm out of range, a measurement of the wrong size, or a
  /// time that is not finite or not after the arm's last call.
  ArmMeasurement apply(Index arm, const CameraMeasurement& truth, const VecX& q, double t) {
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

  /// @brief Every arm's measurement at the simulator's time: apply() on its true camera
  /// measurement (Simulator::measure) and joints.
  void measure(Simulator& sim, std::vector<ArmMeasurement>& out) {
    VPC_CHECK_SIZE("FaultInjector::measure", "sim.arms() (the arms of the injector)", arms_.size(),
                   sim.arms());
    out.resize(arms_.size());
    for (Index a = 0; a < sim.arms(); ++a) {
      out[static_cast<std::size_t>(a)] = apply(a, sim.measure(a), sim.q(a), sim.time());
    }
  }

  /// The faults injected so far, by kind.
  const FaultCounts& counts() const { return counts_; }
  const FaultOptions& options() const { return options_; }

 private:
  /// A true frame kept for late delivery.
  struct Frame {
    double t = 0.0;
    VecX s, z;
  };

  /// What is kept of one arm between calls.
  struct ArmState {
    std::vector<int> occluded;       // per point: periods left of its occlusion episode
    std::vector<bool> was_occluded;  // per point: occluded in the previous period
    int lost = 0;                    // periods left of the target's loss
    bool was_lost = false;           // the target was lost in the previous period
    std::deque<Frame> history;       // the last delay_max_periods true frames, oldest first
    double last_t = -std::numeric_limits<double>::infinity();
  };

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0); }
  // Uniform integer in [a, b], a <= b.
  int integer(int a, int b) {
    const int k = a + static_cast<int>(std::floor(uniform() * static_cast<double>(b - a + 1)));
    return k < b ? k : b;
  }
  bool chance(double p) { return p > 0.0 && uniform() < p; }
  // Standard normal (Box-Muller; 1 - u is in (0, 1]).
  double normal() {
    const double r = std::sqrt(-2.0 * std::log(1.0 - uniform()));
    return r * std::cos(6.283185307179586 * uniform());
  }

  // The delivered frame: with probability delay_rate one of the frames kept, then the true one
  // kept for later.
  void choose_frame(ArmState& st, const CameraMeasurement& truth, double t, ArmMeasurement& m) {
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

  // A loss of the whole target starts (not right after one) or goes on.
  void lose(ArmState& st, std::vector<bool>& hidden) {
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

  // Each point's occlusion starts (a point of the frame with an image, not occluded in the
  // previous period) or goes on.
  void occlude(ArmState& st, const ArmMeasurement& m, std::vector<bool>& hidden) {
    for (std::size_t i = 0; i < st.occluded.size(); ++i) {
      const Index k = 2 * static_cast<Index>(i);
      const bool visible = std::isfinite(m.s(k)) && std::isfinite(m.s(k + 1));
      if (st.occluded[i] == 0 && !st.was_occluded[i] && visible &&
          chance(options_.occlusion_rate)) {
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

  // Each seen point of the frame with an image becomes an outlier with probability outlier_rate.
  void displace(ArmMeasurement& m, const std::vector<bool>& hidden) {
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

  FaultOptions options_;
  std::mt19937_64 rng_;
  std::vector<ArmState> arms_;
  FaultCounts counts_;
};

}  // namespace vpc
