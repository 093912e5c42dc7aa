// Benchmarks of one full controller step (VpcController::step()) at states recorded from the
// closed loop of each paper scenario (examples/scenarios/5.2 ... 5.5: two PR2 arms, every
// constraint group, local RK4 with z*, Np = 5, an evaluation cap of 60):
//
//   BM_ControllerStep/<scenario>                  warm-started as in the loop (analytic gradients)
//   BM_ControllerStepCold/<scenario>              the same steps without a warm start
//   BM_ControllerStepUnscreened/<scenario>        the warm steps without row screening
//   BM_ControllerStepCoupled/<scenario>           the warm steps without the arms solved apart
//   BM_ControllerStepAlgorithm/<scenario>/<alg>   the warm steps solved by LD_SLSQP, LD_MMA and
//                                                 LD_CCSAQ (the NLopt algorithms that accept
//                                                 inequality constraints); with /precondition:0,
//                                                 in the problem's own variables
//
// The recordings and their warm starts are bench_recording.hpp's (bench_ipopt.cpp replays the same
// states with IPOPT); the sweep over Np, Nc and the number of arms is bench_scaling.cpp.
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
#include "bench_recording.hpp"

namespace {

using vpc::bench::kScenarioCount;
using vpc::bench::kScenarios;
using vpc::bench::measurement;
using vpc::bench::recording;
using vpc::bench::Recording;
using vpc::bench::replayed_states;
using vpc::bench::Tally;
using vpc::bench::verbose;
using vpc::bench::warm_starts;
using vpc::bench::WarmStarts;

// One benchmark: which scenario, and what differs from the scenario's own controller.
struct Variant {
  std::string name;  // the benchmark's
  std::size_t scenario = 0;
  bool cold = false;                              // reset() before every step
  int horizon = 0;                                // 0: the scenario's Np
  std::optional<vpc::SolverAlgorithm> algorithm;  // none: the scenario's
  std::optional<bool> precondition;               // none: the scenario's
  std::optional<bool> screening;                  // none: the scenario's
  std::optional<vpc::ArmSplit> arms;              // none: the scenario's
  bool replay = false;                            // the loop's own step: check it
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
    if (v.arms) st.arms = *v.arms;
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
        controller.set_warm_start(warm[j]->plan, warm[j]->coupled, warm[j]->stalled);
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
  // Without the arms solved one by one (SolverStrategy::arms): every solve on the whole problem;
  // and without their turns near an arm-arm row: the whole problem there (ArmSplit::WhileApart).
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    Variant v;
    v.scenario = s;
    v.arms = vpc::ArmSplit::Never;
    add(std::string("BM_ControllerStepCoupled/") + kScenarios[s].tag, v);
    v.arms = vpc::ArmSplit::WhileApart;
    add(std::string("BM_ControllerStepWhileApart/") + kScenarios[s].tag, v);
  }
  // The algorithms with the scenario's options (preconditioned variables: the box bounds of eq. 13
  // are rows, the variables are free), and in the problem's own variables with the box bounds as
  // bounds (precondition:0), the form that LD_MMA and LD_CCSAQ are designed for.
  const std::pair<const char*, vpc::SolverAlgorithm> algorithms[] = {
      {"SLSQP", vpc::SolverAlgorithm::Slsqp},
      {"MMA", vpc::SolverAlgorithm::Mma},
      {"CCSAQ", vpc::SolverAlgorithm::Ccsaq}};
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
