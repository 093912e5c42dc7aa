// The controller when the cameras fail: occluded points are taken from the model's prediction,
// a jumping point is gated out as an outlier, a target lost for too long holds its arm; in each
// case every constraint holds in the simulator's ground truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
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

// Each NLopt run's evaluation cap, not wall time, so that a run takes the same path on any
// machine; the step budget is lifted, so that the runs end by their cap as the fault-free run's,
// and the targets static, so that a prediction is the model's alone.
vpc::ControllerOptions vision_fault_options() {
  vpc::ControllerOptions co;
  co.max_time_s = 30.0;
  co.max_step_evaluations = 1000000;
  co.target_motion.reset();
  co.solver.max_evaluations = 60;
  return co;
}

// What the camera of arm a delivers at period k, from the true measurement in m.
using VisionFaultCamera = std::function<void(std::size_t a, int k, vpc::ArmMeasurement& m)>;

// One closed-loop run: every step's result, the joints before it, and the ground truth.
struct VisionFaultRun {
  std::vector<vpc::StepResult> steps;
  std::vector<std::vector<vpc::VecX>> q;  // joints of every arm at each period
  bool converged = false;
  double time_to_converge = std::numeric_limits<double>::quiet_NaN();
  double min_joint_margin = std::numeric_limits<double>::infinity();
  double min_d_arms = std::numeric_limits<double>::infinity();
  double max_image_excess = -std::numeric_limits<double>::infinity();  // true |s| beyond bounds
  double max_dq = 0.0;
};

// Runs the controller against the simulator for `duration`, the camera faults applied to the
// true measurement; converged: every arm's true feature error <= 1e-4.
VisionFaultRun vision_fault_loop(const TwoPr2Arms& s,
                                 const vpc::ControllerOptions& co,
                                 const VisionFaultCamera& camera,
                                 double duration) {
  const vpc::VpcOptions o;
  vpc::VpcController controller(s.tasks, {}, o, co);
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  VisionFaultRun run;
  std::vector<vpc::ArmMeasurement> m(s.tasks.size());
  const int periods = static_cast<int>(std::lround(duration / o.dt));
  for (int k = 0; k <= periods; ++k) {
    double error = 0.0;
    run.q.emplace_back();
    for (std::size_t a = 0; a < m.size(); ++a) {
      const vpc::Index ai = static_cast<vpc::Index>(a);
      const vpc::CameraMeasurement cm = sim.measure(ai);
      error = std::max(error, (cm.s - s.tasks[a].s_star).cwiseAbs().maxCoeff());
      for (vpc::Index i = 0; i < cm.s.size(); ++i) {
        const double bound = i % 2 == 0 ? o.image_max(0) : o.image_max(1);
        run.max_image_excess = std::max(run.max_image_excess, std::abs(cm.s(i)) - bound);
      }
      const vpc::ArmModel<double>& model = sim.model(ai);
      for (vpc::Index i = 0; i < model.dof(); ++i) {
        if (model.is_continuous(i)) continue;
        run.min_joint_margin =
            std::min({run.min_joint_margin, sim.q(ai)(i) - model.lower_limits()(i),
                      model.upper_limits()(i) - sim.q(ai)(i)});
      }
      run.q.back().push_back(sim.q(ai));
      m[a] = {sim.q(ai), cm.s, cm.z};
      if (camera) camera(a, k, m[a]);
    }
    double d_arms = 0.0, d_obstacle = 0.0;
    vpc::true_distances(controller.problem().distance_set(), sim, &d_arms, &d_obstacle);
    run.min_d_arms = std::min(run.min_d_arms, d_arms);
    if (error <= 1e-4) {
      run.converged = true;
      run.time_to_converge = sim.time();
      break;
    }
    if (k == periods) break;
    run.steps.push_back(controller.step(m, sim.time()));
    for (const vpc::VecX& dq : run.steps.back().command) {
      run.max_dq = std::max(run.max_dq, dq.cwiseAbs().maxCoeff());
    }
    sim.step(run.steps.back().command, o.dt);
  }
  return run;
}

// Every constraint of the default options in the ground truth of a run.
void expect_vision_fault_run_safe(const VisionFaultRun& r) {
  const vpc::VpcOptions o;
  EXPECT_GE(r.min_joint_margin, -1e-9);
  EXPECT_GE(r.min_d_arms, o.d_min - 1e-6);
  EXPECT_LE(r.max_image_excess, 0.0);
  EXPECT_LE(r.max_dq, o.velocity_bound_first + 1e-9);
}

constexpr int kOcclusionStart = 20;  // 1 s: mid-approach (the fault-free run takes about 4 s)
constexpr int kOcclusionPeriods = 10;

bool occluded(int k) { return k >= kOcclusionStart && k < kOcclusionStart + kOcclusionPeriods; }

// Every point of arm 0's target hidden during the occlusion, the camera reporting it by the mask
// (the coordinates it gives are NaN, and ignored).
void hide_arm0_target(std::size_t a, int k, vpc::ArmMeasurement& m) {
  if (a != 0 || !occluded(k)) return;
  m.seen.assign(static_cast<std::size_t>(m.s.size() / 2), false);
  m.s.setConstant(std::nan(""));
}

// The same occlusion given as NaN coordinates without a mask: an invalid measurement.
void nan_arm0_target(std::size_t a, int k, vpc::ArmMeasurement& m) {
  if (a != 0 || !occluded(k)) return;
  m.s.setConstant(std::nan(""));
}

// The done-when test: arm 0's whole target hidden for 10 periods mid-approach. On prediction, the
// arms go on and reach their targets with every constraint held; given as NaN, every step of the
// occlusion is InvalidInput with a zero command and the arms stand still.
TEST(VisionFaults, ATargetOccludedForTenPeriodsIsStillReachedOnPrediction) {
  const TwoPr2Arms s;
  const VisionFaultRun clean = vision_fault_loop(s, vision_fault_options(), {}, 10.0);
  ASSERT_TRUE(clean.converged);
  ASSERT_GT(clean.time_to_converge, 2.0 * kOcclusionStart * 0.05);  // the occlusion is mid-way

  const VisionFaultRun hidden =
      vision_fault_loop(s, vision_fault_options(), hide_arm0_target, 10.0);
  EXPECT_TRUE(hidden.converged);
  expect_vision_fault_run_safe(hidden);
  ASSERT_GE(hidden.steps.size(), static_cast<std::size_t>(kOcclusionStart + kOcclusionPeriods));
  for (int k = kOcclusionStart; k < kOcclusionStart + kOcclusionPeriods; ++k) {
    const vpc::StepResult& r = hidden.steps[static_cast<std::size_t>(k)];
    EXPECT_EQ(r.predicted_points, 4) << "k = " << k;
    EXPECT_TRUE(r.on_prediction());
    EXPECT_EQ(r.held_arms, 0) << "k = " << k << ": " << r.message;
    EXPECT_EQ(r.source, vpc::CommandSource::Solution) << "k = " << k << ": " << r.message;
    EXPECT_GT(r.command[0].norm(), 1e-3) << "k = " << k;  // arm 0 keeps moving
  }
  EXPECT_FALSE(hidden.steps[kOcclusionStart - 1].on_prediction());
  EXPECT_FALSE(hidden.steps[kOcclusionStart + kOcclusionPeriods].on_prediction());
  // On an exact model the prediction is the truth: the run is the fault-free one.
  EXPECT_NEAR(hidden.time_to_converge, clean.time_to_converge, 0.05 + 1e-9);

  const VisionFaultRun stopped =
      vision_fault_loop(s, vision_fault_options(), nan_arm0_target, 10.0);
  ASSERT_GE(stopped.steps.size(), static_cast<std::size_t>(kOcclusionStart + kOcclusionPeriods));
  for (int k = kOcclusionStart; k < kOcclusionStart + kOcclusionPeriods; ++k) {
    const std::size_t i = static_cast<std::size_t>(k);
    const vpc::StepResult& r = stopped.steps[i];
    EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput) << "k = " << k;
    EXPECT_EQ(r.command[0].norm(), 0.0) << "k = " << k;
    EXPECT_EQ(r.command[1].norm(), 0.0) << "k = " << k;
    EXPECT_EQ((stopped.q[i + 1][0] - stopped.q[i][0]).norm(), 0.0) << "k = " << k;
  }
  EXPECT_TRUE(stopped.converged);
  expect_vision_fault_run_safe(stopped);
  EXPECT_GT(stopped.time_to_converge, hidden.time_to_converge + 0.2);
  std::printf(
      "[ figures  ] convergence: fault-free %.2f s, occluded on prediction %.2f s, "
      "occluded as NaN (stops) %.2f s\n",
      clean.time_to_converge, hidden.time_to_converge, stopped.time_to_converge);
}

// Two of four points hidden for 40 periods: the step mixes measured and predicted points.
TEST(VisionFaults, HalfATargetHiddenIsPredictedPointByPoint) {
  const TwoPr2Arms s;
  const auto hide_two = [](std::size_t a, int k, vpc::ArmMeasurement& m) {
    if (a != 1 || k < 10 || k >= 50) return;
    m.seen = {true, false, true, false};
    m.s(2) = m.s(3) = m.s(6) = m.s(7) = std::nan("");
  };
  const VisionFaultRun r = vision_fault_loop(s, vision_fault_options(), hide_two, 10.0);
  EXPECT_TRUE(r.converged);
  expect_vision_fault_run_safe(r);
  ASSERT_GT(r.steps.size(), 50u);
  for (std::size_t k = 10; k < 50; ++k) {
    EXPECT_EQ(r.steps[k].predicted_points, 2) << "k = " << k;
    EXPECT_EQ(r.steps[k].source, vpc::CommandSource::Solution) << r.steps[k].message;
  }
}

// One point of arm 0 jumps by 0.3 (normalised) for one period. With the gate it is an outlier:
// reported, replaced by its prediction, the command near that of the fault-free run. Without it,
// the jump enters the step and throws the command far off.
TEST(VisionFaults, ASingleOutlierJumpIsGatedAndReported) {
  const TwoPr2Arms s;
  constexpr int kJump = 15;
  const auto jump = [](std::size_t a, int k, vpc::ArmMeasurement& m) {
    if (a == 0 && k == kJump) m.s(4) += 0.3;
  };
  vpc::ControllerOptions gated = vision_fault_options();
  gated.outlier_gate = 0.05;
  const VisionFaultRun clean = vision_fault_loop(s, gated, {}, 10.0);
  const VisionFaultRun g = vision_fault_loop(s, gated, jump, 10.0);
  const VisionFaultRun raw = vision_fault_loop(s, vision_fault_options(), jump, 10.0);
  ASSERT_TRUE(clean.converged);
  EXPECT_TRUE(g.converged);
  expect_vision_fault_run_safe(g);
  ASSERT_GT(g.steps.size(), static_cast<std::size_t>(kJump));
  ASSERT_GT(raw.steps.size(), static_cast<std::size_t>(kJump));
  int outliers = 0;
  for (const vpc::StepResult& r : g.steps) outliers += r.outliers;
  EXPECT_EQ(outliers, 1);  // the fault-free periods pass the gate
  EXPECT_EQ(g.steps[kJump].outliers, 1);
  EXPECT_EQ(g.steps[kJump].predicted_points, 1);
  const double gated_change = (g.steps[kJump].command[0] - clean.steps[kJump].command[0]).norm();
  const double raw_change = (raw.steps[kJump].command[0] - clean.steps[kJump].command[0]).norm();
  // The prediction (desired depths) is not the truth: the gated command is near, not equal.
  EXPECT_GT(raw_change, 5.0 * gated_change);
  EXPECT_LE(g.time_to_converge, clean.time_to_converge + 1e-9);
  std::printf(
      "[ figures  ] command change at the jump: gated %.2e, ungated %.2e rad/s; "
      "convergence gated %.2f s, fault-free %.2f s\n",
      gated_change, raw_change, g.time_to_converge, clean.time_to_converge);
}

// A point whose measurement moves for good at step 15 (the detector locks on another blob, or
// the prediction went wrong): the gate rejects it for outlier_reacquire_periods = 4 periods, then
// takes it as measured again, so the outliers stop after 4 steps instead of lasting the run. It
// does so whatever max_lost_periods is, 0 included.
TEST(VisionFaults, APointGatedOutForLongerThanTheLimitIsReacquired) {
  const TwoPr2Arms s;
  constexpr int kShift = 15;
  const auto shift = [](std::size_t a, int k, vpc::ArmMeasurement& m) {
    if (a == 0 && k >= kShift) m.s(4) += 0.1;
  };
  vpc::ControllerOptions gated = vision_fault_options();
  gated.outlier_gate = 0.05;
  gated.outlier_reacquire_periods = 4;
  gated.max_lost_periods = 0;
  const VisionFaultRun g = vision_fault_loop(s, gated, shift, 3.0);
  expect_vision_fault_run_safe(g);
  ASSERT_GT(g.steps.size(), static_cast<std::size_t>(kShift + 10));
  int outliers = 0;
  for (const vpc::StepResult& r : g.steps) outliers += r.outliers;
  EXPECT_EQ(outliers, 4);
  for (int k = kShift; k < kShift + 4; ++k) EXPECT_EQ(g.steps[k].outliers, 1) << "step " << k;
  for (std::size_t k = kShift + 4; k < g.steps.size(); ++k) {
    EXPECT_EQ(g.steps[k].outliers, 0) << "step " << k;
  }
}

// Arm 0's target hidden for 8 periods with max_lost_periods = 3: three periods on prediction,
// then arm 0 holds (TargetLost, zero command) while arm 1 goes on; when the target is seen
// again arm 0 resumes and both converge.
TEST(VisionFaults, ATargetLostBeyondTheLimitHoldsItsArmAndTheOtherGoesOn) {
  const TwoPr2Arms s;
  vpc::ControllerOptions co = vision_fault_options();
  co.max_lost_periods = 3;
  const auto hide = [](std::size_t a, int k, vpc::ArmMeasurement& m) {
    if (a != 0 || k < 20 || k >= 28) return;
    m.seen.assign(4, false);
  };
  const VisionFaultRun r = vision_fault_loop(s, co, hide, 10.0);
  EXPECT_TRUE(r.converged);
  expect_vision_fault_run_safe(r);
  ASSERT_GT(r.steps.size(), 28u);
  for (std::size_t k = 20; k < 23; ++k) {
    EXPECT_NE(r.steps[k].status, vpc::StepStatus::TargetLost) << "k = " << k;
    EXPECT_EQ(r.steps[k].predicted_points, 4);
  }
  for (std::size_t k = 23; k < 28; ++k) {
    const vpc::StepResult& st = r.steps[k];
    EXPECT_EQ(st.status, vpc::StepStatus::TargetLost) << "k = " << k;
    EXPECT_EQ(st.held_arms, 1);
    EXPECT_EQ(st.held, (std::vector<bool>{true, false}));
    EXPECT_THAT(st.message, HasSubstr("arm 1"));
    EXPECT_THAT(st.message, HasSubstr("max_lost_periods"));
    EXPECT_EQ(st.command[0].norm(), 0.0) << "k = " << k;
    EXPECT_EQ((r.q[k + 1][0] - r.q[k][0]).norm(), 0.0) << "k = " << k;
    EXPECT_GT(st.command[1].norm(), 1e-3) << "k = " << k << ": arm 1 goes on";
  }
  EXPECT_NE(r.steps[28].status, vpc::StepStatus::TargetLost) << r.steps[28].message;
  EXPECT_EQ(r.steps[28].held, (std::vector<bool>{false, false}));
  EXPECT_STREQ(vpc::to_string(vpc::StepStatus::TargetLost), "target lost");
}

// Without a prediction (the first step) an unseen point cannot be filled in: that arm holds.
TEST(VisionFaults, AnUnseenPointWithoutAPredictionHoldsItsArm) {
  const TwoPr2Arms s;
  vpc::VpcController controller(s.tasks, {}, vpc::VpcOptions{}, vision_fault_options());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  m[1].seen = {true, true, false, true};
  const vpc::StepResult r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::TargetLost) << r.message;
  EXPECT_THAT(r.message, HasSubstr("arm 2"));
  EXPECT_EQ(r.held, (std::vector<bool>{false, true}));
  EXPECT_THAT(r.message, HasSubstr("no prediction"));
  EXPECT_EQ(r.command[1].norm(), 0.0);
  EXPECT_GT(r.command[0].norm(), 1e-3);
}

TEST(VisionFaults, OptionsAndMasksAreValidated) {
  const TwoPr2Arms s;
  const auto rejects = [&](const vpc::ControllerOptions& co, const std::string& field) {
    try {
      vpc::VpcController c(s.tasks, {}, vpc::VpcOptions{}, co);
      ADD_FAILURE() << "accepted " << field;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_THAT(e.what(), HasSubstr(field));
    }
  };
  vpc::ControllerOptions co;
  co.max_lost_periods = -1;
  rejects(co, "max_lost_periods = -1");
  for (const double gate : {0.0, -0.1, std::nan(""), HUGE_VAL}) {
    co = vpc::ControllerOptions{};
    co.outlier_gate = gate;
    rejects(co, "outlier_gate");
  }
  co = vpc::ControllerOptions{};
  co.outlier_reacquire_periods = 0;
  co.outlier_gate = 0.1;
  rejects(co, "outlier_reacquire_periods = 0; expected >= 1");
  co.outlier_reacquire_periods = 5;
  co.outlier_gate.reset();
  rejects(co, "outlier_reacquire_periods = 5 has no effect without outlier_gate");
  co = vpc::ControllerOptions{};
  co.max_lost_periods = 0;
  co.outlier_gate = 0.1;
  EXPECT_NO_THROW(vpc::VpcController(s.tasks, {}, vpc::VpcOptions{}, co));

  vpc::VpcController controller(s.tasks, {}, vpc::VpcOptions{}, vision_fault_options());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  m[0].seen = {true, false, true};
  vpc::StepResult r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("arm 1: seen has 3 values; expected 4"));
  EXPECT_EQ(r.command[0].norm() + r.command[1].norm(), 0.0);
  // A seen point must be finite; an unseen one may hold anything.
  m[0].seen = {true, false, true, true};
  m[0].s(2) = std::nan("");
  EXPECT_NE(controller.step(m, 0.0).status, vpc::StepStatus::InvalidInput);
  m[0].s(0) = std::nan("");
  r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("s[0]"));

  // IBVS has no prediction: it needs every point.
  vpc::IbvsController ibvs(s.tasks);
  m[0].s(0) = 0.0;
  r = ibvs.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("seen[1] = false"));
}

// Latency: the camera delivers each measurement `delay` periods late. With its capture time the
// controller brings it forward with the commands applied since; without, it takes it as now.
VisionFaultRun vision_fault_delayed_loop(const TwoPr2Arms& s, int delay, bool stamped) {
  std::vector<std::vector<vpc::VecX>> seen_s(2), seen_z(2);
  const double dt = vpc::VpcOptions{}.dt;
  const auto late = [&, delay, stamped, dt](std::size_t a, int k, vpc::ArmMeasurement& m) {
    seen_s[a].push_back(m.s);
    seen_z[a].push_back(m.z);
    const int c = std::max(0, k - delay);
    m.s = seen_s[a][static_cast<std::size_t>(c)];
    m.z = seen_z[a][static_cast<std::size_t>(c)];
    if (stamped) m.captured_at = c * dt;
  };
  return vision_fault_loop(s, vision_fault_options(), late, 12.0);
}

TEST(VisionFaults, ALateMeasurementIsBroughtForwardToTheStepTime) {
  const TwoPr2Arms s;
  const VisionFaultRun clean = vision_fault_loop(s, vision_fault_options(), {}, 12.0);
  ASSERT_TRUE(clean.converged);
  for (const int delay : {1, 2}) {
    SCOPED_TRACE("delay " + std::to_string(delay));
    const VisionFaultRun stamped = vision_fault_delayed_loop(s, delay, true);
    const VisionFaultRun raw = vision_fault_delayed_loop(s, delay, false);
    EXPECT_TRUE(stamped.converged);
    expect_vision_fault_run_safe(stamped);
    for (const vpc::StepResult& r : stamped.steps) {
      ASSERT_NE(r.status, vpc::StepStatus::InvalidInput) << r.message;
    }
    const double raw_time = raw.converged ? raw.time_to_converge : HUGE_VAL;
    EXPECT_LE(std::abs(stamped.time_to_converge - clean.time_to_converge),
              std::abs(raw_time - clean.time_to_converge) + 1e-9);
    std::printf(
        "[ figures  ] delay %d periods: convergence compensated %.2f s, uncompensated "
        "%.2f s (converged %d), no delay %.2f s\n",
        delay, stamped.time_to_converge, raw.time_to_converge, raw.converged ? 1 : 0,
        clean.time_to_converge);
  }
  // A step with an invalid measurement (NaN joints) between late ones: its zero command is
  // kept, and the next late measurement, captured before it, is still brought forward.
  {
    vpc::VpcController c(s.tasks, {}, vpc::VpcOptions{}, vision_fault_options());
    vpc::Simulator sim(s.models, s.targets);
    sim.reset(s.q0);
    const double dt = c.dt();
    std::vector<std::vector<vpc::ArmMeasurement>> captured;
    for (int k = 0; k < 6; ++k) {
      captured.push_back(s.measure(sim));
      std::vector<vpc::ArmMeasurement> m = captured[static_cast<std::size_t>(std::max(0, k - 2))];
      for (std::size_t a = 0; a < 2; ++a) {
        m[a].q = sim.q(static_cast<vpc::Index>(a));
        m[a].captured_at = std::max(0, k - 2) * dt;
      }
      if (k == 3) m[0].q(0) = std::nan("");
      const vpc::StepResult r = c.step(m, k * dt);
      if (k == 3) {
        EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
      } else {
        EXPECT_NE(r.status, vpc::StepStatus::InvalidInput) << "k = " << k << ": " << r.message;
      }
      sim.step(r.command, dt);
    }
  }
  // A capture in the future, or older than the commands kept, is invalid.
  vpc::VpcController controller(s.tasks, {}, vpc::VpcOptions{}, vision_fault_options());
  vpc::Simulator sim(s.models, s.targets);
  sim.reset(s.q0);
  std::vector<vpc::ArmMeasurement> m = s.measure(sim);
  m[1].captured_at = 0.01;
  vpc::StepResult r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("arm 2: captured_at = 0.01"));
  m[1].captured_at = -1.0;
  r = controller.step(m, 0.0);
  EXPECT_EQ(r.status, vpc::StepStatus::InvalidInput);
  EXPECT_THAT(r.message, HasSubstr("captured_at"));
}

}  // namespace
