// vpc_campaign: N randomized closed-loop scenarios of the two PR2 arms (random starts, sequences
// of targets in the shared zone, obstacles, feature noise, depth error, swaying targets), run in
// parallel, every applied step checked in the simulator's ground truth
// (docs/campaigns.md).
//
// Usage: vpc_campaign [--n N] [--seed-range A:B] [--seed S] [--jobs J] [--out DIR] [--duration T]
//                     [--deadline S] [--faults] [--set faults.KEY=VALUE ...] [--only I]
//                     [--model URDF] [--target-motion | --static-model] [--arms MODE]
//                     [--depth desired|real] [--control-horizon N]
//                     [--wall-clock] [--quiet]
//        vpc_campaign --merge DIR1 DIR2 ... [--out DIR] [--quiet]
// Writes DIR/campaign.json, DIR/runs.csv and DIR/targets.csv for scenarios 0 .. N-1 (or A .. B-1).
// --faults injects vision faults and joint noise at the preset rates
// (apps/campaign/campaign_faults.cpp), which --set faults.KEY=VALUE overrides; the controller plans
// for the injected joint noise unless faults.planned_joint_noise_std says otherwise. --deadline S
// is the controller's deadline per step (1 s), on the thread's CPU time (--wall-clock: on the
// steady clock).
// --only I replays run I alone, prints its scenario and outcome, and writes DIR/run-I.json and
// DIR/run-I.csv (its step log). --merge joins the outputs of shards of one campaign (run with
// --seed-range) into the outputs one process would have written.
// Exit codes: 0 no ground-truth violation; 1 a run failed with an error; 2 bad command line,
// model or shards; 3 a ground-truth violation of d_min, a joint limit or the applied velocity
// bound.
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>

#include "campaign.hpp"
#include "campaign_program.hpp"
#include "report_format.hpp"

namespace {

namespace fs = std::filesystem;
namespace vc = vpc::campaign;
using vpc::app::describe;
using vpc::app::num;

// --- Command line --------------------------------------------------------------------------------

/// The command line of vpc_campaign: what to do (campaign_program.hpp), and --help.
struct CliOptions : vc::CampaignCommand {
  bool help = false;
};

constexpr const char* kUsage =
    "usage: vpc_campaign [--n N] [--seed-range A:B] [--seed S] [--jobs J] [--out DIR] "
    "[--duration T] [--deadline S] [--faults] [--set faults.KEY=VALUE] [--only I] "
    "[--model URDF] [--target-motion | --static-model] [--arms MODE] [--depth desired|real] "
    "[--control-horizon N] [--wall-clock] [--quiet]; or: "
    "vpc_campaign "
    "--merge DIR... [--out DIR] [--quiet]";

/// What --help prints after the usage line.
constexpr const char* kHelp =
    "  --n N              scenarios 0 .. N-1 (1000)\n"
    "  --seed-range A:B   scenarios A .. B-1 instead (0 <= A < B; not with --n)\n"
    "  --seed S           campaign seed, an integer in [0, 2^64) (1)\n"
    "  --jobs J           threads; the results do not depend on J (the cores)\n"
    "  --out DIR          output folder (results/campaign)\n"
    "  --duration T       simulated seconds per target, in (0, 600] (8)\n"
    "  --deadline S       the controller's deadline per step, seconds in (0, 60] (1)\n"
    "  --faults           inject occlusions, lost targets, outliers, late frames and joint\n"
    "                     noise at the preset rates, with the controller's outlier gate\n"
    "  --set faults.KEY=VALUE  one fault key, after the preset (the keys are below)\n"
    "  --only I           replay run I alone and write its step log\n"
    "  --model URDF       the robot description (models/pr2_arms.urdf)\n"
    "  --target-motion    the controller estimates each target's own motion\n"
    "  --static-model     the controller takes every target as static (the default)\n"
    "  --arms MODE        how the arms are split: in_turn (the default), while_apart or never\n"
    "  --depth D          the predictor's depth: real (measured, the default) or desired (z*)\n"
    "  --control-horizon N  the free inputs, 0 (every input) .. 5 (3)\n"
    "  --wall-clock       the deadline on the steady clock, as on a robot (default: the thread's\n"
    "                     CPU time, so that the machine's load cuts no step)\n"
    "  --quiet            no line per run\n"
    "  --merge DIR...     merge the outputs of shards (run with --seed-range) into --out\n"
    "Writes DIR/campaign.json, runs.csv and targets.csv (docs/campaigns.md). Exit codes: 0 no\n"
    "ground-truth violation, 1 a run failed, 2 bad command line, model or shard, 3 a violation.";

/// The number `text` if all of it is one.
std::optional<double> parse_real(const std::string& text) {
  std::size_t pos = 0;
  double d = std::numeric_limits<double>::quiet_NaN();
  try {
    d = std::stod(text, &pos);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (pos != text.size()) return std::nullopt;
  return d;
}

/// The integer `text` if it is one in [lo, hi].
std::optional<long long> parse_integer(const std::string& text, long long lo, long long hi) {
  if (text.empty()) return std::nullopt;
  std::size_t pos = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &pos, 10);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (pos != text.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

/// The command line, or (error non-empty) why it is not one.
struct CommandLine {
  CliOptions options;
  std::string error;  ///< one line naming the option and the expected value.
};

/// @brief Parses the arguments (without the program name) over the defaults `o`.
CommandLine parse_cli(const std::vector<std::string>& args, CliOptions defaults) {
  CommandLine c{std::move(defaults), {}};
  CliOptions* o = &c.options;
  const auto fail = [&](const std::string& what) {
    c.error = "vpc_campaign: " + what + "; " + kUsage;
    return c;
  };
  std::set<std::string> given;                            // the options on the command line
  std::vector<std::pair<std::string, std::string>> sets;  // --set faults.KEY=VALUE, in order
  bool faults = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    given.insert(a);
    if (a == "--quiet") {
      o->quiet = true;
      continue;
    }
    if (a == "--target-motion") {  // the controller estimates each target's own motion
      o->run.controller.target_motion = vpc::TargetMotion{};
      continue;
    }
    if (a == "--static-model") {  // the controller takes every target as static
      o->run.controller.target_motion.reset();
      continue;
    }
    if (a == "--wall-clock") {  // the deadline on the steady clock, as on a robot
      o->run.wall_clock = true;
      continue;
    }
    if (a == "--faults") {
      faults = true;
      continue;
    }
    if (a == "-h" || a == "--help") {
      o->help = true;
      continue;
    }
    if (a == "--merge") {
      for (; i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0; ++i) {
        o->merge.push_back(args[i + 1]);
      }
      if (o->merge.empty()) return fail("--merge: expected the folders of one or more shards");
      continue;
    }
    const bool takes_value = a == "--n" || a == "--seed" || a == "--jobs" || a == "--out" ||
                             a == "--duration" || a == "--only" || a == "--model" ||
                             a == "--deadline" || a == "--seed-range" || a == "--set" ||
                             a == "--arms" || a == "--depth" || a == "--control-horizon";
    if (!takes_value) return fail("unknown option '" + a + "'");
    if (i + 1 >= args.size()) return fail(a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--n") {
      const std::optional<long long> k = parse_integer(v, 1, 100000000);
      if (!k) return fail("--n: expected an integer >= 1, got '" + v + "'");
      o->first = 0;
      o->n = static_cast<int>(*k);
    } else if (a == "--seed-range") {
      const std::size_t colon = v.find(':');
      const std::optional<long long> lo = colon == std::string::npos
                                              ? std::nullopt
                                              : parse_integer(v.substr(0, colon), 0, 100000000);
      const std::optional<long long> hi = colon == std::string::npos
                                              ? std::nullopt
                                              : parse_integer(v.substr(colon + 1), 0, 100000000);
      if (!lo || !hi || *lo >= *hi) {
        return fail(
            "--seed-range: expected A:B, scenarios A .. B-1 with 0 <= A < B <= 100000000, "
            "got '" +
            v + "'");
      }
      o->first = static_cast<int>(*lo);
      o->n = static_cast<int>(*hi - *lo);
    } else if (a == "--set") {
      const std::size_t eq = v.find('=');
      if (v.rfind("faults.", 0) != 0 || eq == std::string::npos) {
        return fail("--set: expected faults.KEY=VALUE with KEY among " + vc::fault_key_list() +
                    ", got '" + v + "'");
      }
      sets.emplace_back(v.substr(7, eq - 7), v.substr(eq + 1));
    } else if (a == "--arms") {
      const std::optional<vpc::ArmSplit> split = vpc::app::arms_from_name(v);
      if (!split) return fail("--arms: expected in_turn, while_apart or never, got '" + v + "'");
      o->run.controller.strategy.arms = *split;
    } else if (a == "--depth") {
      const std::optional<vpc::DepthPolicy> depth = vpc::app::depth_from_name(v);
      if (!depth) return fail("--depth: expected real or desired, got '" + v + "'");
      o->run.vpc.depth = *depth;
    } else if (a == "--control-horizon") {
      const std::optional<long long> k = parse_integer(v, 0, o->run.vpc.horizon);
      if (!k) {
        return fail("--control-horizon: expected an integer in [0, " +
                    std::to_string(o->run.vpc.horizon) + "], got '" + v + "'");
      }
      o->run.vpc.control_horizon = static_cast<int>(*k);
    } else if (a == "--deadline") {
      const std::optional<double> d = parse_real(v);
      if (!d || !(*d > 0.0 && *d <= 60.0)) {
        return fail("--deadline: expected seconds per controller step in (0, 60], got '" + v + "'");
      }
      o->run.controller.max_time_s = *d;
    } else if (a == "--jobs") {
      const std::optional<long long> k = parse_integer(v, 1, 4096);
      if (!k) return fail("--jobs: expected an integer in [1, 4096], got '" + v + "'");
      o->jobs = static_cast<int>(*k);
    } else if (a == "--only") {
      const std::optional<long long> k = parse_integer(v, 0, 100000000);
      if (!k) return fail("--only: expected a run index >= 0, got '" + v + "'");
      o->only = static_cast<int>(*k);
    } else if (a == "--seed") {
      std::size_t pos = 0;
      unsigned long long s = 0;
      bool good = !v.empty() && std::isdigit(static_cast<unsigned char>(v[0]));
      if (good) {
        try {
          s = std::stoull(v, &pos, 10);
        } catch (const std::exception&) {
          good = false;
        }
      }
      if (!good || pos != v.size()) {
        return fail("--seed: expected an integer in [0, 2^64), got '" + v + "'");
      }
      o->seed = static_cast<std::uint64_t>(s);
    } else if (a == "--duration") {
      const std::optional<double> d = parse_real(v);
      if (!d || !(*d > 0.0 && *d <= 600.0)) {
        return fail("--duration: expected seconds per target in (0, 600], got '" + v + "'");
      }
      o->run.duration = *d;
    } else if (a == "--out" || a == "--model") {
      if (v.empty() || v[0] == '-') return fail(a + ": expected a path, got '" + v + "'");
      (a == "--out" ? o->out : o->model) = v;
    }
  }
  if (given.count("--target-motion") > 0 && given.count("--static-model") > 0) {
    return fail("--target-motion and --static-model both given; give one of them");
  }
  if (given.count("--n") > 0 && given.count("--seed-range") > 0) {
    return fail("--n and --seed-range both given; --n N is --seed-range 0:N, give one of them");
  }
  if (!o->merge.empty()) {
    for (const std::string& g : given) {
      if (g != "--merge" && g != "--out" && g != "--quiet") {
        return fail("--merge takes the shards' folders, --out and --quiet only; got " + g +
                    " (the shards' campaign.json hold their options)");
      }
    }
  }
  if (faults) vc::apply_fault_preset(o->run);  // the preset first, then the overrides
  std::vector<std::string> keys_set;
  for (const auto& [key, value] : sets) {
    const std::string why = vc::set_fault_key(o->run, key, value);
    if (!why.empty()) return fail("--set: " + why);
    keys_set.push_back(key);
  }
  vc::plan_for_joint_noise(o->run, keys_set);
  const std::string why = vc::check_faults(o->run);
  if (!why.empty()) return fail("--set: " + why);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CliOptions defaults;
  defaults.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const CommandLine command_line =
      parse_cli(std::vector<std::string>(argv + 1, argv + argc), defaults);
  if (!command_line.error.empty()) {
    std::cerr << command_line.error << "\n";
    return 2;
  }
  CliOptions cli = command_line.options;
  if (cli.model.empty()) cli.model = std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf";
  if (cli.help) {
    std::cout << kUsage << "\n" << kHelp << "\nFault keys: " << vc::fault_key_list() << "\n";
    return 0;
  }
  try {
    return vc::run_command(cli);
  } catch (const std::exception& e) {
    std::cerr << "vpc_campaign: " << e.what() << "\n";
    return 1;
  }
}
