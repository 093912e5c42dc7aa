/// @file
/// @brief The recorded closed loops that the controller benchmarks replay (bench_controller.cpp,
/// bench_ipopt.cpp): each paper scenario's loop, recorded once per process, the replayed states
/// and their warm starts, and the counters of a run of steps (Tally).
#pragma once

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include <vpc/control/vpc_controller.hpp>
#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/simulator.hpp>

#include "bench_common.hpp"
#include "scenario.hpp"

namespace vpc::bench {

struct ScenarioFile {
  const char* tag;   // the paper's section, used in the benchmark names
  const char* file;  // in examples/scenarios
};
inline constexpr ScenarioFile kScenarios[] = {
    {"5.2", "5.2-collision-free.yaml"},
    {"5.3", "5.3-auto-collision.yaml"},
    {"5.4", "5.4-external-collision.yaml"},
    {"5.5", "5.5-auto-external-collision.yaml"},
};
inline constexpr std::size_t kScenarioCount = sizeof(kScenarios) / sizeof(kScenarios[0]);

inline int replayed_states() { return vpc::bench::env_int("VPC_BENCH_STATES", 16); }
inline double recorded_seconds() { return vpc::bench::env_double("VPC_BENCH_RECORD_SECONDS", 4.0); }
inline bool verbose() { return vpc::bench::env_int("VPC_BENCH_VERBOSE", 0) > 0; }

// A recorded closed loop and the states that the benchmarks replay.
struct Recording {
  vpc::app::Scenario scenario;
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::LoopRecord> records;  // one per period; the last one ends the run (no step)
  std::vector<std::size_t> kept;         // indices of the replayed records, each with a step
};

inline std::vector<vpc::ArmMeasurement> measurement(const vpc::LoopRecord& r) {
  std::vector<vpc::ArmMeasurement> m(r.q.size());
  for (std::size_t a = 0; a < r.q.size(); ++a) m[a] = {r.q[a], r.s[a], r.z[a]};
  return m;
}

// Runs the scenario's closed loop as vpc_run does (same controller, simulator and noise), for at
// most recorded_seconds() of simulated time, and picks the replayed states.
inline std::unique_ptr<Recording> record(const ScenarioFile& file) {
  auto rec = std::make_unique<Recording>();
  rec->scenario = vpc::app::load_scenario(std::string(VPC_SCENARIOS_DIR) + "/" + file.file);
  const vpc::app::Scenario& sc = rec->scenario;
  std::vector<vpc::ArmModel<double>> models;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::VecX> q0;
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    rec->tasks.push_back({*arm.model, arm.target.s_star, arm.target.z_star});
    models.push_back(*arm.model);
    targets.push_back({arm.target.points, {}});
    q0.push_back(arm.q_init);
  }
  vpc::VpcController controller(rec->tasks, sc.obstacles, sc.controller, sc.solver);
  vpc::SimulatorOptions so;
  so.feature_noise_std = sc.simulation.feature_noise_std;
  so.seed = static_cast<unsigned>(sc.simulation.seed);
  vpc::Simulator sim(models, targets, so);
  sim.reset(q0);
  vpc::ClosedLoopOptions loop = sc.simulation.loop;
  loop.duration = std::min(loop.duration, recorded_seconds());
  rec->records = vpc::run_closed_loop(controller, sim, loop).records;

  // Steps 1 .. n-1 (step 0 has no previous plan; record n ends the run), evenly spread, the first
  // and the last included.
  const std::size_t steps = rec->records.size() - 1;
  if (steps <= 1) {
    rec->kept = {0};
  } else {
    const std::size_t candidates = steps - 1;
    const std::size_t k =
        std::min(candidates, static_cast<std::size_t>(std::max(replayed_states(), 1)));
    for (std::size_t j = 0; j < k; ++j) {
      rec->kept.push_back(k == 1 ? 1 + candidates / 2 : 1 + j * (candidates - 1) / (k - 1));
    }
  }
  return rec;
}

inline const Recording& recording(std::size_t scenario) {
  static std::vector<std::unique_ptr<Recording>> cache(kScenarioCount);
  if (!cache[scenario]) cache[scenario] = record(kScenarios[scenario]);
  return *cache[scenario];
}

// A plan of horizon np0 (VpcProblem layout: arm-major, then step, then joint) stretched or cut to
// horizon np: input j of each arm is input min(j, np0 - 1) of the plan.
inline vpc::VecX resize_plan(const vpc::VecX& plan,
                             const std::vector<vpc::ArmTask>& tasks,
                             vpc::Index np0,
                             vpc::Index np) {
  vpc::Index dof = 0;
  for (const vpc::ArmTask& t : tasks) dof += t.model.dof();
  vpc::VecX out(dof * np);
  vpc::Index from = 0, to = 0;
  for (const vpc::ArmTask& t : tasks) {
    const vpc::Index n = t.model.dof();
    for (vpc::Index j = 0; j < np; ++j) {
      out.segment(to + j * n, n) = plan.segment(from + std::min(j, np0 - 1) * n, n);
    }
    from += n * np0;
    to += n * np;
  }
  return out;
}

// A previous step's plan and its StepResult::coupled and stalled, so that the replayed step takes
// the path the loop took (VpcController::set_warm_start).
struct WarmStart {
  vpc::VecX plan;
  bool coupled = false;
  bool stalled = false;
};
using WarmStarts = std::vector<std::optional<WarmStart>>;  // one per kept state; none: cold

// The warm start of each kept state for a controller of horizon np.
//
// At the scenario's own horizon it is the plan recorded at the previous step, exactly what the
// loop had (none when that step had no feasible plan to keep: the loop then started cold too).
//
// At another horizon the recorded plans have the wrong size. The warm start is then the plan that
// a controller of horizon np returns (untimed) at the previous recorded state, itself
// warm-started from the plan recorded two steps back, stretched to np by repeating its last input
// (or cut): the timed step starts from that controller's own previous plan, as in a loop run at
// that horizon, at the recorded states.
inline const WarmStarts& warm_starts(std::size_t scenario, int np) {
  static std::map<std::pair<std::size_t, int>, WarmStarts> cache;
  const auto key = std::make_pair(scenario, np);
  const auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  const Recording& rec = recording(scenario);
  const vpc::Index np0 = rec.scenario.controller.horizon;
  WarmStarts warm;
  auto recorded_plan = [&rec](std::size_t i) -> std::optional<WarmStart> {
    const vpc::LoopRecord& r = rec.records[i];
    if (r.source == vpc::CommandSource::Zero || r.plan.size() == 0) return std::nullopt;
    return WarmStart{r.plan, r.coupled, r.stalled};
  };
  if (np == np0) {
    for (const std::size_t i : rec.kept) {
      warm.push_back(i == 0 ? std::nullopt : recorded_plan(i - 1));
    }
  } else {
    vpc::VpcOptions options = rec.scenario.controller;
    options.horizon = np;
    vpc::VpcController controller(rec.tasks, rec.scenario.obstacles, options, rec.scenario.solver);
    for (const std::size_t i : rec.kept) {
      if (i == 0) {
        warm.push_back(std::nullopt);
        continue;
      }
      const std::size_t p = i - 1;
      const std::optional<WarmStart> before = p == 0 ? std::nullopt : recorded_plan(p - 1);
      if (before) {
        controller.set_warm_start(resize_plan(before->plan, rec.tasks, np0, np), before->coupled,
                                  before->stalled);
      } else {
        controller.reset();
      }
      const vpc::StepResult res = controller.step(measurement(rec.records[p]), rec.records[p].t);
      warm.push_back(res.source == vpc::CommandSource::Zero
                         ? std::nullopt
                         : std::optional<WarmStart>(WarmStart{res.plan, res.coupled, res.stalled}));
    }
  }
  return cache.emplace(key, std::move(warm)).first->second;
}

// What the steps of one benchmark run did (the counters).
struct Tally {
  int steps = 0, time_limit = 0, replayed = 0;
  std::map<vpc::StepStatus, int> status;
  std::map<vpc::CommandSource, int> source;
  double evaluations = 0.0, cost = 0.0, max_violation = 0.0;

  void add(const vpc::StepResult& r, const vpc::LoopRecord* recorded) {
    ++steps;
    ++status[r.status];
    ++source[r.source];
    time_limit += r.solver_status == vpc::SolverStatus::MaxTime ? 1 : 0;
    evaluations += r.evaluations;
    cost += r.cost;
    max_violation = std::max(max_violation, r.max_violation);
    if (recorded != nullptr && r.evaluations == recorded->evaluations &&
        r.plan.size() == recorded->plan.size() &&
        (r.plan - recorded->plan).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + recorded->plan.norm())) {
      ++replayed;
    }
  }

  void report(benchmark::State& state, bool replay) const {
    const double n = std::max(steps, 1);
    auto fraction = [n](const auto& counts, auto key) {
      const auto it = counts.find(key);
      return it == counts.end() ? 0.0 : it->second / n;
    };
    state.counters["evals"] = evaluations / n;
    state.counters["solved"] = fraction(status, vpc::StepStatus::Solved);
    state.counters["terminal_infeasible"] = fraction(status, vpc::StepStatus::TerminalInfeasible);
    state.counters["budget_hit"] = fraction(status, vpc::StepStatus::TimeBudgetHit);
    state.counters["infeasible"] = fraction(status, vpc::StepStatus::Infeasible);
    state.counters["solver_failure"] = fraction(status, vpc::StepStatus::SolverFailure);
    state.counters["time_limit"] = time_limit / n;
    state.counters["from_solution"] = fraction(source, vpc::CommandSource::Solution);
    state.counters["from_previous_plan"] = fraction(source, vpc::CommandSource::PreviousPlan);
    state.counters["cost"] = cost / n;
    state.counters["max_violation"] = max_violation;
    if (replay) state.counters["replay_match"] = replayed / n;
  }
};

}  // namespace vpc::bench
