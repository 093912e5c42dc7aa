/// @file
/// @brief The runs of vpc_campaign: one scenario in closed loop against the ground-truth
/// simulator, every applied step checked in its ground truth (ground_truth.hpp), each arm working
/// through its sequence of targets; and the campaign, its runs spread over a thread pool and
/// collected by index, so that the figures do not depend on the number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <vpc/control/controller_options.hpp>
#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/simulation/fault_injection.hpp>
#include <vpc/solver/step_result.hpp>

#include "campaign_generator.hpp"
#include "campaign_tally.hpp"
#include "ground_truth.hpp"
#include "options.hpp"

namespace vpc::campaign {

/// How a run is simulated and judged.
struct RunOptions {
  double duration = 8.0;    ///< simulated time allowed per target, s.
  double tolerance = 1e-3;  ///< a static target is reached when its true (noise-free) feature
                            ///< error max |s - s*| <= tolerance + noise_factor * noise std.
  double noise_factor = 3.0;
  double tracking_tolerance = 0.02;  ///< a swaying target is reached when the true error stays
                                     ///< <= tracking_tolerance + noise_factor * noise std ...
  double tracking_hold = 0.5;        ///< ... for this long, s.
  double stall_window = 1.0;         ///< failure analysis: the error of the last window (s) ...
  double stall_progress = 0.8;       ///< ... fell below this fraction: "still converging".
  double active_margin = 0.01;       ///< a constraint within this (m, rad) of its bound is active.
  VpcOptions vpc;                    ///< the library's defaults
  ControllerOptions controller = app::campaign_controller_options();  ///< 1 s deadline
  /// The clock the controller reads its deadline on. false (the default): the thread's CPU time,
  /// so that no load of the machine cuts a step and the step budget ends every step at the same
  /// point (a run repeats exactly, under any load, with any --jobs). true (--wall-clock): the
  /// steady clock, as on a robot, where a loaded machine cuts the steps it delays.
  bool wall_clock = false;
  /// The faults injected between the simulator and the controller (none by default); the
  /// injector of each segment is seeded from (seed, scenario index, segment).
  FaultOptions faults;
  double overrun_margin = 1e-3;  ///< a step longer than controller.max_time_s + this (s) is a
                                 ///< deadline overrun.
};

/// How campaign.json names RunOptions::wall_clock: "steady" or "thread_cpu".
inline const char* deadline_clock_name(const RunOptions& ro) {
  return ro.wall_clock ? "steady" : "thread_cpu";
}

/// Every StepStatus (or CommandSource) the library names: the values 0, 1, ... up to the first
/// one whose to_string() is "unknown", so that a status added to the library is counted too.
template <typename Enum>
std::vector<Enum> known_values() {
  std::vector<Enum> v;
  for (int k = 0; k < 64; ++k) {
    const Enum e = static_cast<Enum>(k);
    if (std::string(to_string(e)) == "unknown") break;
    v.push_back(e);
  }
  return v;
}

/// Counts per status or command source.
using StatusCounts = std::map<StepStatus, long>;
using SourceCounts = std::map<CommandSource, long>;

/// What happened to one target of a sequence.
struct TargetOutcome {
  int arm = 0;
  int index = 0;  ///< position in the arm's sequence.
  bool moving = false;
  bool reached = false;
  double time_to_converge = std::numeric_limits<double>::quiet_NaN();  ///< from its start, s.
  double start_error = 0.0;  ///< true feature error when it was set.
  double final_error = 0.0;  ///< true feature error when it was reached or abandoned.
  double rms_error = 0.0;    ///< RMS of the true feature error over the target's last
                             ///< RunOptions::tracking_hold for a swaying target (its tracking
                             ///< error), the last stall_window for a static one.
  std::string cause;         ///< for a target not reached: why (docs/campaigns.md).
  StepStatus dominant_status = StepStatus::Solved;  ///< most frequent status while it was active.
};

/// One step of a run, for the log of a replayed run (--only).
struct StepLog {
  double t = 0.0;
  std::array<VecX, kArms> q;  ///< true joints per arm.
  std::array<int, kArms> target{};
  std::array<double, kArms> error{};  ///< true feature error per arm.
  app::TrueDistances d;               ///< true distances.
  double joint_margin = 0.0;          ///< the smallest true joint margin.
  StepStatus status = StepStatus::Solved;
  CommandSource source = CommandSource::Zero;
  double step_ms = 0.0;
  double max_abs_dq = 0.0;
  int evaluations = 0;
  std::string message;       ///< the controller's explanation of a status other than Solved.
  int predicted_points = 0;  ///< StepResult::predicted_points, outliers, held_arms.
  int outliers = 0;
  int held_arms = 0;
};

/// Result of one run.
struct RunResult {
  int index = 0;
  bool ok = false;    ///< the run completed (no exception).
  std::string error;  ///< the exception's message otherwise.
  int obstacles = 0;
  int moving = 0;
  double noise_std = 0.0;
  int attempts = 0;
  long steps = 0;
  double sim_time = 0.0;
  double wall_time = 0.0;
  app::GroundTruthRecord truth;  ///< the ground truth's violations and extremes.
  std::vector<TargetOutcome> targets;
  StatusCounts status_counts;
  SourceCounts source_counts;
  std::map<std::string, long> zero_reasons;  ///< steps with a zero command, by controller message.
  StepTimes step_times;                      ///< wall time of every step.
  long deadline_overruns = 0;      ///< steps longer than the deadline + RunOptions::overrun_margin.
  long deadline_overruns_cpu = 0;  ///< of those, the steps whose thread CPU time was longer too:
                                   ///< the controller's own overruns; in the others the process
                                   ///< was not running (other work on the machine).
  FaultTally faults;               ///< the faults injected and what the controller did with them.

  int reached() const;
  bool succeeded() const { return ok && reached() == static_cast<int>(targets.size()); }
};

/// The controller's message without its figures (numbers become '#', the largest violation and
/// its row are dropped), so that the steps with the same reason are counted together.
std::string message_kind(const std::string& message);

/// @brief Runs a scenario in closed loop: at every period, measure, check the ground truth, step
/// the controller, apply its command. Each arm works through its sequence: when its target is
/// reached (or its time is up) the next one is given to the controller (VpcController::
/// set_target) and a new simulator is built from the current joints and time. The run ends when
/// every arm is through its sequence, so it lasts at most (longest sequence) x duration of
/// simulated time, and each step at most the solver's budget of wall time.
/// @param[in] on_step  optional, called after every controller step.
RunResult run_scenario(const Robot& robot,
                       const Scenario& sc,
                       const RunOptions& ro = {},
                       const std::function<void(const StepLog&)>& on_step = {});

/// A campaign: which scenarios (first .. first + n - 1), how many threads, how they are run.
struct CampaignConfig {
  int first = 0;
  int n = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  GeneratorOptions generator;
  RunOptions run;
};

/// Generates and runs scenario i; never throws (an exception becomes RunResult::error).
RunResult run_one(const Robot& robot, const CampaignConfig& c, int i);

/// @brief Runs scenarios c.first .. c.first + c.n - 1 on c.jobs threads; results by index
/// (independent of jobs).
/// @param[in] progress  optional, called (serialised) after each run with the number done.
std::vector<RunResult> run_campaign(
    const Robot& robot,
    const CampaignConfig& c,
    const std::function<void(const RunResult&, int)>& progress = {});

}  // namespace vpc::campaign
