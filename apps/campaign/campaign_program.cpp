// run_command() (campaign_program.hpp): a campaign, a replay or a merge, with its files and its
// printed figures.
#include "campaign_program.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <vpc/core/error.hpp>

#include "campaign.hpp"
#include "report_format.hpp"

namespace vpc::campaign {
namespace {

namespace fs = std::filesystem;
namespace vc = vpc::campaign;
using vpc::app::describe;
using vpc::app::num;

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

/// Creates the output folder; false (with a message) if it cannot.
bool make_folder(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (!ec) return true;
  std::cerr << "vpc_campaign: --out: " << out.string()
            << ": cannot create the folder: " << ec.message() << "\n";
  return false;
}

/// Prints the figures of a campaign (or a merge) written to out; returns the exit code.
int report(const vc::Summary& s, double wall, const fs::path& out, bool quiet) {
  const vpc::app::Violations& v = s.truth.violations;
  std::printf(
      "vpc_campaign: %d runs, %ld steps, %d/%d targets reached (%.1f %%), %d runs fully "
      "succeeded; ground-truth violations: d_min %ld, joint limits %ld, velocity bound %ld; "
      "%ld deadline overrun(s), %ld of them in CPU time; %.0f s wall -> %s\n",
      s.runs, s.steps, s.targets_reached, s.targets, 100.0 * s.success_rate(), s.runs_succeeded,
      v.d_min(), v.joint_limits, v.velocity_bound, s.deadline_overruns, s.deadline_overruns_cpu,
      wall, (out / "campaign.json").string().c_str());
  const vpc::FaultCounts& f = s.faults.injected;
  if (f.occlusions + f.losses + f.outliers + f.delayed_frames > 0 && !quiet) {
    std::printf(
        "faults: %ld occlusions (%ld point-periods), %ld losses (%ld periods), %ld outliers "
        "(%ld rejected), %ld late frames; %ld steps on prediction, %ld arm holds\n",
        f.occlusions, f.occluded_point_periods, f.losses, f.lost_periods, f.outliers,
        s.faults.outliers_rejected, f.delayed_frames, s.faults.steps_on_prediction,
        s.faults.held_arms);
  }
  if (!s.failure_causes.empty() && !quiet) {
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

/// --merge: the shards' outputs joined into out.
int merge(const CampaignCommand& cli) {
  vc::MergedCampaign m;
  try {
    m = vc::merge_campaigns(cli.merge);
  } catch (const vc::MergeError& e) {
    std::cerr << "vpc_campaign: --merge: " << e.what() << "\n";
    return 2;
  }
  const fs::path out(cli.out);
  if (!make_folder(out)) return 2;
  const vc::CampaignRecord& r = m.record;
  if (!write_file(out / "campaign.json", vc::campaign_json(r.summary, r.config, r.wall_time_s)) ||
      !write_file(out / "runs.csv", m.runs_csv) ||
      !write_file(out / "targets.csv", m.targets_csv)) {
    return 2;
  }
  if (!cli.quiet) {
    std::printf("vpc_campaign: merged %d shard(s), scenarios %s of seed %llu\n", r.summary.shards,
                vc::ranges_text(r.summary.scenarios).c_str(),
                static_cast<unsigned long long>(r.config.seed));
  }
  return report(r.summary, r.wall_time_s, out, cli.quiet);
}

}  // namespace

int run_command(const CampaignCommand& cli) {
  if (!cli.merge.empty()) return merge(cli);
  vc::Robot robot;
  try {
    robot = vc::load_pr2(cli.model);
  } catch (const vpc::Error& e) {
    std::cerr << "vpc_campaign: --model: " << e.what() << "\n";
    return 2;
  }
  const fs::path out(cli.out);
  if (!make_folder(out)) return 2;
  vc::CampaignConfig c;
  c.first = cli.first;
  c.n = cli.n;
  c.seed = cli.seed;
  c.jobs = cli.jobs;
  c.run = cli.run;
  if (cli.only >= 0) return replay(robot, c, cli.only, out);

  if (!cli.quiet) {
    const std::string range = c.first == 0 ? std::string()
                                           : " (scenarios " + std::to_string(c.first) + " .. " +
                                                 std::to_string(c.first + c.n - 1) + ")";
    std::printf(
        "vpc_campaign: %d runs%s, seed %llu, %d thread(s), %g s per target, deadline %g s%s "
        "-> %s\n",
        c.n, range.c_str(), static_cast<unsigned long long>(c.seed), c.jobs, c.run.duration,
        c.run.controller.max_time_s, c.run.faults.any() ? ", faults on" : "", out.string().c_str());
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
  if (!write_file(out / "campaign.json", vc::campaign_json(s, c, wall)) ||
      !write_file(out / "runs.csv", vc::runs_csv(results)) ||
      !write_file(out / "targets.csv", vc::targets_csv(results))) {
    return 2;
  }
  return report(s, wall, out, cli.quiet);
}

}  // namespace vpc::campaign
