// Deadline hits do not derail the loop (issue 35): the scenario files of section 5.3, 5.5 and
// both harvests, run with the library's defaults and an injected clock (support/cut_clock.hpp)
// that cuts every k-th step at the same read on every machine, still converge within the file's
// duration, with every constraint held in the ground truth. Without a clock of its own, a loop's
// cut steps are the ones a loaded machine happens to delay; this clock chooses them.
#include <cctype>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "ground_truth.hpp"
#include "scenario.hpp"
#include "support/cut_clock.hpp"

namespace {

struct CutRun {
  vpc::ClosedLoopResult loop;
  long violations = 0;
  int cuts = 0, time_hits = 0, stuck = 0;
};

// The scenario file `file` in closed loop as vpc_run runs it, its controller's clock cutting
// every `every`-th step at its read `reads` (every = 0: no cut; the clock then stands still).
CutRun run_cut(const std::string& file, int every, int reads) {
  const vpc::app::Scenario sc =
      vpc::app::load_scenario(std::string(VPC_SCENARIOS_DIR) + "/" + file);
  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::ArmModel<double>> models;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::VecX> q0;
  std::vector<std::vector<vpc::SequenceTarget>> sequences;
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    tasks.push_back({*arm.model, arm.target.s_star, arm.target.z_star});
    models.push_back(*arm.model);
    targets.push_back({arm.target.points, {}});
    q0.push_back(arm.q_init);
    sequences.emplace_back();
    for (const vpc::app::ScenarioTarget& t : arm.next_targets) {
      sequences.back().push_back({{t.points, {}}, t.s_star, t.z_star});
    }
  }
  vpc::VpcController controller(tasks, sc.obstacles, sc.controller, sc.solver);
  vpc::test::CutClock clock(every, reads);
  controller.set_clock(clock.clock(), vpc::test::still_clock());
  vpc::Simulator sim(models, targets);
  sim.reset(q0);
  const vpc::app::GroundTruth truth(models, sc.obstacles, sc.controller);
  vpc::app::GroundTruthRecord record;
  // A cut step solves less or nothing: a loop whose every k-th step is cut gets the steps of an
  // uncut loop k/(k-1) times as long, and is given that time.
  vpc::ClosedLoopOptions loop = sc.simulation.loop;
  if (every >= 2) loop.duration *= static_cast<double>(every) / (every - 1);
  CutRun run;
  run.loop = vpc::run_closed_loop(
      controller, sim, loop,
      [&](const vpc::LoopRecord& r) {
        const vpc::app::TrueState state = truth.measure(sim);
        record.add(state, truth.check_state(state));
        if (r.plan.size() == 0) return;  // the last record: no command
        record.add(truth.check_command(r.dq, r.t));
        run.time_hits += r.status == vpc::StepStatus::TimeBudgetHit ? 1 : 0;
        run.stuck += r.stuck ? 1 : 0;
        clock.next_step();
      },
      sequences);
  run.violations = record.violations.total_per_arm();
  run.cuts = clock.cuts();
  return run;
}

struct CutCase {
  const char* file;
  int every, reads;
};

class CutSteps : public ::testing::TestWithParam<CutCase> {};

// Every k-th step cut, at its start (read 2: no NLopt run starts) or in its solve: the loop
// converges within the file's duration stretched by k/(k-1) (the uncut steps of the file's
// duration), safely, each cut step reported as a budget hit, and no later than the uncut loop's
// time stretched so, plus 3 s (kSlackS): a loop that a cut pattern led into a stall escapes it.
TEST_P(CutSteps, TheLoopStillConvergesSafely) {
  const CutCase c = GetParam();
  const CutRun cut = run_cut(c.file, c.every, c.reads);
  EXPECT_GT(cut.cuts, 0);
  EXPECT_EQ(cut.violations, 0);
  const CutRun uncut = run_cut(c.file, 0, 0);
  EXPECT_GT(cut.time_hits, uncut.time_hits);  // a cut after a step's solves ends cuts nothing
  ASSERT_TRUE(uncut.loop.converged) << c.file << ": final error " << uncut.loop.final_feature_error;
  EXPECT_TRUE(cut.loop.converged) << c.file << " with every " << c.every << "th step cut at read "
                                  << c.reads << ": final error " << cut.loop.final_feature_error
                                  << " (" << cut.cuts << " cuts, " << cut.stuck << " steps stuck)";
  const double stretch = c.every >= 2 ? static_cast<double>(c.every) / (c.every - 1) : 1.0;
  constexpr double kSlackS = 3.0;
  EXPECT_LE(cut.loop.time_to_converge, uncut.loop.time_to_converge * stretch + kSlackS)
      << c.file << " with every " << c.every << "th step cut at read " << c.reads << " ("
      << cut.stuck << " steps stuck)";
  RecordProperty("time_to_converge_uncut_s", std::to_string(uncut.loop.time_to_converge));
  RecordProperty("time_to_converge_cut_s", std::to_string(cut.loop.time_to_converge));
}

INSTANTIATE_TEST_SUITE_P(Scenarios,
                         CutSteps,
                         ::testing::Values(CutCase{"5.3-auto-collision.yaml", 2, 2},
                                           CutCase{"5.3-auto-collision.yaml", 3, 12},
                                           CutCase{"5.3-auto-collision.yaml", 7, 8},
                                           CutCase{"5.3-auto-collision.yaml", 7, 20},
                                           CutCase{"5.5-auto-external-collision.yaml", 2, 2},
                                           CutCase{"5.5-auto-external-collision.yaml", 5, 12},
                                           CutCase{"harvest-two-arms.yaml", 2, 2},
                                           CutCase{"harvest-two-arms.yaml", 4, 3},
                                           CutCase{"harvest-two-arms.yaml", 4, 12},
                                           CutCase{"harvest-two-arms.yaml", 7, 3},
                                           CutCase{"harvest-one-arm.yaml", 2, 2},
                                           CutCase{"harvest-one-arm.yaml", 4, 12}),
                         [](const ::testing::TestParamInfo<CutCase>& param_info) {
                           std::string name = param_info.param.file;
                           name = name.substr(0, name.size() - std::string(".yaml").size());
                           for (char& ch : name)
                             ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return name + "_every" + std::to_string(param_info.param.every) +
                                  "_read" + std::to_string(param_info.param.reads);
                         });

}  // namespace
