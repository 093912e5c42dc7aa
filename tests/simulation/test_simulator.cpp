// The ground-truth simulator: exact joint integration (eq. 2), true FK and projection (eq. 1, 3),
// seeded noise, moving targets, and its errors.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation/simulator.hpp>

#include "support/matrix_compare.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using vpc::Index;
using vpc::Vec3;
using vpc::VecX;
using vpc::test::pr2_arm;

// Four points 0.6-0.8 m in front of the camera of `model` at q.
std::vector<Vec3> points_in_front(const vpc::ArmModel<double>& model, const VecX& q) {
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, q, data);
  const std::vector<Vec3> cam = {
      {-0.1, -0.1, 0.6}, {0.1, -0.1, 0.7}, {0.1, 0.1, 0.8}, {-0.1, 0.1, 0.65}};
  std::vector<Vec3> out;
  for (const Vec3& p : cam) out.push_back(data.base_T_tip * p);
  return out;
}

const VecX kQr = (VecX(7) << -0.4, 0.3, -0.6, -1.1, 0.4, -0.9, 0.3).finished();
const VecX kQl = (VecX(7) << 0.4, 0.3, 0.6, -1.1, -0.4, -0.9, -0.3).finished();

vpc::Simulator two_arms(vpc::SimulatorOptions options = {}) {
  const auto r = pr2_arm("r"), l = pr2_arm("l");
  std::vector<vpc::SimulatedTarget> targets = {{points_in_front(r, kQr), {}},
                                               {points_in_front(l, kQl), {}}};
  vpc::Simulator sim({r, l}, targets, options);
  sim.reset({kQr, kQl});
  return sim;
}

// reset() and step() integrate the joints exactly and keep FK in sync.
TEST(Simulator, StepIntegratesJointsExactly) {
  vpc::Simulator sim = two_arms();
  EXPECT_EQ(sim.arms(), 2);
  EXPECT_EQ(sim.time(), 0.0);
  vpc::test::Random rng;
  VecX qr = kQr, ql = kQl;
  double t = 0;
  for (int k = 0; k < 10; ++k) {
    const VecX dr = rng.vector(7, -0.5, 0.5), dl = rng.vector(7, -0.5, 0.5);
    sim.step({dr, dl}, 0.05);
    qr += dr * 0.05;
    ql += dl * 0.05;
    t += 0.05;
  }
  EXPECT_MATRIX_NEAR(sim.q(0), qr, 1e-15);
  EXPECT_MATRIX_NEAR(sim.q(1), ql, 1e-15);
  EXPECT_NEAR(sim.time(), t, 1e-15);
  vpc::ArmData<double> data(sim.model(1));
  vpc::forward_kinematics(sim.model(1), ql, data);
  EXPECT_MATRIX_NEAR(sim.data(1).base_T_tip.matrix(), data.base_T_tip.matrix(), 0.0);
  sim.reset({kQr, kQl}, 2.0);
  EXPECT_EQ(sim.time(), 2.0);
  EXPECT_MATRIX_NEAR(sim.q(0), kQr, 0.0);
}

// measure() is the true projection of the points and the true depth.
TEST(Simulator, MeasureIsTheTrueProjection) {
  vpc::Simulator sim = two_arms();
  sim.step({VecX::Constant(7, 0.2), VecX::Constant(7, -0.1)}, 0.1);
  for (Index a = 0; a < 2; ++a) {
    const vpc::CameraMeasurement m = sim.measure(a);
    ASSERT_EQ(m.status, vpc::ProjectionStatus::Ok);
    ASSERT_EQ(m.s.size(), 8);
    ASSERT_EQ(m.z.size(), 4);
    const vpc::Pose cam_T_base = sim.data(a).base_T_tip.inverse();
    const std::vector<Vec3> pts = sim.target_points(a, sim.time());
    for (Index i = 0; i < 4; ++i) {
      const Vec3 c = cam_T_base * pts[static_cast<std::size_t>(i)];
      EXPECT_NEAR(m.s(2 * i), c.x() / c.z(), 1e-15);
      EXPECT_NEAR(m.s(2 * i + 1), c.y() / c.z(), 1e-15);
      EXPECT_NEAR(m.z(i), c.z(), 1e-15);
    }
  }
  // At the configuration the points were built from, the image is the constructed one.
  sim.reset({kQr, kQl});
  const vpc::CameraMeasurement m = sim.measure(0);
  EXPECT_NEAR(m.s(0), -0.1 / 0.6, 1e-12);
  EXPECT_NEAR(m.z(2), 0.8, 1e-12);
}

// Noise is Gaussian with the given std, reproducible from the seed and re-seeded by reset().
TEST(Simulator, NoiseIsSeededAndReproducible) {
  vpc::SimulatorOptions options;
  options.feature_noise_std = 1e-3;
  options.seed = 42;
  vpc::Simulator a = two_arms(options), b = two_arms(options);
  options.seed = 43;
  vpc::Simulator c = two_arms(options);
  vpc::Simulator exact = two_arms();
  const VecX truth = exact.measure(0).s;
  const VecX ma = a.measure(0).s, mb = b.measure(0).s, mc = c.measure(0).s;
  EXPECT_MATRIX_NEAR(ma, mb, 0.0);
  EXPECT_GT((ma - mc).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((ma - truth).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.measure(0).z, exact.measure(0).z);  // depths are noise-free
  // The empirical std over many draws.
  double sum2 = 0;
  int count = 0;
  for (int k = 0; k < 2000; ++k) {
    const VecX e = a.measure(1).s - exact.measure(1).s;
    sum2 += e.squaredNorm();
    count += static_cast<int>(e.size());
  }
  EXPECT_NEAR(std::sqrt(sum2 / count), 1e-3, 0.05e-3);
  // reset() re-seeds: the first draw repeats.
  a.reset({kQr, kQl});
  EXPECT_MATRIX_NEAR(a.measure(0).s, ma, 0.0);
}

// A moving target: base_p(t) = motion(t) * p, seen at the simulator's time.
TEST(Simulator, MovingTargetFollowsItsMotion) {
  const auto r = pr2_arm("r");
  const std::vector<Vec3> pts = points_in_front(r, kQr);
  vpc::SimulatedTarget target{pts, [](double t) {
                                vpc::Pose T = vpc::Pose::Identity();
                                T.translation() = Vec3(0.1 * t, 0.0, -0.05 * t);
                                return T;
                              }};
  vpc::Simulator sim({r}, {target});
  sim.reset({kQr});
  const std::vector<Vec3> at2 = sim.target_points(0, 2.0);
  EXPECT_MATRIX_NEAR(at2[1], pts[1] + Vec3(0.2, 0.0, -0.1), 1e-15);
  const VecX s0 = sim.measure(0).s;
  sim.step({VecX::Zero(7)}, 0.5);
  const vpc::CameraMeasurement m = sim.measure(0);
  EXPECT_GT((m.s - s0).cwiseAbs().maxCoeff(), 1e-3);  // the arm stood still, the target moved
  const Vec3 c = sim.data(0).base_T_tip.inverse() * (pts[0] + Vec3(0.05, 0.0, -0.025));
  EXPECT_NEAR(m.s(0), c.x() / c.z(), 1e-14);
  EXPECT_NEAR(m.z(0), c.z(), 1e-14);
}

// The next fruit: set_target() replaces one arm's target from the current time on, and refuses a
// target with no point or a non-finite one, leaving the old one.
TEST(Simulator, SetTargetReplacesOneArmsTarget) {
  vpc::Simulator sim = two_arms();
  const VecX s1 = sim.measure(1).s;
  const auto r = pr2_arm("r");
  std::vector<Vec3> next = points_in_front(r, kQr);
  for (Vec3& p : next) p += Vec3(0.0, 0.05, 0.0);
  const VecX before = sim.measure(0).s;
  sim.set_target(0, {next, {}});
  const vpc::CameraMeasurement m = sim.measure(0);
  const Vec3 c = sim.data(0).base_T_tip.inverse() * next[0];
  EXPECT_NEAR(m.s(0), c.x() / c.z(), 1e-14);
  EXPECT_GT((m.s - before).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_MATRIX_NEAR(sim.measure(1).s, s1, 0.0);  // the other arm's target is untouched
  EXPECT_THROW(sim.set_target(0, vpc::SimulatedTarget{}), vpc::InvalidArgument);
  std::vector<Vec3> bad = next;
  bad[1].x() = NAN;
  EXPECT_THROW(sim.set_target(0, {bad, {}}), vpc::InvalidArgument);
  EXPECT_THROW(sim.set_target(2, {next, {}}), vpc::InvalidArgument);
  EXPECT_NEAR(sim.measure(0).s(0), c.x() / c.z(), 1e-14);
}

// A point behind the camera gives a non-Ok status and NaN features for that point only.
TEST(Simulator, PointBehindCameraIsReported) {
  const auto r = pr2_arm("r");
  vpc::ArmData<double> data(r);
  vpc::forward_kinematics(r, kQr, data);
  std::vector<Vec3> pts = points_in_front(r, kQr);
  pts[2] = data.base_T_tip * Vec3(0.0, 0.0, -0.3);
  vpc::Simulator sim({r}, {vpc::SimulatedTarget{pts, {}}});
  sim.reset({kQr});
  const vpc::CameraMeasurement m = sim.measure(0);
  EXPECT_EQ(m.status, vpc::ProjectionStatus::BehindCamera);
  EXPECT_TRUE(std::isnan(m.s(4)) && std::isnan(m.s(5)));
  EXPECT_TRUE(m.s.head<4>().allFinite());
  EXPECT_NEAR(m.z(2), -0.3, 1e-12);
}

// Bad configuration throws vpc::InvalidArgument naming the arm and sizes.
TEST(Simulator, BadArgumentsThrow) {
  const auto r = pr2_arm("r"), l = pr2_arm("l");
  const vpc::SimulatedTarget t{points_in_front(r, kQr), {}};
  EXPECT_THROW(vpc::Simulator({r, l}, {t}), vpc::InvalidArgument);
  EXPECT_THROW(vpc::Simulator({}, {}), vpc::InvalidArgument);
  EXPECT_THROW(vpc::Simulator({r}, {vpc::SimulatedTarget{}}), vpc::InvalidArgument);
  vpc::SimulatorOptions bad;
  bad.feature_noise_std = -1.0;
  EXPECT_THROW(vpc::Simulator({r}, {t}, bad), vpc::InvalidArgument);

  vpc::Simulator sim = two_arms();
  try {
    sim.reset({kQr, VecX::Zero(6)});
    ADD_FAILURE() << "no throw";
  } catch (const vpc::InvalidArgument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("[vpc] Simulator::reset: "), std::string::npos) << msg;
    EXPECT_NE(msg.find("arms[1]: q0"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected size 7, got 6"), std::string::npos) << msg;
  }
  EXPECT_THROW(sim.reset({kQr}), vpc::InvalidArgument);
  EXPECT_THROW(sim.step({kQr, kQl}, 0.0), vpc::InvalidArgument);
  EXPECT_THROW(sim.step({kQr, VecX::Zero(3)}, 0.05), vpc::InvalidArgument);
  VecX nan_q = kQr;
  nan_q(2) = NAN;
  EXPECT_THROW(sim.step({nan_q, kQl}, 0.05), vpc::InvalidArgument);
  EXPECT_THROW(sim.measure(2), vpc::InvalidArgument);
  EXPECT_THROW(sim.q(-1), vpc::InvalidArgument);
  // A failed reset leaves the state untouched.
  EXPECT_MATRIX_NEAR(sim.q(0), kQr, 0.0);
}

}  // namespace
