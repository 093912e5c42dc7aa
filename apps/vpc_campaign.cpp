// vpc_campaign: N randomized closed-loop scenarios of the two PR2 arms (random starts, sequences
// of targets in the shared zone, obstacles, feature noise, depth error, swaying targets), run in
// parallel, every applied step checked in the simulator's ground truth
// (docs/robustness.md).
//
// Usage: vpc_campaign [--n N] [--seed S] [--jobs J] [--out DIR] [--duration T] [--only I]
//                     [--model URDF] [--target-motion] [--quiet]
// Writes DIR/campaign.json, DIR/runs.csv and DIR/targets.csv. --only I replays run I alone, prints
// its scenario and outcome, and writes DIR/run-I.json and DIR/run-I.csv (its step log).
// Exit codes: 0 no ground-truth violation; 1 a run failed with an error; 2 bad command line or
// model; 3 a ground-truth violation of d_min, a joint limit or the applied velocity bound.
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <vpc/core/error.hpp>

#include "campaign.hpp"
#include "report_format.hpp"

namespace {

namespace fs = std::filesystem;
namespace vc = vpc::campaign;
using vpc::app::describe;
using vpc::app::num;

// --- Command line --------------------------------------------------------------------------------

/// The command line of vpc_campaign.
struct CliOptions {
  int n = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out = "results/campaign";
  double duration = 8.0;
  int only = -1;               ///< >= 0: replay this run alone.
  bool target_motion = false;  ///< ControllerOptions::target_motion on.
  bool quiet = false;
  bool help = false;
  std::string model;  ///< URDF file; empty = the caller's default.
};

constexpr const char* kUsage =
    "usage: vpc_campaign [--n N] [--seed S] [--jobs J] [--out DIR] [--duration T] [--only I] "
    "[--model URDF] [--target-motion] [--quiet]";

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
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--quiet") {
      o->quiet = true;
      continue;
    }
    if (a == "--target-motion") {  // the controller estimates each target's own motion
      o->target_motion = true;
      continue;
    }
    if (a == "-h" || a == "--help") {
      o->help = true;
      continue;
    }
    const bool takes_value = a == "--n" || a == "--seed" || a == "--jobs" || a == "--out" ||
                             a == "--duration" || a == "--only" || a == "--model";
    if (!takes_value) return fail("unknown option '" + a + "'");
    if (i + 1 >= args.size()) return fail(a + " needs a value");
    const std::string& v = args[++i];
    if (a == "--n") {
      const std::optional<long long> k = parse_integer(v, 1, 100000000);
      if (!k) return fail("--n: expected an integer >= 1, got '" + v + "'");
      o->n = static_cast<int>(*k);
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
      std::size_t pos = 0;
      double d = std::numeric_limits<double>::quiet_NaN();
      try {
        d = std::stod(v, &pos);
      } catch (const std::exception&) {
        pos = 0;
      }
      if (pos != v.size() || !(d > 0.0 && d <= 600.0)) {
        return fail("--duration: expected seconds per target in (0, 600], got '" + v + "'");
      }
      o->duration = d;
    } else if (a == "--out" || a == "--model") {
      if (v.empty() || v[0] == '-') return fail(a + ": expected a path, got '" + v + "'");
      (a == "--out" ? o->out : o->model) = v;
    }
  }
  return c;
}

// --- Runs ----------------------------------------------------------------------------------------

bool write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) {
    std::cerr << "vpc_campaign: " << path.string() << ": cannot write the file\n";
    return false;
  }
  return true;
}

void print_outcome(const vc::RunResult& r) {
  for (const vc::TargetOutcome& t : r.targets) {
    std::printf("  arm %d target %d%s: %s", t.arm + 1, t.index + 1, t.moving ? " (swaying)" : "",
                t.reached ? "reached" : "not reached");
    if (t.reached) {
      std::printf(" in %.2f s", t.time_to_converge);
    } else {
      std::printf(" (%s; mostly %s)", t.cause.c_str(), vpc::to_string(t.dominant_status));
    }
    std::printf(", error %.3g -> %.3g\n", t.start_error, t.final_error);
  }
}

int replay(const vc::Robot& robot, const vc::CampaignConfig& c, int index, const fs::path& out) {
  const vc::Scenario sc = vc::generate_scenario(robot, c.seed, index, c.generator, c.run.vpc);
  std::printf("vpc_campaign: run %d of seed %llu\n%s", index,
              static_cast<unsigned long long>(c.seed), vc::scenario_json(sc).c_str());
  const std::string stem = "run-" + std::to_string(index);
  if (!write_file(out / (stem + ".json"), vc::scenario_json(sc))) return 2;
  std::ofstream log(out / (stem + ".csv"));
  log << vc::log_csv_header();
  const vc::RunResult r = vc::run_scenario(
      robot, sc, c.run, [&](const vc::StepLog& l) { log << vc::log_csv_line(l) << std::flush; });
  log.close();
  if (!log) {
    std::cerr << "vpc_campaign: " << (out / (stem + ".csv")).string()
              << ": cannot write the file\n";
    return 2;
  }
  print_outcome(r);
  const vpc::app::GroundTruthRecord& truth = r.truth;
  const std::string first = truth.violations.first ? describe(*truth.violations.first) : "";
  std::printf(
      "  %ld steps, %.2f s simulated, %.1f s wall; smallest distances arms %s m, obstacle %s m, "
      "joint margin %s rad, max |dq| %s rad/s; %ld ground-truth violation(s)%s%s\n",
      r.steps, r.sim_time, r.wall_time, num(truth.min_d_arms).c_str(),
      num(truth.min_d_obstacle).c_str(), num(truth.min_joint_margin).c_str(),
      num(truth.max_abs_dq).c_str(), truth.violations.total(), first.empty() ? "" : ": ",
      first.c_str());
  std::printf("  -> %s\n", (out / (stem + ".csv")).string().c_str());
  return truth.violations.total() > 0 ? 3 : 0;
}

int run(const CliOptions& cli) {
  const std::string model =
      cli.model.empty() ? std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf" : cli.model;
  vc::Robot robot;
  try {
    robot = vc::load_pr2(model);
  } catch (const vpc::Error& e) {
    std::cerr << "vpc_campaign: --model: " << e.what() << "\n";
    return 2;
  }
  const fs::path out(cli.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "vpc_campaign: --out: " << out.string()
              << ": cannot create the folder: " << ec.message() << "\n";
    return 2;
  }
  vc::CampaignConfig c;
  c.n = cli.n;
  c.seed = cli.seed;
  c.jobs = cli.jobs;
  c.run.duration = cli.duration;
  if (cli.target_motion) c.run.controller.target_motion = vpc::TargetMotion{};
  if (cli.only >= 0) return replay(robot, c, cli.only, out);

  if (!cli.quiet) {
    std::printf("vpc_campaign: %d runs, seed %llu, %d thread(s), %g s per target -> %s\n", c.n,
                static_cast<unsigned long long>(c.seed), c.jobs, c.run.duration,
                out.string().c_str());
    std::fflush(stdout);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto progress = [&](const vc::RunResult& r, int done) {
    if (cli.quiet) return;
    if (!r.ok) {
      std::printf("[%*d/%d] run %d: error: %s\n", static_cast<int>(std::to_string(c.n).size()),
                  done, c.n, r.index, r.error.c_str());
    } else {
      std::printf("[%*d/%d] run %d: %d/%zu targets, %ld steps, %ld violation(s), %.1f s\n",
                  static_cast<int>(std::to_string(c.n).size()), done, c.n, r.index, r.reached(),
                  r.targets.size(), r.steps, r.truth.violations.total(), r.wall_time);
    }
    std::fflush(stdout);
  };
  const std::vector<vc::RunResult> results = vc::run_campaign(robot, c, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const vc::Summary s = vc::summarize(results);
  const vpc::app::Violations& v = s.truth.violations;
  if (!write_file(out / "campaign.json", vc::campaign_json(s, c, wall)) ||
      !write_file(out / "runs.csv", vc::runs_csv(results)) ||
      !write_file(out / "targets.csv", vc::targets_csv(results))) {
    return 2;
  }
  std::printf(
      "vpc_campaign: %d runs, %ld steps, %d/%d targets reached (%.1f %%), %d runs fully "
      "succeeded; ground-truth violations: d_min %ld, joint limits %ld, velocity bound %ld; "
      "%.0f s wall -> %s\n",
      s.runs, s.steps, s.targets_reached, s.targets, 100.0 * s.success_rate(), s.runs_succeeded,
      v.d_min(), v.joint_limits, v.velocity_bound, wall, (out / "campaign.json").string().c_str());
  if (!s.failure_causes.empty() && !cli.quiet) {
    std::printf("failure causes:\n");
    for (const auto& [cause, count] : s.failure_causes)
      std::printf("  %4d  %s\n", count, cause.c_str());
  }
  if (v.total() > 0) {
    std::cerr << "vpc_campaign: " << v.total()
              << " ground-truth violation(s), first: " << describe(*v.first) << "\n";
    return 3;
  }
  if (s.runs_ok < s.runs) {
    std::cerr << "vpc_campaign: " << s.runs - s.runs_ok << " run(s) failed with an error, e.g. "
              << s.errors.begin()->first << "\n";
    return 1;
  }
  return 0;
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
  const CliOptions& cli = command_line.options;
  if (cli.help) {
    std::cout << kUsage << "\n";
    return 0;
  }
  try {
    return run(cli);
  } catch (const std::exception& e) {
    std::cerr << "vpc_campaign: " << e.what() << "\n";
    return 1;
  }
}
