/// @file
/// @brief The clock a controller reads its deadline on (ControllerOptions::max_time_s), and the
/// deadline of a step on it.
///
/// VpcController reads the time of its deadline only on its StepClock: the deadline of the whole
/// step, the share of each NLopt run and the step's reported time. The default is
/// std::chrono::steady_clock. A test injects its own (VpcController::set_clock()) and cuts
/// exactly the steps it chooses: a clock that stands still never reaches a deadline, one that
/// jumps past it cuts the step where it jumps. The iteration each run keeps back from its budget
/// (NloptSolver::iteration_s()) is the cost of the computation, measured on the thread's CPU
/// time.
#pragma once

#include <chrono>
#include <functional>
#include <limits>

#include <time.h>

#include <vpc/core/compiled.hpp>

namespace vpc {

/// Seconds on a monotonic clock, from any origin: what a controller's deadline is read on.
using StepClock = std::function<double()>;

/// std::chrono::steady_clock in seconds: the default StepClock.
inline double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// @brief The CPU time of the calling thread, in seconds (POSIX CLOCK_THREAD_CPUTIME_ID; the
/// steady clock where it does not exist): what one iteration costs the thread, without the time
/// the machine gave to other work while it waited.
VPC_INLINE double thread_cpu_seconds();

namespace detail {
/// No further solve (a screening round, a solve without the terminal rows) is started with less
/// than this left before the step's deadline, seconds: it could not finish one iteration.
inline constexpr double kMinSolveLeftS = 1e-4;
}  // namespace detail

/// @brief A deadline on a StepClock: the clock's time it ends at, and the clock (null or empty:
/// steady_seconds()); and the clock an iteration's cost is measured on (null or empty:
/// thread_cpu_seconds(), so that the time the thread waited for its core is not taken for the
/// cost of its computation). The clocks must outlive the deadline.
struct Deadline {
  const StepClock* clock = nullptr;
  double at = std::numeric_limits<double>::infinity();
  const StepClock* work = nullptr;

  /// The clock's time now.
  double now() const { return clock != nullptr && *clock ? (*clock)() : steady_seconds(); }
  /// Seconds left (negative once past).
  double left() const { return at - now(); }
  /// The deadline `seconds` from now on the same clocks.
  Deadline in(double seconds) const { return {clock, now() + seconds, work}; }
  /// The time an iteration's cost is measured on.
  double work_now() const { return work != nullptr && *work ? (*work)() : thread_cpu_seconds(); }
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/solver/step_clock.hxx>
#endif
