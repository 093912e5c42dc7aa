// The scaling sweep of the controller step: one full step (VpcController::step()) against the
// horizon Np, the control horizon Nc (move blocking: Nc free inputs per arm, input j >= Nc repeats
// input Nc - 1) and the number of arms:
//
//   BM_ControllerStepScaling/arms:<a>/Np:<n>/Nc:<c>    a in {1, 2, 3}, n in {5, 10, 20},
//                                                      c in {1, 2, 3, n}
//
// The scenes: arms:2 is section 5.2 (examples/scenarios/5.2-collision-free.yaml, the two PR2
// arms), arms:1 its right arm alone, arms:3 the three-arm scene of the controller's tests (the
// two PR2 arms at q = 0 with the targets of 5.2 and the 3-joint arm of models/third_arm.urdf
// above them). Every setting has the scenario's controller options with its Np and Nc, and a
// step deadline lifted to VPC_BENCH_SCALING_DEADLINE seconds (default 1): the figure is the
// solver's work (the evaluation cap of 60 stays), not the 20 ms deadline of the scenarios.
//
// Each setting's closed loop is recorded once, when its benchmark first runs: up to convergence,
// at most VPC_BENCH_SCALING_SECONDS (default 15) of simulated time and VPC_BENCH_SCALING_WALL
// (default 30) seconds of wall time. VPC_BENCH_SCALING_STATES (default 8) of its steps within
// the first VPC_BENCH_RECORD_SECONDS (default 4) are replayed, each warm-started from the plan
// the loop had (the replay is the loop's own step). Only step() is timed.
//
// Counters: the step counters of BM_ControllerStep (evals, solved, ..., max_violation), plus
// variables (free variables), rows, median_ms (median step time over every replayed step of the
// run), and, from the recorded loop: converged (1 or 0), convergence_s (its time; -1: not within
// the recording), recorded_s (simulated time recorded), truth_d_violation (m below d_min of the
// true inter-arm and arm-obstacle distances), truth_joint_violation (rad outside a joint limit),
// truth_image_violation (measured features outside the image bounds), loop_violation (largest
// StepResult::max_violation of an applied solution in the loop) and loop_median_ms (the loop's
// median step time).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/control/vpc_controller.hpp>
#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/simulator.hpp>

#include "bench_common.hpp"
#include "bench_recording.hpp"
#include "support/pr2_setup.hpp"

namespace {

int scaling_states() { return vpc::bench::env_int("VPC_BENCH_SCALING_STATES", 8); }
double scaling_seconds() { return vpc::bench::env_double("VPC_BENCH_SCALING_SECONDS", 15.0); }
double scaling_wall() { return vpc::bench::env_double("VPC_BENCH_SCALING_WALL", 30.0); }
double scaling_deadline() { return vpc::bench::env_double("VPC_BENCH_SCALING_DEADLINE", 1.0); }

// The arms, targets and options of one scene.
struct ScalingScene {
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::ArmModel<double>> models;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::VecX> q0;
  std::vector<vpc::Obstacle> obstacles;
  vpc::app::Scenario scenario;  // section 5.2: the options of every scene
};

ScalingScene scaling_scene(int arms) {
  ScalingScene s;
  s.scenario = vpc::app::load_scenario(std::string(VPC_SCENARIOS_DIR) + "/" +
                                       vpc::bench::kScenarios[0].file);
  s.obstacles = s.scenario.obstacles;
  if (arms <= 2) {
    for (int a = 0; a < arms; ++a) {
      const vpc::app::ScenarioArm& arm = s.scenario.arms[static_cast<std::size_t>(a)];
      s.tasks.push_back({*arm.model, arm.target.s_star, arm.target.z_star});
      s.models.push_back(*arm.model);
      s.targets.push_back({arm.target.points, {}});
      s.q0.push_back(arm.q_init);
    }
    return s;
  }
  // tests/control/test_vpc_controller.cpp, ThreeArmsShareTheWorkspace.
  auto add = [&s](const vpc::ArmModel<double>& model, const vpc::VecX& q_star) {
    const vpc::SquareTarget t = vpc::test::target_at(model, q_star);
    s.tasks.push_back({model, t.s_star, t.z_star});
    s.targets.push_back({t.base_points, {}});
    s.models.push_back(model);
    s.q0.push_back(vpc::VecX::Zero(model.dof()));
  };
  const vpc::VecX q_star = vpc::pr2_paper_q_star_5_2();
  add(vpc::test::pr2_arm("r"), vpc::test::pr2_urdf(q_star, 0));
  add(vpc::test::pr2_arm("l"), vpc::test::pr2_urdf(q_star, 1));
  add(vpc::ArmModel<double>::from_urdf_file(vpc::test::models_dir() + "/third_arm.urdf",
                                            "torso_lift_link", "c_camera_optical_frame"),
      vpc::Vec3(0.2, 0.2, -0.3));
  return s;
}

// The controller of a scene at one setting, tallying the largest violation of the solutions the
// loop applies (run_closed_loop takes any controller with this interface).
class Tallied {
 public:
  explicit Tallied(vpc::VpcController& c) : c_(c) {}
  vpc::Index arms() const { return c_.arms(); }
  const vpc::ArmTask& task(vpc::Index a) const { return c_.task(a); }
  double dt() const { return c_.dt(); }
  void set_target(vpc::Index a, const vpc::VecX& s_star, const vpc::VecX& z_star) {
    c_.set_target(a, s_star, z_star);
  }
  vpc::StepResult step(const std::vector<vpc::ArmMeasurement>& m, double t) {
    vpc::StepResult r = c_.step(m, t);
    if (r.source == vpc::CommandSource::Solution) violation = std::max(violation, r.max_violation);
    return r;
  }
  double violation = 0.0;

 private:
  vpc::VpcController& c_;
};

struct WallBudgetSpent {};

// One setting's recorded loop, its replayed states and what the loop did.
struct ScalingRecording {
  ScalingScene scene;
  vpc::VpcOptions options;
  vpc::ControllerOptions solver;
  std::vector<vpc::LoopRecord> records;
  std::vector<std::size_t> kept;
  bool converged = false;
  double convergence_s = -1.0, recorded_s = 0.0, loop_median_ms = 0.0;
  double truth_d = 0.0, truth_joint = 0.0, truth_image = 0.0, loop_violation = 0.0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::unique_ptr<ScalingRecording> record_setting(int arms, int np, int nc) {
  auto rec = std::make_unique<ScalingRecording>();
  rec->scene = scaling_scene(arms);
  const vpc::app::Scenario& sc = rec->scene.scenario;
  rec->options = sc.controller;
  rec->options.horizon = np;
  rec->options.control_horizon = nc >= np ? 0 : nc;
  rec->solver = sc.solver;
  rec->solver.max_time_s = scaling_deadline();
  vpc::VpcController controller(rec->scene.tasks, rec->scene.obstacles, rec->options, rec->solver);
  Tallied tallied(controller);
  vpc::SimulatorOptions so;
  so.feature_noise_std = sc.simulation.feature_noise_std;
  so.seed = static_cast<unsigned>(sc.simulation.seed);
  vpc::Simulator sim(rec->scene.models, rec->scene.targets, so);
  sim.reset(rec->scene.q0);
  vpc::ClosedLoopOptions loop = sc.simulation.loop;
  loop.duration = std::min(loop.duration, scaling_seconds());
  const auto wall_end = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(scaling_wall()));
  std::vector<vpc::LoopRecord>& records = rec->records;
  try {
    const vpc::ClosedLoopResult r =
        vpc::run_closed_loop(tallied, sim, controller.problem().distance_set(), loop,
                             [&records, wall_end](const vpc::LoopRecord& lr) {
                               records.push_back(lr);
                               if (std::chrono::steady_clock::now() > wall_end)
                                 throw WallBudgetSpent{};
                             });
    rec->converged = r.converged;
    if (r.converged) rec->convergence_s = r.time_to_converge;
  } catch (const WallBudgetSpent&) {
    // The loop is cut: the records so far stand, convergence unknown.
  }
  rec->loop_violation = tallied.violation;
  std::vector<double> times;
  const vpc::VpcOptions& o = rec->options;
  for (const vpc::LoopRecord& r : records) {
    rec->recorded_s = r.t;
    if (r.solve_time_s > 0.0) times.push_back(1e3 * r.solve_time_s);
    rec->truth_d = std::max({rec->truth_d, o.d_min - r.min_d_arms, o.d_min - r.min_d_obstacle});
    rec->truth_joint = std::max(rec->truth_joint, -r.min_joint_margin);
    for (const vpc::VecX& s : r.s) {
      for (vpc::Index f = 0; f < s.size(); ++f) {
        rec->truth_image =
            std::max({rec->truth_image, s(f) - o.image_max(f % 2), o.image_min(f % 2) - s(f)});
      }
    }
  }
  rec->loop_median_ms = median(times);
  // Steps 1 .. within the first recorded_seconds(), evenly spread (as BM_ControllerStep).
  std::size_t last = 1;
  while (last + 1 < records.size() - 1 && records[last + 1].t <= vpc::bench::recorded_seconds()) {
    ++last;
  }
  if (records.size() < 3) {
    rec->kept = {0};
  } else {
    const std::size_t candidates = last;  // steps 1 .. last
    const std::size_t k =
        std::min(candidates, static_cast<std::size_t>(std::max(scaling_states(), 1)));
    for (std::size_t j = 0; j < k; ++j) {
      rec->kept.push_back(k == 1 ? 1 + (candidates - 1) / 2 : 1 + j * (candidates - 1) / (k - 1));
    }
  }
  return rec;
}

const ScalingRecording& scaling_recording(int arms, int np, int nc) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<ScalingRecording>> cache;
  auto& slot = cache[std::make_tuple(arms, np, nc)];
  if (!slot) slot = record_setting(arms, np, nc);
  return *slot;
}

void bm_scaling(benchmark::State& state, int arms, int np, int nc) {
  try {
    const ScalingRecording& rec = scaling_recording(arms, np, nc);
    vpc::VpcController controller(rec.scene.tasks, rec.scene.obstacles, rec.options, rec.solver);
    vpc::bench::Tally tally;
    std::vector<double> times;
    std::size_t j = 0;
    for (auto _ : state) {
      const std::size_t i = rec.kept[j];
      const vpc::LoopRecord* before = i == 0 ? nullptr : &rec.records[i - 1];
      if (before == nullptr || before->source == vpc::CommandSource::Zero ||
          before->plan.size() == 0) {
        controller.reset();
      } else {
        controller.set_warm_start(before->plan, before->coupled, before->stalled);
      }
      const std::vector<vpc::ArmMeasurement> m = vpc::bench::measurement(rec.records[i]);
      const auto start = std::chrono::steady_clock::now();
      const vpc::StepResult res = controller.step(m, rec.records[i].t);
      const auto stop = std::chrono::steady_clock::now();
      const double seconds = std::chrono::duration<double>(stop - start).count();
      state.SetIterationTime(seconds);
      times.push_back(1e3 * seconds);
      benchmark::DoNotOptimize(res.plan.data());
      tally.add(res, nullptr);
      j = (j + 1) % rec.kept.size();
    }
    tally.report(state, false);
    state.counters["variables"] = static_cast<double>(controller.problem().variables());
    state.counters["rows"] = static_cast<double>(controller.problem().rows());
    state.counters["median_ms"] = median(times);
    state.counters["converged"] = rec.converged ? 1.0 : 0.0;
    state.counters["convergence_s"] = rec.convergence_s;
    state.counters["recorded_s"] = rec.recorded_s;
    state.counters["truth_d_violation"] = std::max(rec.truth_d, 0.0);
    state.counters["truth_joint_violation"] = std::max(rec.truth_joint, 0.0);
    state.counters["truth_image_violation"] = std::max(rec.truth_image, 0.0);
    state.counters["loop_violation"] = rec.loop_violation;
    state.counters["loop_median_ms"] = rec.loop_median_ms;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

const bool kScalingRegistered = [] {
  for (const int arms : {1, 2, 3}) {
    for (const int np : {5, 10, 20}) {
      for (const int nc : {1, 2, 3, np}) {
        const std::string name = "BM_ControllerStepScaling/arms:" + std::to_string(arms) +
                                 "/Np:" + std::to_string(np) + "/Nc:" + std::to_string(nc);
        // The big problems: fewer repetitions (each replays every state once).
        const int variables = (arms < 3 ? 7 * arms : 17) * nc;  // 7 + 7 + 3 joints
        auto* b = vpc::bench::with_spread(benchmark::RegisterBenchmark(
            name.c_str(), [arms, np, nc](benchmark::State& st) { bm_scaling(st, arms, np, nc); }));
        b->UseManualTime()->Iterations(scaling_states())->Unit(benchmark::kMillisecond);
        if (variables > 60) b->Repetitions(2);
      }
    }
  }
  return true;
}();

}  // namespace
