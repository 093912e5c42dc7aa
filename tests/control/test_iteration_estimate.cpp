// The iteration time a solver keeps back from its budget (detail::IterationEstimate): how it
// scales with the rows, why stretched measurements do not raise it, and how an assumed one
// wears away.
#include <gtest/gtest.h>

#include <vpc/solver/iteration_estimate.hpp>

namespace {
namespace iteration_estimate {

using vpc::detail::IterationEstimate;

// n = 2 variables: 4 bound rows in SLSQP's subproblem.
TEST(IterationEstimate, ScalesUpWithTheSubproblemsRowsAndNeverDown) {
  IterationEstimate e(2);
  EXPECT_FALSE(e.known());
  EXPECT_EQ(e.seconds(10), 0.0);
  e.measure(1e-3, 1);  // 1 + 4 rows
  EXPECT_TRUE(e.known());
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);
  EXPECT_DOUBLE_EQ(e.seconds(0), 1e-3);
  EXPECT_DOUBLE_EQ(e.seconds(6), 2e-3);  // 6 + 4 rows
}

// The estimate is the lower median of the last IterationEstimate::kWindow measurements: stretched
// ones up to half the window (the machine's load, a test clock that jumped) do not raise it, and
// a run of skips (steps whose time left is short) does not wear it away; most of the window
// stretched, the iteration is that long now; older measurements leave the window.
TEST(IterationEstimate, TheEstimateIsTheLowerMedianOfTheLastWindow) {
  IterationEstimate e(2);
  e.measure(1e-3, 1);
  e.measure(9e-3, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);  // of two, the lower
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);
  for (std::size_t i = 0; i < IterationEstimate::kWindow; ++i) e.measure(2e-3, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 2e-3);  // the 1 ms and 9 ms ones left the window
  for (std::size_t i = 0; i < IterationEstimate::kWindow / 2; ++i) e.measure(1.0, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 2e-3);  // half the window stretched: the lower median holds
  e.measure(7e-3, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 7e-3);     // most of it: the iteration is that long now
  EXPECT_DOUBLE_EQ(e.seconds(6), 1.4e-2);  // and it scales with the rows as well
}

// A measurement of more rows scales down to fewer rows only as far as the rows it had: each
// measurement of the window keeps its own rows.
TEST(IterationEstimate, EachMeasurementInTheWindowKeepsItsOwnRows) {
  IterationEstimate e(2);
  e.measure(2e-3, 6);  // 10 rows in the subproblem
  e.measure(1e-3, 1);  // 5 rows
  e.measure(1e-3, 1);
  EXPECT_DOUBLE_EQ(e.seconds(1), 1e-3);  // scaled to 1 row: 2, 1, 1 ms
  EXPECT_DOUBLE_EQ(e.seconds(6), 2e-3);  // scaled to 6 rows: 2, 2, 2 ms
  EXPECT_DOUBLE_EQ(e.seconds(16), 4e-3);
}

// An assumed value stands for a measurement until the first one replaces it, and skips halve it
// to nothing, so that a guess too long for the time left (one scaled from an iteration the
// machine's load stretched) delays the first run and never keeps it from starting (issue 35: the
// whole problem's assumed iteration had locked it out of a loaded section 5.3 for good).
TEST(IterationEstimate, AnAssumedValueCountsUntilTheFirstMeasurementAndSkipsWearItAway) {
  IterationEstimate e(2);
  e.assume(0.0, 1);
  EXPECT_FALSE(e.known());
  e.assume(5e-3, 1);
  EXPECT_TRUE(e.known());
  EXPECT_DOUBLE_EQ(e.seconds(), 5e-3);
  EXPECT_DOUBLE_EQ(e.seconds(6), 1e-2);
  e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 2.5e-3);
  e.assume(1.0, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 2.5e-3);  // one is known already
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_LT(e.seconds(), 1e-11);
  e.measure(1e-3, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);
  e.measure(3e-3, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);  // the window holds 1 and 3 ms, not the assumed 5
}

}  // namespace iteration_estimate
}  // namespace
