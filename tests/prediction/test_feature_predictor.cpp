// The feature predictors (paper eq. 2-9): identities, exactness of the global model against the
// ground-truth simulator, order of accuracy of the local models, exact sensitivities against
// central differences, error handling, and no allocation in predict().

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/kinematics/camera_twist_derivative.hpp>
#include <vpc/prediction/feature_predictor.hpp>
#include <vpc/simulation/simulator.hpp>

#include "support/allocation_counter.hpp"
#include "support/matrix_compare.hpp"
#include "support/num_diff.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

using vpc::test::pr2_arm;

using vpc::DepthPolicy;
using vpc::Index;
using vpc::PredictionModel;
using vpc::PredictionStatus;
using vpc::VecX;

const std::string kModels = VPC_MODELS_DIR;

constexpr PredictionModel kModelsList[] = {PredictionModel::Global, PredictionModel::LocalEuler,
                                           PredictionModel::LocalRK4};
constexpr DepthPolicy kDepths[] = {DepthPolicy::Real, DepthPolicy::Desired};

std::string name(PredictionModel m, DepthPolicy d) {
  return std::string(vpc::to_string(m)) + "/" + vpc::to_string(d);
}

// A camera state and a target of points in front of it, with a control sequence.
struct Scenario {
  VecX q0, s0, z0, z_star, dq;
  std::vector<vpc::Vec3> base_points;
};

Scenario make_scenario(const vpc::ArmModel<double>& model,
                       vpc::test::Random& rng,
                       Index points,
                       Index horizon,
                       double dq_max,
                       double z_min = 0.5,
                       double z_max = 1.0) {
  Scenario sc;
  const Index n = model.dof();
  sc.q0 = rng.vector(n, -1.2, 1.2);
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, sc.q0, data);
  sc.s0.resize(2 * points);
  sc.z0.resize(points);
  sc.z_star.resize(points);
  for (Index p = 0; p < points; ++p) {
    const double X = rng.uniform(-0.3, 0.3), Y = rng.uniform(-0.3, 0.3);
    const double z = rng.uniform(z_min, z_max);
    sc.s0.segment<2>(2 * p) << X, Y;
    sc.z0(p) = z;
    sc.z_star(p) = z * rng.uniform(0.8, 1.2);
    sc.base_points.push_back(data.base_T_tip * vpc::Vec3(X * z, Y * z, z));
  }
  sc.dq = rng.vector(n * horizon, -dq_max, dq_max);
  return sc;
}

vpc::Simulator make_simulator(const vpc::ArmModel<double>& model, const Scenario& sc) {
  vpc::Simulator sim({model}, {vpc::SimulatedTarget{sc.base_points, {}}});
  sim.reset({sc.q0});
  return sim;
}

// Truth at each step of the sequence dq (step-major), by the simulator.
VecX truth_features(const vpc::ArmModel<double>& model,
                    const Scenario& sc,
                    const VecX& dq,
                    double dt,
                    VecX* depths = nullptr,
                    double* min_depth = nullptr,
                    double* max_feature = nullptr) {
  vpc::Simulator sim = make_simulator(model, sc);
  const Index n = model.dof(), np = dq.size() / n, N = sc.z0.size();
  VecX out(2 * N * np);
  if (depths != nullptr) depths->resize(N * np);
  double zmin = INFINITY, smax = 0;
  for (Index j = 0; j < np; ++j) {
    sim.step({dq.segment(j * n, n)}, dt);
    const vpc::CameraMeasurement m = sim.measure(0);
    out.segment(2 * N * j, 2 * N) = m.s;
    if (depths != nullptr) depths->segment(N * j, N) = m.z;
    zmin = std::min(zmin, m.z.minCoeff());
    smax = std::max(smax, m.s.cwiseAbs().maxCoeff());
  }
  if (min_depth != nullptr) *min_depth = zmin;
  if (max_feature != nullptr) *max_feature = smax;
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(FeaturePredictor, ToStringNamesEveryEnumerator) {
  EXPECT_STREQ(vpc::to_string(PredictionModel::Global), "Global");
  EXPECT_STREQ(vpc::to_string(PredictionModel::LocalEuler), "LocalEuler");
  EXPECT_STREQ(vpc::to_string(PredictionModel::LocalRK4), "LocalRK4");
  EXPECT_STREQ(vpc::to_string(DepthPolicy::Real), "Real");
  EXPECT_STREQ(vpc::to_string(DepthPolicy::Desired), "Desired");
  EXPECT_STREQ(vpc::to_string(PredictionStatus::Ok), "ok");
  EXPECT_NE(std::string(vpc::to_string(PredictionStatus::PointBehindCamera)).find("behind"),
            std::string::npos);
}

// The twist derivative d(J(q) u)/dq against central differences, on the PR2 and on a
// revolute-prismatic arm; J against camera_jacobian().
TEST(CameraTwistDerivative, MatchesNumericalDerivative) {
  const std::vector<vpc::ArmModel<double>> models = {
      pr2_arm("r"), pr2_arm("l"),
      vpc::ArmModel<double>::from_urdf_file(kModels + "/planar_prismatic.urdf", "base",
                                            "camera_optical_frame")};
  vpc::test::Random rng;
  for (const auto& model : models) {
    const Index n = model.dof();
    vpc::ArmData<double> data(model);
    for (int trial = 0; trial < 20; ++trial) {
      const VecX q = rng.vector(n, -2, 2);
      const VecX u = rng.vector(n, -1, 1);
      vpc::forward_kinematics(model, q, data);
      vpc::Vec6 T;
      vpc::Mat6X J(6, n), D(6, n), J_ref;
      vpc::detail::camera_twist_derivative(model, data, u, T, &J, &D);
      vpc::camera_jacobian(model, data, J_ref);
      EXPECT_MATRIX_NEAR(J, J_ref, 1e-14);
      EXPECT_MATRIX_NEAR(T, J_ref * u, 1e-14);
      const auto twist = [&](const VecX& qq) {
        vpc::ArmData<double> d(model);
        vpc::forward_kinematics(model, qq, d);
        vpc::Vec6 t;
        vpc::detail::camera_twist_derivative<double>(model, d, u, t, nullptr, nullptr);
        return VecX(t);
      };
      EXPECT_MATRIX_NEAR(D, vpc::test::numerical_jacobian(twist, q, 1e-6), 1e-8);
    }
  }
}

// Every combination runs, stays finite, and Q(k+j) follows eq. (2).
TEST(FeaturePredictor, AllCombinationsRunWithConsistentSizes) {
  const auto model = pr2_arm("r");
  vpc::test::Random rng;
  const Index N = 4, np = 5;
  vpc::FeaturePredictor<double> pred(model, N, np);
  EXPECT_EQ(pred.points(), N);
  EXPECT_EQ(pred.horizon(), np);
  EXPECT_EQ(pred.dof(), 7);
  const Scenario sc = make_scenario(model, rng, N, np, 0.3);
  VecX q_expected(7 * np);
  VecX q = sc.q0;
  for (Index j = 0; j < np; ++j) {
    q += 0.05 * sc.dq.segment(7 * j, 7);
    q_expected.segment(7 * j, 7) = q;
  }
  for (PredictionModel m : kModelsList) {
    for (DepthPolicy d : kDepths) {
      SCOPED_TRACE(name(m, d));
      EXPECT_EQ(pred.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, 0.05, true),
                PredictionStatus::Ok);
      EXPECT_EQ(pred.features().size(), 2 * N * np);
      EXPECT_EQ(pred.depths().size(), N * np);
      EXPECT_EQ(pred.jacobian().rows(), 2 * N * np);
      EXPECT_EQ(pred.jacobian().cols(), 7 * np);
      EXPECT_TRUE(pred.features().allFinite());
      EXPECT_TRUE(pred.jacobian().allFinite());
      EXPECT_MATRIX_NEAR(pred.joints(), q_expected, 1e-15);
      if (m != PredictionModel::Global && d == DepthPolicy::Desired) {
        for (Index j = 0; j < np; ++j) {
          EXPECT_MATRIX_NEAR(pred.depths().segment(N * j, N), sc.z_star, 0.0);
        }
      }
    }
  }
}

// With zero input every model is the identity (features and depths).
TEST(FeaturePredictor, ZeroInputIsIdentity) {
  const auto model = pr2_arm("l");
  vpc::test::Random rng;
  const Index N = 4, np = 5;
  vpc::FeaturePredictor<double> pred(model, N, np);
  const Scenario sc = make_scenario(model, rng, N, np, 0.0);
  for (PredictionModel m : kModelsList) {
    for (DepthPolicy d : kDepths) {
      SCOPED_TRACE(name(m, d));
      ASSERT_EQ(pred.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, VecX::Zero(7 * np), 0.05, false),
                PredictionStatus::Ok);
      const VecX& z = d == DepthPolicy::Real ? sc.z0 : sc.z_star;
      for (Index j = 0; j < np; ++j) {
        EXPECT_MATRIX_NEAR(pred.features().segment(2 * N * j, 2 * N), sc.s0, 1e-14);
        EXPECT_MATRIX_NEAR(pred.depths().segment(N * j, N), z, 1e-14);
        EXPECT_MATRIX_NEAR(pred.joints().segment(7 * j, 7), sc.q0, 0.0);
      }
    }
  }
}

// With the real depth the global model is exact: it equals the simulator's truth to rounding.
TEST(FeaturePredictor, GlobalRealDepthEqualsSimulatorTruth) {
  vpc::test::Random rng;
  for (const std::string side : {"r", "l"}) {
    const auto model = pr2_arm(side);
    const Index N = 4, np = 5;
    vpc::FeaturePredictor<double> pred(model, N, np);
    for (int trial = 0; trial < vpc::test::test_trials(20); ++trial) {
      const Scenario sc = make_scenario(model, rng, N, np, 0.5);
      VecX z_truth;
      double z_min = 0;
      const VecX truth = truth_features(model, sc, sc.dq, 0.05, &z_truth, &z_min);
      if (!(z_min > 0.05)) continue;
      ASSERT_EQ(pred.predict(PredictionModel::Global, DepthPolicy::Real, sc.s0, sc.z0, sc.z_star,
                             sc.q0, sc.dq, 0.05, false),
                PredictionStatus::Ok);
      EXPECT_MATRIX_NEAR(pred.features(), truth, 1e-12);
      EXPECT_MATRIX_NEAR(pred.depths(), z_truth, 1e-12);
    }
  }
}

// Order of accuracy against the truth, 0.25 s ahead with h then h/2: RK4 error / 16, Euler / 2.
TEST(FeaturePredictor, LocalModelsHaveTheirOrderOfAccuracy) {
  const auto model = pr2_arm("r");
  vpc::test::Random rng;
  const Index N = 4;
  const double horizon_time = 0.25, h = 0.05;
  const Index np = 5;
  vpc::FeaturePredictor<double> coarse(model, N, np), fine(model, N, 2 * np);
  std::vector<double> ratio_rk4, ratio_euler;
  std::vector<double> err_rk4_h, err_euler_h;
  const int trials = vpc::test::test_trials(30);
  int attempts = 0;
  while (static_cast<int>(ratio_rk4.size()) < trials && attempts < 50 * trials) {
    ++attempts;
    const Scenario sc = make_scenario(model, rng, N, np, 0.6, 0.6, 1.0);
    double z_min = 0, s_max = 0;
    const VecX truth = truth_features(model, sc, sc.dq, h, nullptr, &z_min, &s_max);
    if (!(z_min > 0.3) || !(s_max < 1.0)) continue;  // keep the target well in front
    const VecX s_end = truth.tail(2 * N);
    VecX dq_fine(sc.dq.size() * 2);
    for (Index j = 0; j < np; ++j) {
      dq_fine.segment(7 * (2 * j), 7) = sc.dq.segment(7 * j, 7);
      dq_fine.segment(7 * (2 * j + 1), 7) = sc.dq.segment(7 * j, 7);
    }
    double e[2][2];  // [model][coarse/fine]
    const PredictionModel ms[2] = {PredictionModel::LocalRK4, PredictionModel::LocalEuler};
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(
          coarse.predict(ms[k], DepthPolicy::Real, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, h, false),
          PredictionStatus::Ok);
      ASSERT_EQ(fine.predict(ms[k], DepthPolicy::Real, sc.s0, sc.z0, sc.z_star, sc.q0, dq_fine,
                             h / 2, false),
                PredictionStatus::Ok);
      e[k][0] = (coarse.features().tail(2 * N) - s_end).cwiseAbs().maxCoeff();
      e[k][1] = (fine.features().tail(2 * N) - s_end).cwiseAbs().maxCoeff();
    }
    ratio_rk4.push_back(e[0][0] / e[0][1]);
    ratio_euler.push_back(e[1][0] / e[1][1]);
    err_rk4_h.push_back(e[0][0]);
    err_euler_h.push_back(e[1][0]);
  }
  ASSERT_EQ(static_cast<int>(ratio_rk4.size()), trials);
  const double r_rk4 = median(ratio_rk4), r_euler = median(ratio_euler);
  std::cout << "[ order    ] " << trials << " trials, " << horizon_time << " s ahead, h = " << h
            << " s vs h/2: median error ratio RK4 = " << r_rk4
            << " (expected ~16), Euler = " << r_euler
            << " (expected ~2); median errors at h: RK4 = " << median(err_rk4_h)
            << ", Euler = " << median(err_euler_h) << "\n";
  EXPECT_GE(r_rk4, 10.0);
  EXPECT_LE(r_rk4, 22.0);
  EXPECT_GE(r_euler, 1.6);
  EXPECT_LE(r_euler, 2.5);
}

// Every sensitivity (six combinations) against central differences of the predictor.
TEST(FeaturePredictor, SensitivitiesMatchCentralDifferences) {
  vpc::test::Random rng;
  double worst_overall = 0.0;
  for (const std::string side : {"r", "l"}) {
    const auto model = pr2_arm(side);
    const Index N = 4, np = 5, n = 7;
    vpc::FeaturePredictor<double> pred(model, N, np), fd(model, N, np);
    for (PredictionModel m : kModelsList) {
      for (DepthPolicy d : kDepths) {
        SCOPED_TRACE(name(m, d) + " arm " + side);
        double worst = 0.0;
        for (int trial = 0; trial < vpc::test::test_trials(6); ++trial) {
          // The first trial is near-degenerate: points close to the camera, at the image border.
          const bool close = trial == 0;
          Scenario sc = make_scenario(model, rng, N, np, 0.8, close ? 0.2 : 0.5, close ? 0.3 : 1.0);
          if (close) sc.s0.head<2>() << 0.9, -0.9;
          const double dt = 0.05;
          ASSERT_EQ(pred.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, dt, true),
                    PredictionStatus::Ok);
          const auto f = [&](const VecX& dq) {
            EXPECT_EQ(fd.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, dq, dt, false),
                      PredictionStatus::Ok);
            return fd.features();
          };
          const vpc::MatX J_fd = vpc::test::numerical_jacobian(f, sc.dq, 1e-6);
          const vpc::MatX& J = pred.jacobian();
          EXPECT_MATRIX_NEAR_REL(J, J_fd, 1e-6);
          worst = std::max(worst, (J - J_fd).cwiseAbs().maxCoeff() / J_fd.cwiseAbs().maxCoeff());
          // Causality: a feature does not depend on later inputs (exact zeros).
          for (Index j = 0; j < np; ++j) {
            for (Index i = j + 1; i < np; ++i) {
              EXPECT_EQ(J.block(2 * N * j, n * i, 2 * N, n).cwiseAbs().maxCoeff(), 0.0);
            }
          }
        }
        std::cout << "[ sens     ] " << name(m, d) << " arm " << side
                  << ": worst |J - J_fd| / max|J_fd| = " << worst << "\n";
        worst_overall = std::max(worst_overall, worst);
      }
    }
  }
  std::cout << "[ sens     ] worst over all combinations: " << worst_overall << "\n";
  EXPECT_LT(worst_overall, 1e-6);
}

// With a target's own image velocity (a drift, VpcController's target-motion estimate), every
// model's sensitivities still match central differences, and the drift moves the predictions:
// with zero input, the global model's features move by exactly (j + 1) T_s drift.
TEST(FeaturePredictor, SensitivitiesWithATargetDriftMatchCentralDifferences) {
  vpc::test::Random rng;
  const auto model = pr2_arm("r");
  const Index N = 4, np = 5;
  vpc::FeaturePredictor<double> pred(model, N, np), fd(model, N, np);
  const double dt = 0.05;
  for (PredictionModel m : kModelsList) {
    for (DepthPolicy d : kDepths) {
      SCOPED_TRACE(name(m, d));
      for (int trial = 0; trial < vpc::test::test_trials(3); ++trial) {
        const Scenario sc = make_scenario(model, rng, N, np, 0.8);
        const VecX drift = 0.3 * VecX::Random(2 * N);
        ASSERT_EQ(pred.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, dt, true, &drift),
                  PredictionStatus::Ok);
        const auto f = [&](const VecX& dq) {
          EXPECT_EQ(fd.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, dq, dt, false, &drift),
                    PredictionStatus::Ok);
          return fd.features();
        };
        EXPECT_MATRIX_NEAR_REL(pred.jacobian(), vpc::test::numerical_jacobian(f, sc.dq, 1e-6),
                               1e-6);
        // The drift changes the prediction (the static one differs by about np T_s |drift|).
        ASSERT_EQ(fd.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, dt, false),
                  PredictionStatus::Ok);
        EXPECT_GT((pred.features() - fd.features()).cwiseAbs().maxCoeff(), 1e-3);
      }
      if (m == PredictionModel::Global) {
        const Scenario sc = make_scenario(model, rng, N, np, 0.8);
        const VecX drift = 0.3 * VecX::Random(2 * N);
        const VecX zero = VecX::Zero(sc.dq.size());
        ASSERT_EQ(pred.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, zero, dt, false, &drift),
                  PredictionStatus::Ok);
        for (Index j = 0; j < np; ++j) {
          EXPECT_MATRIX_NEAR(pred.features().segment(2 * N * j, 2 * N),
                             sc.s0 + static_cast<double>(j + 1) * dt * drift, 1e-12);
        }
      }
    }
  }
}

// The local models agree with the global one to first order in dt (small dt, real depth).
TEST(FeaturePredictor, LocalAndGlobalAgreeForSmallPeriods) {
  const auto model = pr2_arm("r");
  vpc::test::Random rng;
  vpc::FeaturePredictor<double> pred(model, 4, 3);
  const Scenario sc = make_scenario(model, rng, 4, 3, 0.5);
  for (double dt : {1e-2, 1e-3}) {
    pred.predict(PredictionModel::Global, DepthPolicy::Real, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq,
                 dt, false);
    const VecX global = pred.features();
    for (PredictionModel m : {PredictionModel::LocalEuler, PredictionModel::LocalRK4}) {
      pred.predict(m, DepthPolicy::Real, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, dt, false);
      EXPECT_MATRIX_NEAR(pred.features(), global, 20 * dt * dt) << vpc::to_string(m) << " " << dt;
    }
  }
}

// Bad inputs throw vpc::InvalidArgument with a message naming the argument.
TEST(FeaturePredictor, BadInputsThrowNamingTheArgument) {
  const auto model = pr2_arm("r");
  vpc::test::Random rng;
  const Index N = 4, np = 5;
  vpc::FeaturePredictor<double> pred(model, N, np);
  const Scenario sc = make_scenario(model, rng, N, np, 0.3);
  const auto expect_throw = [&](const std::string& what, DepthPolicy d, const VecX& s0,
                                const VecX& z0, const VecX& zs, const VecX& q0, const VecX& dq,
                                double dt) {
    try {
      pred.predict(PredictionModel::LocalRK4, d, s0, z0, zs, q0, dq, dt, true);
      ADD_FAILURE() << "no throw for " << what;
    } catch (const vpc::InvalidArgument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("[vpc] FeaturePredictor::predict: ", 0), 0u) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
  };
  const DepthPolicy R = DepthPolicy::Real, D = DepthPolicy::Desired;
  expect_throw("s0", R, VecX::Zero(7), sc.z0, sc.z_star, sc.q0, sc.dq, 0.05);
  expect_throw("z0", R, sc.s0, VecX::Ones(3), sc.z_star, sc.q0, sc.dq, 0.05);
  expect_throw("z_star", D, sc.s0, sc.z0, VecX::Ones(5), sc.q0, sc.dq, 0.05);
  expect_throw("q0", R, sc.s0, sc.z0, sc.z_star, VecX::Zero(6), sc.dq, 0.05);
  expect_throw("dq", R, sc.s0, sc.z0, sc.z_star, sc.q0, VecX::Zero(7 * 4), 0.05);
  expect_throw("expected size 35, got 28", R, sc.s0, sc.z0, sc.z_star, sc.q0, VecX::Zero(28), 0.05);
  expect_throw("dt", R, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, 0.0);
  expect_throw("dt", R, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, -0.05);
  expect_throw("dt", R, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, NAN);
  VecX bad = sc.s0;
  bad(3) = NAN;
  expect_throw("s0", R, bad, sc.z0, sc.z_star, sc.q0, sc.dq, 0.05);
  bad = sc.q0;
  bad(0) = INFINITY;
  expect_throw("q0", R, sc.s0, sc.z0, sc.z_star, bad, sc.dq, 0.05);
  bad = sc.dq;
  bad(20) = NAN;
  expect_throw("dq", R, sc.s0, sc.z0, sc.z_star, sc.q0, bad, 0.05);
  bad = sc.z0;
  bad(1) = -0.5;
  expect_throw("z0", R, sc.s0, bad, sc.z_star, sc.q0, sc.dq, 0.05);
  bad(1) = NAN;
  expect_throw("z0", R, sc.s0, bad, sc.z_star, sc.q0, sc.dq, 0.05);
  bad = sc.z_star;
  bad(2) = 0.0;
  expect_throw("z_star", D, sc.s0, sc.z0, bad, sc.q0, sc.dq, 0.05);
  // An unused depth vector only needs the right size.
  EXPECT_NO_THROW(pred.predict(PredictionModel::Global, D, sc.s0, VecX::Zero(N), sc.z_star, sc.q0,
                               sc.dq, 0.05, false));
  EXPECT_THROW(vpc::FeaturePredictor<double>(model, 0, 5), vpc::InvalidArgument);
  EXPECT_THROW(vpc::FeaturePredictor<double>(model, 4, 0), vpc::InvalidArgument);
}

// A point driven behind the camera returns PointBehindCamera, without throwing, finite outputs.
TEST(FeaturePredictor, PointBehindCameraReturnsStatus) {
  const auto model = pr2_arm("r");
  const Index N = 2, np = 5;
  vpc::FeaturePredictor<double> pred(model, N, np);
  const VecX q0 = (VecX(7) << -0.3, 0.4, -0.5, -1.2, 0.3, -0.8, 0.2).finished();
  vpc::ArmData<double> data(model);
  vpc::forward_kinematics(model, q0, data);
  vpc::Mat6X J;
  vpc::camera_jacobian(model, data, J);
  // Joint velocities that move the camera forward at 1 m/s, towards points 0.1 m ahead.
  vpc::Vec6 twist;
  twist << 0, 0, 1, 0, 0, 0;
  const VecX u = J.completeOrthogonalDecomposition().solve(twist);
  VecX dq(7 * np);
  for (Index j = 0; j < np; ++j) dq.segment(7 * j, 7) = u;
  const VecX s0 = (VecX(4) << 0.0, 0.0, 0.1, -0.1).finished();
  const VecX z0 = VecX::Constant(N, 0.1);
  const VecX z_star = VecX::Constant(N, 0.5);
  for (PredictionModel m : kModelsList) {
    for (DepthPolicy d : kDepths) {
      SCOPED_TRACE(name(m, d));
      PredictionStatus status = PredictionStatus::Ok;
      EXPECT_NO_THROW(status = pred.predict(m, d, s0, z0, z_star, q0, dq, 0.05, true));
      EXPECT_TRUE(pred.features().allFinite());
      EXPECT_TRUE(pred.depths().allFinite());
      EXPECT_TRUE(pred.jacobian().allFinite());
      if (d == DepthPolicy::Real) {
        EXPECT_EQ(status, PredictionStatus::PointBehindCamera);
      }
    }
  }
}

// predict() does not allocate, with or without sensitivities, for every combination.
TEST(FeaturePredictor, PredictDoesNotAllocate) {
  const auto model = pr2_arm("r");
  vpc::test::Random rng;
  const Index N = 4, np = 5;
  vpc::FeaturePredictor<double> pred(model, N, np);
  const Scenario sc = make_scenario(model, rng, N, np, 0.3);
  for (PredictionModel m : kModelsList) {
    for (DepthPolicy d : kDepths) {
      for (bool sens : {false, true}) {
        SCOPED_TRACE(name(m, d) + (sens ? " with sensitivities" : ""));
        const auto* data_before = pred.jacobian().data();
        const long allocations = vpc::test::count_allocations(
            [&] { (void)pred.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, 0.05, sens); });
        EXPECT_EQ(allocations, 0);
        EXPECT_EQ(pred.jacobian().data(), data_before);
      }
    }
  }
}

// The float instantiation compiles and agrees roughly with double.
TEST(FeaturePredictor, FloatAgreesWithDouble) {
  const auto chain = vpc::parse_urdf_chain_file(kModels + "/pr2_arms.urdf", "torso_lift_link",
                                                "r_camera_optical_frame");
  const vpc::ArmModel<double> model_d(chain);
  const vpc::ArmModel<float> model_f(chain);
  vpc::test::Random rng;
  const Index N = 4, np = 5;
  vpc::FeaturePredictor<double> pd(model_d, N, np);
  vpc::FeaturePredictor<float> pf(model_f, N, np);
  const Scenario sc = make_scenario(model_d, rng, N, np, 0.3);
  for (PredictionModel m : kModelsList) {
    for (DepthPolicy d : kDepths) {
      SCOPED_TRACE(name(m, d));
      ASSERT_EQ(pd.predict(m, d, sc.s0, sc.z0, sc.z_star, sc.q0, sc.dq, 0.05, true),
                PredictionStatus::Ok);
      ASSERT_EQ(pf.predict(m, d, sc.s0.cast<float>(), sc.z0.cast<float>(), sc.z_star.cast<float>(),
                           sc.q0.cast<float>(), sc.dq.cast<float>(), 0.05f, true),
                PredictionStatus::Ok);
      EXPECT_MATRIX_NEAR(pf.features().cast<double>(), pd.features(), 1e-4);
      EXPECT_MATRIX_NEAR(pf.jacobian().cast<double>(), pd.jacobian(), 1e-4);
    }
  }
}

}  // namespace
