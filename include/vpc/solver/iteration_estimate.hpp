/// @file
/// @brief How long one SLSQP iteration of a solver takes, kept from run to run (internal): the
/// time NloptSolver keeps back from a run's budget, since a run stops only between evaluations.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

#include <vpc/core/compiled.hpp>

namespace vpc {
namespace detail {

/// @brief The iteration time of one solver of n variables, from its runs' measurements.
///
/// Each measurement is one run's longest time between two evaluations, with the rows it had.
/// A measurement scales to another run's rows by the rows of SLSQP's least-squares subproblem
/// (the rows and the 2n bound rows it keeps), whose dense algebra grows with them, and only
/// upwards: a run with fewer rows keeps the callbacks' cost.
///
/// State: the last kWindow measurements (`window_`, a ring), whose lower median, each scaled to
/// the rows asked for, is the estimate: up to half the window stretched (an iteration the
/// machine's load or a page fault delayed, a test clock that jumped) does not raise it, and an
/// iteration that typically takes longer than the time left is not started, however many runs
/// skip it. Before any measurement, an assumed value (assume(), `assumed_s_`) stands for it, and
/// each run that does not start (skip()) halves it: a guess that does not fit (one scaled from
/// an iteration the load stretched, say) delays the first run by a few steps, and never keeps it
/// from starting.
class IterationEstimate {
 public:
  static constexpr std::size_t kWindow = 8;

  explicit IterationEstimate(unsigned variables) : bound_rows_(2.0 * variables) {}

  /// Whether a run has measured an iteration, or one was assumed.
  bool known() const { return count_ > 0 || assumed_s_ > 0; }

  /// One iteration of a run with `rows` rows, seconds: the lower median of the window's
  /// measurements, each scaled to `rows`; before any, the assumed value scaled likewise (0 while
  /// not known()).
  double seconds(unsigned rows) const {
    return count_ > 0 ? median(rows) : scaled(assumed_s_, assumed_rows_, rows);
  }
  /// The same for the rows of the last measurement (or of the assumed value).
  double seconds() const {
    return seconds(count_ > 0 ? window_[(next_ + kWindow - 1) % kWindow].rows : assumed_rows_);
  }

  /// A run's longest time between two evaluations, with its rows. Replaces an assumed value.
  void measure(double seconds, unsigned rows);
  /// Before any measurement: the caller's estimate (from a smaller problem's solver, for
  /// instance). Does nothing once one is known, or for a value not > 0.
  void assume(double seconds, unsigned rows);
  /// A run that did not start because its iteration did not fit: halves an assumed value (a
  /// measured estimate stays: it is what such iterations take).
  void skip() { assumed_s_ *= 0.5; }

 private:
  struct Sample {
    double seconds = 0.0;
    unsigned rows = 0;
  };

  double scaled(double seconds, unsigned from_rows, unsigned to_rows) const {
    const double now = to_rows + bound_rows_, then = from_rows + bound_rows_;
    return seconds * std::max(1.0, now / then);
  }

  // The lower median of the window's measurements, each scaled to `rows`.
  double median(unsigned rows) const;

  double bound_rows_;                     // 2n: the bound rows SLSQP's subproblem keeps
  std::array<Sample, kWindow> window_{};  // the last kWindow measurements (a ring)
  std::size_t next_ = 0;                  // where the next measurement goes in the ring
  std::size_t count_ = 0;                 // measurements in the ring
  double assumed_s_ = 0.0;                // assume()'s value, halved by each skip() since
  unsigned assumed_rows_ = 0;             // its rows
};

}  // namespace detail
}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/solver/iteration_estimate.hxx>
#endif
