/// @file
/// @brief How long one SLSQP iteration of a solver takes, kept from run to run (internal): the
/// time NloptSolver keeps back from a run's budget, since NLopt checks its time limit only
/// between iterations.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

namespace vpc {
namespace detail {

/// @brief The iteration time of one solver of n variables, from its runs' measurements.
///
/// Each measurement is one run's longest time between two evaluations, with the rows it had.
/// A measurement scales to another run's rows by the rows of SLSQP's least-squares subproblem
/// (the rows and the 2n bound rows it keeps), whose dense algebra grows with them, and only
/// upwards: a run with fewer rows keeps the callbacks' cost.
///
/// State: the last measurement (`last_s_`, `last_rows_`), which a run that did not start
/// (skip()) halves, so that an iteration stretched by the machine's load is soon forgotten; and
/// the last kWindow measurements (`window_`), whose lower median is a floor the halving stops
/// at. The floor is what keeps an estimate from wearing away over steps that skip a solver in a
/// row: an iteration that typically takes longer than the time left is not started. Before any
/// measurement, an assumed value (assume()) stands for both.
class IterationEstimate {
 public:
  static constexpr std::size_t kWindow = 8;

  explicit IterationEstimate(unsigned variables) : bound_rows_(2.0 * variables) {}

  /// Whether a run has measured an iteration, or one was assumed.
  bool known() const { return count_ > 0; }

  /// One iteration of a run with `rows` rows, seconds (0 while not known()): the last
  /// measurement, halved by the skips since, but not below the lower median of the window.
  double seconds(unsigned rows) const {
    return std::max(scaled(last_s_, last_rows_, rows), floor(rows));
  }
  /// The same for the rows of the last measurement.
  double seconds() const { return seconds(last_rows_); }

  /// A run's longest time between two evaluations, with its rows. Replaces an assumed value.
  void measure(double seconds, unsigned rows) {
    if (assumed_) count_ = next_ = 0;
    assumed_ = false;
    last_s_ = seconds;
    last_rows_ = rows;
    window_[next_] = {seconds, rows};
    next_ = (next_ + 1) % kWindow;
    count_ = std::min(count_ + 1, kWindow);
  }
  /// Before any measurement: the caller's estimate (from a smaller problem's solver, for
  /// instance). Does nothing once one is known, or for a value not > 0.
  void assume(double seconds, unsigned rows) {
    if (known() || !(seconds > 0)) return;
    measure(seconds, rows);
    assumed_ = true;
  }
  /// A run that did not start because its iteration did not fit: halves the last measurement,
  /// down to the floor.
  void skip() { last_s_ *= 0.5; }

 private:
  struct Sample {
    double seconds = 0.0;
    unsigned rows = 0;
  };

  double scaled(double seconds, unsigned from_rows, unsigned to_rows) const {
    const double now = to_rows + bound_rows_, then = from_rows + bound_rows_;
    return seconds * std::max(1.0, now / then);
  }

  // The lower median of the window's measurements, each scaled to `rows`: one or two
  // iterations stretched by the machine's load in the window do not raise it.
  double floor(unsigned rows) const {
    if (count_ == 0) return 0.0;
    std::array<double, kWindow> v{};
    for (std::size_t i = 0; i < count_; ++i) {
      v[i] = scaled(window_[i].seconds, window_[i].rows, rows);
    }
    const std::size_t mid = (count_ - 1) / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid),
                     v.begin() + static_cast<std::ptrdiff_t>(count_));
    return v[mid];
  }

  double bound_rows_;                     // 2n: the bound rows SLSQP's subproblem keeps
  double last_s_ = 0.0;                   // the last measurement, halved by each skip() since
  unsigned last_rows_ = 0;                // its rows
  std::array<Sample, kWindow> window_{};  // the last kWindow measurements (a ring)
  std::size_t next_ = 0;                  // where the next measurement goes in the ring
  std::size_t count_ = 0;                 // measurements in the ring
  bool assumed_ = false;                  // the one value known is assume()'s
};

}  // namespace detail
}  // namespace vpc
