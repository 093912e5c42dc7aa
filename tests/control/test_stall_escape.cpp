// Stalls detected and escaped (issue 35; ControllerOptions::stall_escape): the watch's rules, and
// section 5.3's loops that end pressed at d_min with a joint at its limit and the error stopped
// (every control horizon Nc < Np, and the paper's literal problem) detect the stall, escape it and
// converge, while the default loop, which converges on its own, never detects one. Each loop is
// capped by evaluations with a clock that stands still: the same path on any machine.
#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/controller_setup.hpp"
#include "support/cut_clock.hpp"
#include "support/pr2_setup.hpp"

namespace {
namespace stall_escape {

using vpc::detail::StallWatch;
using vpc::test::expect_safe_loop;
using vpc::test::TwoPr2Arms;

// A window of pressed steps whose error fell by less than min_decrease is a stall; a step not
// pressed, or an error at rounding level, starts the window again; the escape ends below release
// times the error at the stall, or after max_periods, and a new window is needed after it.
TEST(StallWatch, AStallIsAWindowOfPressedStepsWithoutProgressAndItsEscapeEnds) {
  vpc::StallEscape o;
  o.window = 3;
  o.min_decrease = 0.1;
  o.release = 0.5;
  o.max_periods = 5;
  StallWatch w(o.window);
  for (const double e : {1.0, 0.99, 0.98}) EXPECT_FALSE(w.update(e, true, o));
  EXPECT_EQ(w.escape_periods(), 0);
  EXPECT_TRUE(w.update(0.97, true, o));  // 0.97 > 0.9 x 1.0, three steps later
  EXPECT_TRUE(w.escaping());
  EXPECT_EQ(w.escape_periods(), 0);
  EXPECT_FALSE(w.update(0.6, true, o));
  EXPECT_TRUE(w.escaping());
  EXPECT_EQ(w.escape_periods(), 1);
  EXPECT_FALSE(w.update(0.4, true, o));  // below 0.5 x 0.97: the escape ends
  EXPECT_FALSE(w.escaping());
  for (const double e : {0.4, 0.4, 0.4}) EXPECT_FALSE(w.update(e, true, o));  // a new window
  EXPECT_TRUE(w.update(0.4, true, o));
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(w.update(0.4, true, o));
  EXPECT_TRUE(w.escaping());
  EXPECT_FALSE(w.update(0.4, true, o));  // max_periods
  EXPECT_FALSE(w.escaping());
  for (const double e : {1.0, 0.99, 0.98}) EXPECT_FALSE(w.update(e, true, o));
  EXPECT_FALSE(w.update(0.8, true, o));    // fell by 20 %: progress
  EXPECT_FALSE(w.update(0.79, false, o));  // not pressed: the window starts again
  for (const double e : {0.79, 0.79}) EXPECT_FALSE(w.update(e, true, o));
  EXPECT_FALSE(w.update(0.79, true, o));
  EXPECT_TRUE(w.update(0.79, true, o));
  w.clear();
  EXPECT_FALSE(w.escaping());
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(w.update(1e-16, true, o));  // at its goal
}

// Section 5.3 from the paper's start, capped by evaluations, the clock standing still.
struct StallRun {
  vpc::ClosedLoopResult loop;
  vpc::StrategyCounters counters;
  long stuck = 0;
};
StallRun run_5_3(const vpc::VpcConfiguration& c, double duration) {
  TwoPr2Arms s(vpc::pr2_paper_q_star_5_3(), vpc::pr2_paper_q_init());
  vpc::VpcController controller(s.tasks, {}, c);
  controller.set_clock(vpc::test::still_clock(), vpc::test::still_clock());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  vpc::ClosedLoopOptions lo;
  lo.duration = duration;
  StallRun r;
  r.loop = vpc::run_closed_loop(controller, sim, lo);
  r.counters = controller.counters();
  r.stuck = std::count_if(r.loop.records.begin(), r.loop.records.end(),
                          [](const vpc::LoopRecord& rec) { return rec.stuck; });
  return r;
}

// The §5.3 file's problem (the paper's z*) with Nc free inputs. (With the default measured depth,
// Nc = 3 reaches the goal with no stall.)
vpc::VpcConfiguration defaults_with(int control_horizon) {
  vpc::VpcConfiguration c;
  c.problem = vpc::test::section5_options();
  c.problem.control_horizon = control_horizon;
  return c;
}

// The default loop converges on its own (the arms end at d_min, the error falling): no stall.
TEST(StallEscape, TheDefaultSectionFiveThreeLoopNeverStalls) {
  const StallRun r = run_5_3(vpc::VpcConfiguration{}, 25.0);
  expect_safe_loop(r.loop, vpc::VpcOptions{});
  EXPECT_TRUE(r.loop.converged) << r.loop.final_feature_error;
  EXPECT_EQ(r.counters.stalls, 0);
  EXPECT_EQ(r.stuck, 0);
}

class StallEscapeNc : public ::testing::TestWithParam<int> {};

// With Nc < Np the loop ends pressed at d_min with r_wrist_flex and l_elbow_flex at their limits
// and its error stopped at 4.3e-4; the stall is detected and escaped, and the loop converges,
// every constraint held in the simulator's ground truth.
TEST_P(StallEscapeNc, SectionFiveThreeWithABlockedHorizonStallsEscapesAndConverges) {
  const StallRun r = run_5_3(defaults_with(GetParam()), 40.0);
  expect_safe_loop(r.loop, defaults_with(GetParam()).problem);
  EXPECT_GE(r.counters.stalls, 1);
  EXPECT_GT(r.stuck, 0);
  EXPECT_LE(std::abs(r.counters.escape_steps - r.stuck), 1);  // the steps after a stuck one
  EXPECT_TRUE(r.loop.converged) << "Nc = " << GetParam() << ": final error "
                                << r.loop.final_feature_error << " after " << r.stuck
                                << " steps stuck";
}

INSTANTIATE_TEST_SUITE_P(ControlHorizons, StallEscapeNc, ::testing::Values(1, 2, 3, 4));

// The paper's literal problem (its cost alone, every row, the paper's segments) ends in the same
// stall; the escape frees it too.
TEST(StallEscape, ThePapersLiteralProblemStallsEscapesAndConverges) {
  const StallRun r = run_5_3(vpc::paper_exact(), 40.0);
  expect_safe_loop(r.loop, vpc::paper_exact().problem);
  EXPECT_GE(r.counters.stalls, 1);
  EXPECT_TRUE(r.loop.converged) << "final error " << r.loop.final_feature_error << " after "
                                << r.stuck << " steps stuck";
}

// Without the escape the same loop stays stuck: what the escape is for.
TEST(StallEscape, WithoutTheEscapeABlockedHorizonStaysStuck) {
  vpc::VpcConfiguration c = defaults_with(3);
  c.controller.stall_escape.reset();
  const StallRun r = run_5_3(c, 25.0);
  EXPECT_FALSE(r.loop.converged);
  EXPECT_GT(r.loop.final_feature_error, 4e-4);
  EXPECT_EQ(r.counters.stalls, 0);
  EXPECT_EQ(r.stuck, 0);
}

}  // namespace stall_escape
}  // namespace
