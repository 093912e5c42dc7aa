// vpc_campaign: N randomized closed-loop scenarios of the two PR2 arms (random starts, sequences
// of targets in the shared zone, obstacles, feature noise, depth error, swaying targets), run in
// parallel, every applied step checked in the simulator's ground truth
// (docs/robustness.md).
//
// Usage: vpc_campaign [--n N] [--seed S] [--jobs J] [--out DIR] [--duration T] [--only I]
//                     [--model URDF] [--quiet]
// Writes DIR/campaign.json, DIR/runs.csv and DIR/targets.csv. --only I replays run I alone, prints
// its scenario and outcome, and writes DIR/run-I.json and DIR/run-I.csv (its step log).
// Exit codes: 0 no ground-truth violation; 1 a run failed with an error; 2 bad command line or
// model; 3 a ground-truth violation of d_min, a joint limit or the applied velocity bound.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <vpc/core/error.hpp>

#include "campaign.hpp"

namespace {

namespace fs = std::filesystem;
namespace vc = vpc::campaign;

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
  std::printf(
      "  %ld steps, %.2f s simulated, %.1f s wall; smallest distances arms %s m, obstacle %s m, "
      "joint margin %s rad, max |dq| %s rad/s; %ld ground-truth violation(s)%s%s\n",
      r.steps, r.sim_time, r.wall_time, vc::num(r.min_d_arms).c_str(),
      vc::num(r.min_d_obstacle).c_str(), vc::num(r.min_joint_margin).c_str(),
      vc::num(r.max_abs_dq).c_str(), r.violations.total(), r.violations.first.empty() ? "" : ": ",
      r.violations.first.c_str());
  std::printf("  -> %s\n", (out / (stem + ".csv")).string().c_str());
  return r.violations.total() > 0 ? 3 : 0;
}

int run(const vc::CliOptions& cli) {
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
                  r.targets.size(), r.steps, r.violations.total(), r.wall_time);
    }
    std::fflush(stdout);
  };
  const std::vector<vc::RunResult> results = vc::run_campaign(robot, c, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const vc::Summary s = vc::summarize(results);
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
      s.violations.d_min(), s.violations.joint_limits, s.violations.velocity_bound, wall,
      (out / "campaign.json").string().c_str());
  if (!s.failure_causes.empty() && !cli.quiet) {
    std::printf("failure causes:\n");
    for (const auto& [cause, count] : s.failure_causes)
      std::printf("  %4d  %s\n", count, cause.c_str());
  }
  if (s.violations.total() > 0) {
    std::cerr << "vpc_campaign: " << s.violations.total()
              << " ground-truth violation(s), first: " << s.violations.first << "\n";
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
  vc::CliOptions cli;
  cli.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string error;
  if (!vc::parse_cli(std::vector<std::string>(argv + 1, argv + argc), &cli, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  if (cli.help) {
    std::cout << vc::kUsage << "\n";
    return 0;
  }
  try {
    return run(cli);
  } catch (const std::exception& e) {
    std::cerr << "vpc_campaign: " << e.what() << "\n";
    return 1;
  }
}
