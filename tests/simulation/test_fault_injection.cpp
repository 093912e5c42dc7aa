// The fault injector (vpc/simulation/fault_injection.hpp): each kind of fault at its rate, with
// its sizes in range, measured on long seeded streams with bounds a wrong rate or size would
// break; late frames are earlier true frames; zero rates leave the measurement as it is; bad
// options and calls are named.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vpc/simulation/fault_injection.hpp>
#include <vpc/simulation/simulator.hpp>

#include "support/pr2_setup.hpp"

namespace vpc_fault_injection_tests {
namespace {

using ::testing::HasSubstr;
using vpc::Index;
using vpc::VecX;

constexpr double kDt = 0.05;
constexpr Index kPoints = 4;

// A true frame of arm a at period k: every value differs between periods, arms and points.
vpc::CameraMeasurement true_frame(int a, int k) {
  vpc::CameraMeasurement m{VecX(2 * kPoints), VecX(kPoints), vpc::ProjectionStatus::Ok};
  for (Index i = 0; i < kPoints; ++i) {
    m.s(2 * i) = 0.1 * static_cast<double>(i) + 1e-3 * k + 0.5 * a;
    m.s(2 * i + 1) = -0.1 * static_cast<double>(i) - 2e-3 * k;
    m.z(i) = 0.6 + 0.01 * static_cast<double>(i) + 1e-4 * k;
  }
  return m;
}

VecX true_joints(int a, int k) { return VecX::Constant(7, 0.01 * k - 0.3 * a); }

// The measurements of `periods` periods of two arms through an injector with options o.
struct FaultStream {
  std::vector<std::vector<vpc::ArmMeasurement>> m;  // [arm][period]
  vpc::FaultCounts counts;
};

FaultStream inject(const vpc::FaultOptions& o, int periods, std::uint64_t seed = 7) {
  vpc::FaultInjector injector(o, {kPoints, kPoints}, seed);
  FaultStream out;
  out.m.resize(2);
  for (int k = 0; k < periods; ++k) {
    for (int a = 0; a < 2; ++a) {
      out.m[static_cast<std::size_t>(a)].push_back(
          injector.apply(a, true_frame(a, k), true_joints(a, k), k * kDt));
    }
  }
  out.counts = injector.counts();
  return out;
}

bool hidden(const vpc::ArmMeasurement& m, Index i) {
  return !m.seen.empty() && !m.seen[static_cast<std::size_t>(i)];
}

// Runs of consecutive hidden periods of one point (or of a whole target): their starts, the
// periods in which one could start (the point not hidden in the period before), and the lengths
// of the runs that ended before the stream did.
struct HiddenRuns {
  long starts = 0;
  long eligible = 0;
  long hidden_periods = 0;
  std::vector<int> lengths;
  void add(const std::vector<bool>& h) {
    int run = 0;
    for (std::size_t k = 0; k < h.size(); ++k) {
      const bool before = k > 0 && h[k - 1];
      if (!before) ++eligible;
      if (h[k]) {
        ++hidden_periods;
        if (!before) ++starts;
        ++run;
      } else if (run > 0) {
        lengths.push_back(run);
        run = 0;
      }
    }
  }
  double mean_length() const {
    double sum = 0.0;
    for (const int l : lengths) sum += l;
    return lengths.empty() ? 0.0 : sum / static_cast<double>(lengths.size());
  }
};

TEST(FaultInjection, ZeroRatesLeaveTheMeasurementAsItIs) {
  const FaultStream f = inject(vpc::FaultOptions{}, 300);
  EXPECT_FALSE(vpc::FaultOptions{}.any());
  for (int a = 0; a < 2; ++a) {
    for (int k = 0; k < 300; ++k) {
      const vpc::ArmMeasurement& m = f.m[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
      const vpc::CameraMeasurement t = true_frame(a, k);
      EXPECT_EQ(m.s, t.s);
      EXPECT_EQ(m.z, t.z);
      EXPECT_EQ(m.q, true_joints(a, k));
      EXPECT_TRUE(m.seen.empty());
      EXPECT_FALSE(m.captured_at.has_value());
    }
  }
  vpc::FaultCounts expected;
  expected.frames = 600;
  EXPECT_TRUE(f.counts == expected);

  // Through a simulator with feature noise: the same measurements as the simulator's own.
  const vpc::ArmModel<double> r = vpc::test::pr2_arm("r"), l = vpc::test::pr2_arm("l");
  const std::vector<vpc::Vec3> points = {
      {1.6, -0.1, 0.1}, {1.6, 0.1, 0.1}, {1.6, 0.1, -0.1}, {1.6, -0.1, -0.1}};
  vpc::SimulatorOptions so;
  so.feature_noise_std = 1e-3;
  vpc::Simulator plain({r, l}, {{points, {}}, {points, {}}}, so);
  vpc::Simulator faulted({r, l}, {{points, {}}, {points, {}}}, so);
  vpc::FaultInjector injector(vpc::FaultOptions{}, {4, 4}, 1);
  std::vector<vpc::ArmMeasurement> m;
  for (int k = 0; k < 20; ++k) {
    injector.measure(faulted, m);
    ASSERT_EQ(m.size(), 2u);
    for (Index a = 0; a < 2; ++a) {
      const vpc::CameraMeasurement c = plain.measure(a);
      EXPECT_EQ(m[static_cast<std::size_t>(a)].s, c.s);
      EXPECT_EQ(m[static_cast<std::size_t>(a)].q, plain.q(a));
    }
    const std::vector<VecX> dq = {VecX::Constant(7, 0.1), VecX::Constant(7, -0.1)};
    plain.step(dq, kDt);
    faulted.step(dq, kDt);
  }
}

TEST(FaultInjection, OcclusionEpisodesHaveTheirRateAndLength) {
  vpc::FaultOptions o;
  o.occlusion_rate = 0.03;
  o.occlusion_max_periods = 6;
  const FaultStream f = inject(o, 6000);
  HiddenRuns runs;
  long late = 0;
  for (const auto& arm : f.m) {
    for (Index i = 0; i < kPoints; ++i) {
      std::vector<bool> h;
      for (const vpc::ArmMeasurement& m : arm) {
        h.push_back(hidden(m, i));
        if (hidden(m, i)) {
          EXPECT_TRUE(std::isnan(m.s(2 * i)) && std::isnan(m.s(2 * i + 1)));
          EXPECT_EQ(m.seen.size(), static_cast<std::size_t>(kPoints));
        }
      }
      runs.add(h);
    }
    for (const vpc::ArmMeasurement& m : arm) {
      late += m.captured_at.has_value() ? 1 : 0;
    }
  }
  EXPECT_EQ(late, 0);
  EXPECT_EQ(runs.starts, f.counts.occlusions);
  EXPECT_EQ(runs.hidden_periods, f.counts.occluded_point_periods);
  EXPECT_EQ(f.counts.losses + f.counts.outliers + f.counts.delayed_frames, 0);
  // About 48000 point-periods, 0.03 of the eligible ones start an episode (about 1200).
  const double rate = static_cast<double>(runs.starts) / static_cast<double>(runs.eligible);
  EXPECT_NEAR(rate, o.occlusion_rate, 0.1 * o.occlusion_rate);
  ASSERT_GT(runs.lengths.size(), 500u);
  EXPECT_EQ(*std::min_element(runs.lengths.begin(), runs.lengths.end()), 1);
  EXPECT_EQ(*std::max_element(runs.lengths.begin(), runs.lengths.end()), o.occlusion_max_periods);
  EXPECT_NEAR(runs.mean_length(), 3.5, 0.25);  // uniform in [1, 6]
}

TEST(FaultInjection, LossesHideTheWholeTargetForTheirLength) {
  vpc::FaultOptions o;
  o.loss_rate = 0.02;
  o.loss_max_periods = 15;
  const FaultStream f = inject(o, 20000);
  HiddenRuns runs;
  for (const auto& arm : f.m) {
    std::vector<bool> h;
    for (const vpc::ArmMeasurement& m : arm) {
      int count = 0;
      for (Index i = 0; i < kPoints; ++i) count += hidden(m, i) ? 1 : 0;
      EXPECT_TRUE(count == 0 || count == kPoints) << count;
      h.push_back(count == kPoints);
    }
    runs.add(h);
  }
  EXPECT_EQ(runs.starts, f.counts.losses);
  EXPECT_EQ(runs.hidden_periods, f.counts.lost_periods);
  EXPECT_EQ(f.counts.occlusions, 0);
  const double rate = static_cast<double>(runs.starts) / static_cast<double>(runs.eligible);
  EXPECT_NEAR(rate, o.loss_rate, 0.12 * o.loss_rate);  // about 450 losses
  ASSERT_GT(runs.lengths.size(), 300u);
  EXPECT_EQ(*std::min_element(runs.lengths.begin(), runs.lengths.end()), 1);
  EXPECT_EQ(*std::max_element(runs.lengths.begin(), runs.lengths.end()), o.loss_max_periods);
  EXPECT_NEAR(runs.mean_length(), 8.0, 0.6);  // uniform in [1, 15]
}

TEST(FaultInjection, OutliersAreDisplacedWithinTheirRangeAndStaySeen) {
  vpc::FaultOptions o;
  o.outlier_rate = 0.05;
  o.outlier_min = 0.3;
  o.outlier_max = 1.0;
  const FaultStream f = inject(o, 5000);
  long displaced = 0, points = 0;
  double size_sum = 0.0, dx_sum = 0.0, dy_sum = 0.0;
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (int a = 0; a < 2; ++a) {
    for (int k = 0; k < 5000; ++k) {
      const vpc::ArmMeasurement& m = f.m[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
      EXPECT_TRUE(m.seen.empty());
      const VecX d = m.s - true_frame(a, k).s;
      for (Index i = 0; i < kPoints; ++i) {
        ++points;
        const double size = std::hypot(d(2 * i), d(2 * i + 1));
        if (size == 0.0) continue;
        ++displaced;
        size_sum += size;
        dx_sum += d(2 * i);
        dy_sum += d(2 * i + 1);
        smallest = std::min(smallest, size);
        largest = std::max(largest, size);
      }
    }
  }
  EXPECT_EQ(displaced, f.counts.outliers);
  EXPECT_NEAR(static_cast<double>(displaced) / static_cast<double>(points), o.outlier_rate,
              0.1 * o.outlier_rate);  // about 2000 outliers
  EXPECT_GE(smallest, o.outlier_min - 1e-12);
  EXPECT_LE(largest, o.outlier_max + 1e-12);
  EXPECT_LT(smallest, o.outlier_min + 0.01);
  EXPECT_GT(largest, o.outlier_max - 0.01);
  const double n = static_cast<double>(displaced);
  EXPECT_NEAR(size_sum / n, 0.65, 0.02);  // uniform in [0.3, 1]
  EXPECT_NEAR(dx_sum / n, 0.0, 0.03);     // uniform directions
  EXPECT_NEAR(dy_sum / n, 0.0, 0.03);
}

TEST(FaultInjection, LateFramesAreTheEarlierTrueFrames) {
  vpc::FaultOptions o;
  o.delay_rate = 0.3;
  o.delay_max_periods = 3;
  const int periods = 4000;
  const FaultStream f = inject(o, periods);
  std::map<int, long> by_delay;
  long late = 0, delay_sum = 0;
  for (int a = 0; a < 2; ++a) {
    for (int k = 0; k < periods; ++k) {
      const vpc::ArmMeasurement& m = f.m[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
      EXPECT_EQ(m.q, true_joints(a, k));
      EXPECT_TRUE(m.seen.empty());
      if (!m.captured_at) {
        EXPECT_EQ(m.s, true_frame(a, k).s);
        continue;
      }
      const int d = static_cast<int>(std::lround((k * kDt - *m.captured_at) / kDt));
      ASSERT_GE(d, 1);
      ASSERT_LE(d, std::min(k, o.delay_max_periods)) << "period " << k;
      EXPECT_EQ(*m.captured_at, (k - d) * kDt);
      EXPECT_EQ(m.s, true_frame(a, k - d).s);
      EXPECT_EQ(m.z, true_frame(a, k - d).z);
      ++late;
      delay_sum += d;
      ++by_delay[d];
    }
  }
  EXPECT_FALSE(f.m[0][0].captured_at.has_value());  // nothing kept yet
  EXPECT_EQ(late, f.counts.delayed_frames);
  EXPECT_EQ(delay_sum, f.counts.delay_periods);
  EXPECT_NEAR(static_cast<double>(late) / (2.0 * periods), o.delay_rate, 0.05 * o.delay_rate);
  ASSERT_EQ(by_delay.size(), 3u);
  for (const auto& [d, count] : by_delay) {
    EXPECT_NEAR(static_cast<double>(count) / static_cast<double>(late), 1.0 / 3.0, 0.04) << d;
  }
}

TEST(FaultInjection, JointNoiseHasItsStdAndLeavesTheFeatures) {
  vpc::FaultOptions o;
  o.joint_noise_std = 1e-3;
  const FaultStream f = inject(o, 3000);
  double sum = 0.0, sum2 = 0.0;
  long n = 0;
  for (int a = 0; a < 2; ++a) {
    for (int k = 0; k < 3000; ++k) {
      const vpc::ArmMeasurement& m = f.m[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
      EXPECT_EQ(m.s, true_frame(a, k).s);
      const VecX e = m.q - true_joints(a, k);
      for (Index j = 0; j < e.size(); ++j) {
        sum += e(j);
        sum2 += e(j) * e(j);
        ++n;
      }
    }
  }
  const double mean = sum / static_cast<double>(n);
  const double std = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * o.joint_noise_std / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(std, o.joint_noise_std, 0.02 * o.joint_noise_std);  // 42000 samples
}

TEST(FaultInjection, EveryFaultTogetherRepeatsFromItsSeed) {
  vpc::FaultOptions o;
  o.occlusion_rate = 0.02;
  o.loss_rate = 0.01;
  o.outlier_rate = 0.02;
  o.delay_rate = 0.1;
  o.joint_noise_std = 1e-4;
  EXPECT_TRUE(o.any());
  const FaultStream a = inject(o, 1000, 11), b = inject(o, 1000, 11), c = inject(o, 1000, 12);
  EXPECT_TRUE(a.counts == b.counts);
  EXPECT_FALSE(a.counts == c.counts);
  EXPECT_GT(a.counts.occlusions, 0);
  EXPECT_GT(a.counts.losses, 0);
  EXPECT_GT(a.counts.outliers, 0);
  EXPECT_GT(a.counts.delayed_frames, 0);
  for (std::size_t arm = 0; arm < 2; ++arm) {
    for (std::size_t k = 0; k < 1000; ++k) {
      const vpc::ArmMeasurement &x = a.m[arm][k], &y = b.m[arm][k];
      EXPECT_EQ(x.q, y.q);
      EXPECT_EQ(x.seen, y.seen);
      EXPECT_EQ(x.captured_at, y.captured_at);
      for (Index i = 0; i < x.s.size(); ++i) {
        EXPECT_TRUE(x.s(i) == y.s(i) || (std::isnan(x.s(i)) && std::isnan(y.s(i))));
      }
    }
  }
  vpc::FaultCounts sum = a.counts;
  sum += c.counts;
  EXPECT_EQ(sum.frames, 4000);
  EXPECT_EQ(sum.outliers, a.counts.outliers + c.counts.outliers);
}

// Each option out of range is rejected with its name and the expected range.
TEST(FaultInjection, BadOptionsAndCallsAreNamed) {
  const auto rejects = [](const vpc::FaultOptions& o, const std::string& text) {
    try {
      vpc::FaultInjector injector(o, {kPoints}, 1);
      ADD_FAILURE() << "accepted; expected an error with: " << text;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_THAT(e.what(), HasSubstr(text));
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double bad : {-0.1, 1.5, nan}) {
    vpc::FaultOptions o;
    o.occlusion_rate = bad;
    rejects(o, "occlusion_rate = ");
    o = {};
    o.loss_rate = bad;
    rejects(o, "loss_rate = ");
    o = {};
    o.outlier_rate = bad;
    rejects(o, "outlier_rate = ");
    o = {};
    o.delay_rate = bad;
    rejects(o, "delay_rate = ");
  }
  vpc::FaultOptions o;
  o.occlusion_rate = 2.0;
  rejects(o, "FaultOptions: occlusion_rate = 2; expected a probability in [0, 1]");
  o = {};
  o.occlusion_max_periods = 0;
  rejects(o, "occlusion_max_periods = 0; expected an integer in [1, ");
  o = {};
  o.loss_max_periods = -3;
  rejects(o, "loss_max_periods = -3");
  o = {};
  o.delay_max_periods = 11;
  rejects(o, "delay_max_periods = 11; expected an integer in [1, 10] periods");
  o = {};
  o.outlier_min = 0.0;
  rejects(o, "outlier_min = 0; expected a finite displacement > 0");
  o = {};
  o.outlier_min = 0.5;
  o.outlier_max = 0.4;
  rejects(o, "outlier_max = 0.4; expected a finite displacement >= outlier_min = 0.5");
  o = {};
  o.joint_noise_std = -1e-4;
  rejects(o, "joint_noise_std = -0.0001; expected a finite standard deviation >= 0 rad");
  o = {};
  o.joint_noise_std = std::numeric_limits<double>::infinity();
  rejects(o, "joint_noise_std = inf");
  EXPECT_THROW(vpc::FaultInjector(vpc::FaultOptions{}, {}, 1), vpc::InvalidArgument);
  EXPECT_THROW(vpc::FaultInjector(vpc::FaultOptions{}, {4, 0}, 1), vpc::InvalidArgument);

  vpc::FaultInjector injector(vpc::FaultOptions{}, {kPoints}, 1);
  const auto call_rejects = [&](Index arm, const vpc::CameraMeasurement& m, double t,
                                const std::string& text) {
    try {
      injector.apply(arm, m, true_joints(0, 0), t);
      ADD_FAILURE() << "accepted; expected an error with: " << text;
    } catch (const vpc::InvalidArgument& e) {
      EXPECT_THAT(e.what(), HasSubstr(text));
    }
  };
  call_rejects(1, true_frame(0, 0), 0.0, "arm 1 out of range; expected 0 .. 0");
  vpc::CameraMeasurement small = true_frame(0, 0);
  small.s.resize(6);
  call_rejects(0, small, 0.0, "truth.s (2 per target point): expected size 8, got 6");
  injector.apply(0, true_frame(0, 0), true_joints(0, 0), 0.5);
  call_rejects(0, true_frame(0, 1), 0.5, "t = 0.5 s; expected a finite time after");
  call_rejects(0, true_frame(0, 1), nan, "t = nan s");
}

}  // namespace
}  // namespace vpc_fault_injection_tests
