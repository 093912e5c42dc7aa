// The tracker (perception/tracker.hpp) alone: the measured state it gives the problem, the
// features it expects at the next step, and the drift estimate, on the two PR2 arms of §5.2.
#include <optional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "support/pr2_setup.hpp"

namespace {

using ::testing::HasSubstr;
using vpc::test::TwoPr2Arms;

// The arms at their start, measured by the simulator (every point seen, captured now).
struct TrackerScene {
  TwoPr2Arms scene;
  vpc::Simulator sim{scene.models, scene.targets};
  std::vector<vpc::ArmMeasurement> m;

  explicit TrackerScene(vpc::DepthPolicy depth = vpc::VpcOptions{}.depth) {
    sim.reset(scene.q0);
    m = scene.measure(sim);
    options.depth = depth;
  }
  vpc::VpcOptions options;
};

vpc::StepResult fresh_result(const vpc::VpcProblem& p) {
  vpc::StepResult res;
  res.held.assign(static_cast<std::size_t>(p.arms()), false);
  res.command.resize(static_cast<std::size_t>(p.arms()));
  for (vpc::Index a = 0; a < p.arms(); ++a) {
    res.command[static_cast<std::size_t>(a)].setZero(p.task(a).model.dof());
  }
  res.plan.setZero(p.variables());
  return res;
}

TEST(Tracker, PrepareGivesTheMeasuredStateAndTheDesiredDepth) {
  TrackerScene t(vpc::DepthPolicy::Desired);
  t.m[0].z *= 2.0;  // a measured depth the desired-depth policy must not use
  vpc::VpcProblem p(t.scene.tasks, {}, t.options);
  vpc::detail::Tracker tracker(p, {});
  vpc::StepResult res = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, t.m, 0.0, res)) << res.message;
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_EQ(tracker.q()[a], t.m[a].q);
    EXPECT_EQ(tracker.s()[a], t.m[a].s);
    EXPECT_EQ(tracker.z()[a], p.task(static_cast<vpc::Index>(a)).z_star);
  }
  EXPECT_EQ(res.predicted_points, 0);
  EXPECT_EQ(res.held_arms, 0);
}

TEST(Tracker, RealDepthTakesTheMeasuredDepthOfSeenPoints) {
  TrackerScene t(vpc::DepthPolicy::Real);
  vpc::VpcProblem p(t.scene.tasks, {}, t.options);
  vpc::detail::Tracker tracker(p, {});
  vpc::StepResult res = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, t.m, 0.0, res)) << res.message;
  EXPECT_EQ(tracker.z()[1], t.m[1].z);
}

TEST(Tracker, AnUnseenPointTakesTheFeatureTheLastPlanPredicted) {
  TrackerScene t;
  vpc::VpcProblem p(t.scene.tasks, {}, t.options);
  vpc::detail::Tracker tracker(p, {});
  vpc::StepResult res = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, t.m, 0.0, res)) << res.message;
  p.set_state(tracker.q(), tracker.s(), tracker.z(), 0.0);
  tracker.observe(p, res, 0.0);  // a zero plan: the points stay where they are
  ASSERT_TRUE(tracker.expected_valid());

  std::vector<vpc::ArmMeasurement> next = t.m;
  next[0].seen.assign(static_cast<std::size_t>(next[0].s.size() / 2), true);
  next[0].seen[1] = false;
  next[0].s.segment<2>(2).setConstant(7.0);  // ignored: the point is not seen
  vpc::StepResult res2 = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, next, p.options().dt, res2)) << res2.message;
  EXPECT_EQ(res2.predicted_points, 1);
  EXPECT_NEAR((tracker.s()[0].segment<2>(2) - t.m[0].s.segment<2>(2)).norm(), 0.0, 1e-12);
}

TEST(Tracker, AnInvalidMeasurementIsRefusedAndForgetsTheExpectedFeatures) {
  TrackerScene t;
  vpc::VpcProblem p(t.scene.tasks, {}, t.options);
  vpc::detail::Tracker tracker(p, {});
  vpc::StepResult res = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, t.m, 0.0, res));
  p.set_state(tracker.q(), tracker.s(), tracker.z(), 0.0);
  tracker.observe(p, res, 0.0);
  ASSERT_TRUE(tracker.expected_valid());
  std::vector<vpc::ArmMeasurement> bad = t.m;
  bad[1].q.resize(3);
  vpc::StepResult res2 = fresh_result(p);
  EXPECT_FALSE(tracker.prepare(p, bad, p.options().dt, res2));
  EXPECT_THAT(res2.message, HasSubstr("arm 2"));
  EXPECT_FALSE(tracker.expected_valid());
}

TEST(Tracker, TheDriftIsTheGainTimesTheUnpredictedMotionPerPeriod) {
  TrackerScene t;
  vpc::VpcProblem p(t.scene.tasks, {}, t.options);
  const double gain = 0.5;
  vpc::detail::Tracker tracker(p, {std::nullopt, 10, 10, gain});
  vpc::StepResult res = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, t.m, 0.0, res));
  p.set_state(tracker.q(), tracker.s(), tracker.z(), 0.0);
  tracker.estimate_motion(p, 0.0);  // no prediction yet: no drift
  EXPECT_EQ(p.feature_drift(0).norm(), 0.0);
  tracker.plan_made();
  tracker.observe(p, res, 0.0);

  const double dt = p.options().dt;
  std::vector<vpc::ArmMeasurement> next = t.m;
  next[0].s.array() += 1e-3;  // the target moved; the zero plan predicted no motion
  vpc::StepResult res2 = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, next, dt, res2));
  p.set_state(tracker.q(), tracker.s(), tracker.z(), dt);
  tracker.estimate_motion(p, dt);
  EXPECT_NEAR((p.feature_drift(0).array() - gain / dt * 1e-3).abs().maxCoeff(), 0.0, 1e-12);
  EXPECT_NEAR(p.feature_drift(1).norm(), 0.0, 1e-12);
  EXPECT_FALSE(tracker.expected_valid());  // spent

  tracker.new_target(0);  // a new target: its drift restarts at zero
  EXPECT_TRUE(tracker.fresh(0));
  tracker.observe(p, res2, dt);
  vpc::StepResult res3 = fresh_result(p);
  ASSERT_TRUE(tracker.prepare(p, next, 2 * dt, res3));
  p.set_state(tracker.q(), tracker.s(), tracker.z(), 2 * dt);
  tracker.estimate_motion(p, 2 * dt);
  EXPECT_EQ(p.feature_drift(0).norm(), 0.0);
}

}  // namespace
