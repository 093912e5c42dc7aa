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

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/simulation/simulator.hpp>
#include <vpc/solver/step_result.hpp>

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

  FaultCounts& operator+=(const FaultCounts& o);
  bool operator==(const FaultCounts& o) const;
};

namespace detail {

/// The largest FaultOptions::delay_max_periods: the oldest capture VpcController brings forward
/// (detail::CommandHistory::kPeriods).
inline constexpr int kMaxFaultDelay = 10;

/// @throws vpc::InvalidArgument naming the first option out of range and the expected range.
VPC_INLINE void validate(const FaultOptions& o);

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
  FaultInjector(FaultOptions options, const std::vector<Index>& points, std::uint64_t seed);

  /// @brief The measurement of arm `arm` at time t, from its true camera measurement and joints.
  /// @throws vpc::InvalidArgument for an arm out of range, a measurement of the wrong size, or a
  /// time that is not finite or not after the arm's last call.
  ArmMeasurement apply(Index arm, const CameraMeasurement& truth, const VecX& q, double t);

  /// @brief Every arm's measurement at the simulator's time: apply() on its true camera
  /// measurement (Simulator::measure) and joints.
  void measure(Simulator& sim, std::vector<ArmMeasurement>& out);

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
  void choose_frame(ArmState& st, const CameraMeasurement& truth, double t, ArmMeasurement& m);

  // A loss of the whole target starts (not right after one) or goes on.
  void lose(ArmState& st, std::vector<bool>& hidden);

  // Each point's occlusion starts (a point of the frame with an image, not occluded in the
  // previous period) or goes on.
  void occlude(ArmState& st, const ArmMeasurement& m, std::vector<bool>& hidden);

  // Each seen point of the frame with an image becomes an outlier with probability outlier_rate.
  void displace(ArmMeasurement& m, const std::vector<bool>& hidden);

  FaultOptions options_;
  std::mt19937_64 rng_;
  std::vector<ArmState> arms_;
  FaultCounts counts_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/simulation/fault_injection.hxx>
#endif
