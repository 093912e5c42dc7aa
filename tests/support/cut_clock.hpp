/// @file
/// @brief A StepClock for the tests that cuts the steps it chooses, deterministically: it stands
/// still, but in every `every`-th step, after `reads` reads of the step, it jumps 10^6 s (past
/// any deadline of the tests) and stays there. A controller reads its clock in the same order on
/// any machine, so the cut falls at the same point of the same steps every time.
#pragma once

#include <vpc/solver/step_clock.hpp>

namespace vpc::test {

/// A clock that stands still. As a controller's `work` clock (VpcController::set_clock()) it
/// measures every iteration as free, so that no NLopt run is kept from starting by the speed of
/// the machine: with a deadline clock of its own, the loop is the same on every machine.
inline StepClock still_clock() {
  return [] { return 0.0; };
}

class CutClock {
 public:
  /// Cuts steps every-1, 2 every-1, ... (0-based; every = 0: none) at their read `reads` (>= 2:
  /// the step reads its start first).
  CutClock(int every, int reads) : every_(every), reads_(reads) {}

  /// The clock to give VpcController::set_clock(); it refers to this object.
  StepClock clock() {
    return [this] { return read(); };
  }
  /// Call after each step (run_closed_loop's on_step): the next read is the next step's first.
  void next_step() {
    ++step_;
    read_ = 0;
  }
  /// Steps cut so far.
  int cuts() const { return cuts_; }
  /// Whether step k is one this clock cuts.
  bool cuts_step(int k) const { return every_ > 0 && k % every_ == every_ - 1; }

 private:
  double read() {
    if (cuts_step(step_) && ++read_ == reads_) {
      now_ += 1e6;
      ++cuts_;
    }
    return now_;
  }

  int every_, reads_;
  int step_ = 0, read_ = 0, cuts_ = 0;
  double now_ = 0.0;
};

}  // namespace vpc::test
