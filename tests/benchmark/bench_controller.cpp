// Benchmarks of one full controller step (VpcController::step()) at states recorded from the
// closed loop of each paper scenario (examples/scenarios/5.2 ... 5.5: two PR2 arms, every
// constraint group, local RK4 with z*, Np = 5, an evaluation cap of 60):
//
//   BM_ControllerStep/<scenario>                  warm-started as in the loop (analytic gradients)
//   BM_ControllerStepCold/<scenario>              the same steps without a warm start
//   BM_ControllerStepHorizon/<scenario>/Np:<n>    the warm steps with a horizon of 5, 10, 20
//   BM_ControllerStepAlgorithm/<scenario>/<alg>   the warm steps solved by LD_SLSQP, LD_MMA and
//                                                 LD_CCSAQ (the NLopt algorithms that accept
//                                                 inequality constraints); with /precondition:0,
//                                                 in the problem's own variables
//
// Each scenario's closed loop is recorded once per process, when a benchmark first needs it: the
// first VPC_BENCH_RECORD_SECONDS (default 4) seconds of simulated time, or up to convergence.
// VPC_BENCH_STATES (default 16) of its steps, spread evenly over the recording, are replayed:
// each benchmark iteration is one step at the next of these states (round robin) and every
// repetition runs each state once (Iterations = number of states). Only step() is timed (manual
// time), so setting the warm start costs nothing in the figures. VPC_BENCH_VERBOSE=1 prints every
// timed step (status, command source, evaluations, message) to stderr.
//
// Counters, per step: evals (objective evaluations, mean); solved, terminal_infeasible,
// budget_hit, infeasible, solver_failure (fraction of steps with that StepStatus; budget_hit: the
// time budget or the evaluation cap stopped the solver); time_limit (fraction stopped by the
// wall-time budget itself); from_solution, from_previous_plan (fraction whose command is this
// step's solution / the previous plan's next input; the rest apply zero); cost (mean cost of the
// solver's point);
// max_violation (largest constraint violation over the steps, natural units), and for
// BM_ControllerStep replay_match (fraction of steps that reproduce the recorded step exactly: the
// replay is the loop's own step).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <nlopt.h>

#include <vpc/control/vpc_controller.hpp>
#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/simulator.hpp>

#include "bench_common.hpp"
#include "scenario.hpp"

namespace {

struct ScenarioFile {
  const char* tag;   // the paper's section, used in the benchmark names
  const char* file;  // in examples/scenarios
};
constexpr ScenarioFile kScenarios[] = {
    {"5.2", "5.2-collision-free.yaml"},
    {"5.3", "5.3-auto-collision.yaml"},
    {"5.4", "5.4-external-collision.yaml"},
    {"5.5", "5.5-auto-external-collision.yaml"},
};
constexpr std::size_t kScenarioCount = sizeof(kScenarios) / sizeof(kScenarios[0]);

int replayed_states() { return vpc::bench::env_int("VPC_BENCH_STATES", 16); }
double recorded_seconds() { return vpc::bench::env_double("VPC_BENCH_RECORD_SECONDS", 4.0); }
bool verbose() { return vpc::bench::env_int("VPC_BENCH_VERBOSE", 0) > 0; }

// A recorded closed loop and the states that the benchmarks replay.
struct Recording {
  vpc::app::Scenario scenario;
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::LoopRecord> records;  // one per period; the last one ends the run (no step)
  std::vector<std::size_t> kept;         // indices of the replayed records, each with a step
};

std::vector<vpc::ArmMeasurement> measurement(const vpc::LoopRecord& r) {
  std::vector<vpc::ArmMeasurement> m(r.q.size());
  for (std::size_t a = 0; a < r.q.size(); ++a) m[a] = {r.q[a], r.s[a], r.z[a]};
  return m;
}

// Runs the scenario's closed loop as vpc_run does (same controller, simulator and noise), for at
// most recorded_seconds() of simulated time, and picks the replayed states.
std::unique_ptr<Recording> record(const ScenarioFile& file) {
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

const Recording& recording(std::size_t scenario) {
  static std::vector<std::unique_ptr<Recording>> cache(kScenarioCount);
  if (!cache[scenario]) cache[scenario] = record(kScenarios[scenario]);
  return *cache[scenario];
}

// A plan of horizon np0 (VpcProblem layout: arm-major, then step, then joint) stretched or cut to
// horizon np: input j of each arm is input min(j, np0 - 1) of the plan.
vpc::VecX resize_plan(const vpc::VecX& plan,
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

// A previous step's plan and its StepResult::coupled, so that the replayed step takes the path
// the loop took (VpcController::set_warm_start).
struct WarmStart {
  vpc::VecX plan;
  bool coupled = false;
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
const WarmStarts& warm_starts(std::size_t scenario, int np) {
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
    return WarmStart{r.plan, r.coupled};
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
        controller.set_warm_start(resize_plan(before->plan, rec.tasks, np0, np), before->coupled);
      } else {
        controller.reset();
      }
      const vpc::StepResult res = controller.step(measurement(rec.records[p]), rec.records[p].t);
      warm.push_back(res.source == vpc::CommandSource::Zero
                         ? std::nullopt
                         : std::optional<WarmStart>(WarmStart{res.plan, res.coupled}));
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

// One benchmark: which scenario, and what differs from the scenario's own controller.
struct Variant {
  std::string name;  // the benchmark's
  std::size_t scenario = 0;
  bool cold = false;                         // reset() before every step
  int horizon = 0;                           // 0: the scenario's Np
  std::optional<nlopt_algorithm> algorithm;  // none: the scenario's
  std::optional<bool> precondition;          // none: the scenario's
  std::optional<bool> screening;             // none: the scenario's
  std::optional<bool> separate_arms;         // none: the scenario's
  bool replay = false;                       // the loop's own step: check it
};

void bm_controller_step(benchmark::State& state, const Variant& v) {
  try {
    const Recording& rec = recording(v.scenario);
    vpc::VpcOptions options = rec.scenario.controller;
    if (v.horizon > 0) options.horizon = v.horizon;
    vpc::ControllerOptions copt = rec.scenario.solver;
    vpc::SolverStrategy& st = copt.strategy;
    if (v.algorithm) copt.solver.algorithm = *v.algorithm;
    if (v.precondition && !*v.precondition) {  // the problem's own variables, the box as bounds
      st.precondition.reset();
      st.arms = vpc::ArmSplit::Never;
      if (st.screening) st.screening->box = false;
    }
    if (v.screening && !*v.screening) {
      st.screening.reset();
      st.arms = vpc::ArmSplit::Never;
    }
    if (v.separate_arms && !*v.separate_arms) st.arms = vpc::ArmSplit::Never;
    vpc::VpcController controller(rec.tasks, rec.scenario.obstacles, options, copt);
    const WarmStarts& warm = warm_starts(v.scenario, options.horizon);
    std::vector<std::vector<vpc::ArmMeasurement>> measurements;
    for (const std::size_t i : rec.kept) measurements.push_back(measurement(rec.records[i]));

    Tally tally;
    std::size_t j = 0;
    for (auto _ : state) {
      const std::size_t i = rec.kept[j];
      if (v.cold || !warm[j]) {
        controller.reset();
      } else {
        controller.set_warm_start(warm[j]->plan, warm[j]->coupled);
      }
      const auto start = std::chrono::steady_clock::now();
      const vpc::StepResult res = controller.step(measurements[j], rec.records[i].t);
      const auto stop = std::chrono::steady_clock::now();
      state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
      benchmark::DoNotOptimize(res.plan.data());
      tally.add(res, v.replay ? &rec.records[i] : nullptr);
      if (verbose()) {
        std::fprintf(stderr, "%s: t = %.2f s: %s, %s, %d evaluations, %.1f ms%s%s\n",
                     v.name.c_str(), rec.records[i].t, vpc::to_string(res.status),
                     vpc::to_string(res.source), res.evaluations, 1e3 * res.solve_time_s,
                     res.message.empty() ? "" : ": ", res.message.c_str());
      }
      j = (j + 1) % rec.kept.size();
    }
    tally.report(state, v.replay);
    char label[160];
    std::snprintf(label, sizeof label, "%zu states, t = %.2f .. %.2f s; %ld variables, %ld rows",
                  rec.kept.size(), rec.records[rec.kept.front()].t, rec.records[rec.kept.back()].t,
                  static_cast<long>(controller.problem().variables()),
                  static_cast<long>(controller.problem().rows()));
    state.SetLabel(label);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

const bool kRegistered = [] {
  const int iterations = replayed_states();
  auto add = [iterations](const std::string& name, Variant v) {
    v.name = name;
    vpc::bench::with_spread(benchmark::RegisterBenchmark(name.c_str(), bm_controller_step, v))
        ->UseManualTime()
        ->Iterations(iterations)
        ->Unit(benchmark::kMillisecond);
  };
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    Variant v;
    v.scenario = s;
    v.replay = true;
    add(std::string("BM_ControllerStep/") + kScenarios[s].tag, v);
  }
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    Variant v;
    v.scenario = s;
    v.cold = true;
    add(std::string("BM_ControllerStepCold/") + kScenarios[s].tag, v);
  }
  // Without row screening (SolverStrategy::screening): the same warm steps, SLSQP given every
  // row.
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    Variant v;
    v.scenario = s;
    v.screening = false;
    add(std::string("BM_ControllerStepUnscreened/") + kScenarios[s].tag, v);
  }
  // Without the arms solved one by one (SolverStrategy::arms): every solve on the whole problem.
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    Variant v;
    v.scenario = s;
    v.separate_arms = false;
    add(std::string("BM_ControllerStepCoupled/") + kScenarios[s].tag, v);
  }
  // Horizon scaling on the scenario without obstacle (5.2) and the one with every constraint
  // group active (5.5).
  for (const std::size_t s : {std::size_t{0}, std::size_t{3}}) {
    for (const int np : {5, 10, 20}) {
      Variant v;
      v.scenario = s;
      v.horizon = np;
      add(std::string("BM_ControllerStepHorizon/") + kScenarios[s].tag +
              "/Np:" + std::to_string(np),
          v);
    }
  }
  // The algorithms with the scenario's options (preconditioned variables: the box bounds of eq. 13
  // are rows, the variables are free), and in the problem's own variables with the box bounds as
  // bounds (precondition:0), the form that LD_MMA and LD_CCSAQ are designed for.
  const std::pair<const char*, nlopt_algorithm> algorithms[] = {
      {"SLSQP", NLOPT_LD_SLSQP}, {"MMA", NLOPT_LD_MMA}, {"CCSAQ", NLOPT_LD_CCSAQ}};
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    for (const bool precondition : {true, false}) {
      for (const auto& [name, algorithm] : algorithms) {
        Variant v;
        v.scenario = s;
        v.algorithm = algorithm;
        if (!precondition) v.precondition = false;
        add(std::string("BM_ControllerStepAlgorithm/") + kScenarios[s].tag + "/" + name +
                (precondition ? "" : "/precondition:0"),
            v);
      }
    }
  }
  return true;
}();

}  // namespace
