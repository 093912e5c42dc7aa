// The iteration time a solver keeps back from its budget (detail::IterationEstimate): how it
// scales with the rows, how skips wear it down, and where they stop.
#include <gtest/gtest.h>

#include <vpc/detail/iteration_estimate.hpp>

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

// Skips halve the last measurement, but stop at the lower median of the recent ones: a run of
// skips (steps whose time left is short) does not wear the estimate away to nothing.
TEST(IterationEstimate, SkipsHalveAStretchedMeasurementDownToTheRecentMedianAndNoFurther) {
  IterationEstimate e(2);
  for (int i = 0; i < 5; ++i) e.measure(1e-3, 1);
  e.measure(8e-3, 1);  // stretched by the machine's load
  EXPECT_DOUBLE_EQ(e.seconds(), 8e-3);
  e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 4e-3);
  e.skip();
  e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);
  for (int i = 0; i < 20; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);
  EXPECT_DOUBLE_EQ(e.seconds(6), 2e-3);  // the floor scales with the rows as well
}

// The floor is the lower median of the last IterationEstimate::kWindow measurements: stretched
// ones up to half the window do not raise it, and older measurements leave it.
TEST(IterationEstimate, TheFloorIsTheLowerMedianOfTheLastWindow) {
  IterationEstimate e(2);
  e.measure(1e-3, 1);
  e.measure(9e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);  // of two, the lower
  for (std::size_t i = 0; i < IterationEstimate::kWindow; ++i) e.measure(2e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 2e-3);  // the 1 ms and 9 ms ones left the window
  for (std::size_t i = 0; i < IterationEstimate::kWindow / 2; ++i) e.measure(7e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 2e-3);  // half the window stretched: the lower median holds
  e.measure(7e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 7e-3);  // most of it: the iteration is that long now
}

// A measurement of more rows scales down to fewer rows only as far as the rows it had: in the
// floor each measurement keeps its own rows.
TEST(IterationEstimate, EachMeasurementInTheFloorKeepsItsOwnRows) {
  IterationEstimate e(2);
  e.measure(2e-3, 6);  // 10 rows in the subproblem
  e.measure(1e-3, 1);  // 5 rows
  e.measure(1e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(1), 1e-3);  // scaled to 1 row: 2, 1, 1 ms
  EXPECT_DOUBLE_EQ(e.seconds(6), 2e-3);  // scaled to 6 rows: 2, 2, 2 ms
  EXPECT_DOUBLE_EQ(e.seconds(16), 4e-3);
}

// An assumed value stands for a measurement until the first one, which replaces it whole: it
// is not a floor for the measured ones.
TEST(IterationEstimate, AnAssumedValueCountsUntilTheFirstMeasurementReplacesIt) {
  IterationEstimate e(2);
  e.assume(0.0, 1);
  EXPECT_FALSE(e.known());
  e.assume(5e-3, 1);
  EXPECT_TRUE(e.known());
  EXPECT_DOUBLE_EQ(e.seconds(), 5e-3);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 5e-3);  // skips do not wear an assumed value away either
  e.assume(1.0, 1);
  EXPECT_DOUBLE_EQ(e.seconds(), 5e-3);  // one is known already
  e.measure(1e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);
  e.measure(3e-3, 1);
  for (int i = 0; i < 30; ++i) e.skip();
  EXPECT_DOUBLE_EQ(e.seconds(), 1e-3);  // the window holds 1 and 3 ms, not the assumed 5
}

}  // namespace iteration_estimate
}  // namespace
