// Micro-benchmarks of FeaturePredictor::predict() for the six model/depth combinations, with and
// without sensitivities: 7-joint PR2 right arm, 4 points, Np = 5, T_s = 50 ms (paper section 5).
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/prediction/feature_predictor.hpp>

#include "bench_common.hpp"
#include "support/pr2_setup.hpp"
#include "support/random.hpp"

namespace {

constexpr vpc::Index kPoints = 4;
constexpr vpc::Index kPredictionHorizon = 5;
constexpr double kDt = 0.05;

const vpc::ArmModel<double>& prediction_arm() {
  static const vpc::ArmModel<double> model = vpc::test::pr2_arm("r");
  return model;
}

void bm_predict(benchmark::State& state,
                vpc::PredictionModel model,
                vpc::DepthPolicy depth,
                bool sensitivities) {
  const vpc::ArmModel<double>& arm = prediction_arm();
  vpc::test::Random rng(7);
  const vpc::VecX q0 = rng.vector(7, -1.0, 1.0);
  vpc::ArmData<double> data(arm);
  vpc::forward_kinematics(arm, q0, data);
  vpc::VecX s0(2 * kPoints), z0(kPoints), z_star(kPoints);
  for (vpc::Index p = 0; p < kPoints; ++p) {
    s0.segment<2>(2 * p) = rng.vector(2, -0.3, 0.3);
    z0(p) = rng.uniform(0.5, 1.0);
    z_star(p) = 0.6;
  }
  const vpc::VecX dq = rng.vector(7 * kPredictionHorizon, -0.3, 0.3);
  vpc::FeaturePredictor<double> predictor(arm, kPoints, kPredictionHorizon);
  for (auto _ : state) {
    const vpc::PredictionStatus status =
        predictor.predict(model, depth, s0, z0, z_star, q0, dq, kDt, sensitivities);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(predictor.features().data());
    benchmark::DoNotOptimize(predictor.jacobian().data());
    benchmark::ClobberMemory();
  }
}

// BM_Predict/<model>/<depth>/sens:0|1.
const bool kPredictionRegistered = [] {
  for (vpc::PredictionModel m : {vpc::PredictionModel::Global, vpc::PredictionModel::LocalEuler,
                                 vpc::PredictionModel::LocalRK4}) {
    for (vpc::DepthPolicy d : {vpc::DepthPolicy::Real, vpc::DepthPolicy::Desired}) {
      for (bool sens : {false, true}) {
        const std::string name = std::string("BM_Predict/") + vpc::to_string(m) + "/" +
                                 vpc::to_string(d) + (sens ? "/sens:1" : "/sens:0");
        vpc::bench::with_spread(benchmark::RegisterBenchmark(name.c_str(), bm_predict, m, d, sens));
      }
    }
  }
  return true;
}();

}  // namespace
