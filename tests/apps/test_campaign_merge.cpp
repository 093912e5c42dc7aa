// Tests of vpc_campaign's faults and shards (apps/campaign/campaign_faults.hpp,
// campaign_summary.hpp, campaign_merge.hpp): a faulted campaign run as one process and as two
// shards merged gives the same figures, exactly; the step-time percentiles are those of the
// histograms; a merge refuses shards of another campaign or with overlapping scenarios, naming the
// shard and the key; a target lost for longer than the controller waits has its own failure cause.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign.hpp"
#include "report_format.hpp"

namespace {

namespace fs = std::filesystem;
namespace vc = vpc::campaign;
using ::testing::HasSubstr;

const vc::Robot& merge_robot() {
  static const vc::Robot r = vc::load_pr2(std::string(VPC_MODELS_DIR) + "/pr2_arms.urdf");
  return r;
}

// A fresh folder under the system's temporary folder.
fs::path fresh_folder(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("vpc_test_campaign_merge_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

// Runs c and writes its outputs into dir, as vpc_campaign does; returns its summary.
vc::Summary run_into(const vc::CampaignConfig& c, const fs::path& dir) {
  const std::vector<vc::RunResult> results = vc::run_campaign(merge_robot(), c);
  const vc::Summary s = vc::summarize(results);
  write_text(dir / "campaign.json", vc::campaign_json(s, c, 1.0));
  write_text(dir / "runs.csv", vc::runs_csv(results));
  write_text(dir / "targets.csv", vc::targets_csv(results));
  return s;
}

// The lines of a campaign.json without those that depend on the machine or on the sharding.
std::string deterministic_lines(const std::string& json) {
  std::istringstream in(json);
  std::string line, out;
  while (std::getline(in, line)) {
    bool keep = true;
    for (const char* key :
         {"\"shards\"", "\"step_time_ms\"", "\"step_time_us\"", "\"deadline_overruns\"",
          "\"deadline_overruns_cpu\"", "\"wall_time_s\""}) {
      keep = keep && line.find(key) == std::string::npos;
    }
    if (keep) out += line + "\n";
  }
  return out;
}

// runs.csv without its wall_time_s column (the tenth; the nine before it are numbers).
std::string without_wall_time(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    std::size_t from = 0;
    for (int k = 0; k < 9; ++k) from = line.find(',', from) + 1;
    out += line.substr(0, from) + line.substr(line.find(',', from) + 1) + "\n";
  }
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Rates high enough that four short runs meet every kind of fault.
vc::CampaignConfig faulted_campaign() {
  vc::CampaignConfig c;
  c.seed = 7;
  c.jobs = 2;
  c.run.duration = 0.6;
  vc::apply_fault_preset(c.run);
  c.run.faults.occlusion_rate = 0.05;
  c.run.faults.loss_rate = 0.03;
  c.run.faults.outlier_rate = 0.03;
  c.run.faults.delay_rate = 0.3;
  c.run.faults.joint_noise_std = 1e-5;  // with violations of the joint limits, probably
  return c;
}

TEST(CampaignMerge, ShardsReproduceTheSingleProcessCampaign) {
  vc::CampaignConfig c = faulted_campaign();
  c.first = 0;
  c.n = 4;
  const fs::path single = fresh_folder("single"), a = fresh_folder("a"), b = fresh_folder("b");
  const vc::Summary one = run_into(c, single);
  c.n = 2;
  const vc::Summary sa = run_into(c, a);
  c.first = 2;
  const vc::Summary sb = run_into(c, b);

  // The faults happened, and the controller met them.
  const vpc::FaultCounts& f = one.faults.injected;
  EXPECT_GT(one.steps, 80);
  EXPECT_GT(f.occlusions, 0);
  EXPECT_GT(f.losses, 0);
  EXPECT_GT(f.outliers, 0);
  EXPECT_GT(f.delayed_frames, 0);
  EXPECT_EQ(f.frames, 2 * one.steps);
  EXPECT_GT(one.faults.steps_on_prediction, 0);
  EXPECT_GT(one.faults.outliers_rejected, 0);
  EXPECT_EQ(one.runs_ok, 4);

  // Shards given in any order: the figures of the single process, exactly.
  const vc::MergedCampaign m = vc::merge_campaigns({b.string(), a.string()});
  const vc::Summary& s = m.record.summary;
  EXPECT_EQ(s.shards, 2);
  EXPECT_EQ(s.scenarios, (vc::ScenarioRanges{{0, 4}}));
  EXPECT_EQ(s.steps, one.steps);
  EXPECT_EQ(s.targets_reached, one.targets_reached);
  EXPECT_EQ(s.time_to_converge, one.time_to_converge);
  EXPECT_EQ(s.moving_rms_error, one.moving_rms_error);
  EXPECT_EQ(s.moving_final_error, one.moving_final_error);
  EXPECT_EQ(s.truth.min_d_arms, one.truth.min_d_arms);
  EXPECT_EQ(s.truth.min_d_obstacle, one.truth.min_d_obstacle);
  EXPECT_EQ(s.truth.min_joint_margin, one.truth.min_joint_margin);
  EXPECT_EQ(s.truth.max_abs_dq, one.truth.max_abs_dq);
  EXPECT_EQ(s.truth.violations.total(), one.truth.violations.total());
  EXPECT_EQ(s.truth.violations.first.has_value(), one.truth.violations.first.has_value());
  EXPECT_TRUE(s.faults == one.faults);
  EXPECT_EQ(s.status_counts, one.status_counts);
  EXPECT_EQ(s.source_counts, one.source_counts);
  EXPECT_EQ(s.failure_causes, one.failure_causes);
  EXPECT_EQ(s.zero_reasons, one.zero_reasons);
  EXPECT_EQ(s.sim_time_ns, one.sim_time_ns);
  EXPECT_EQ(m.record.wall_time_s, 2.0);
  const std::string merged_json = vc::campaign_json(s, m.record.config, 1.0);
  const std::string single_json = read_text(single / "campaign.json");
  EXPECT_EQ(deterministic_lines(merged_json), deterministic_lines(single_json));
  EXPECT_THAT(single_json, HasSubstr("\"faults\": {"));
  EXPECT_THAT(single_json, HasSubstr("\"deadline_overruns\": "));
  EXPECT_THAT(single_json, HasSubstr("\"deadline_overruns_cpu\": "));
  EXPECT_EQ(m.targets_csv, read_text(single / "targets.csv"));
  EXPECT_EQ(without_wall_time(m.runs_csv), without_wall_time(read_text(single / "runs.csv")));

  // A campaign.json read back is the summary it was written from.
  const vc::CampaignRecord back = vc::read_campaign_json(single_json, "single");
  EXPECT_EQ(back.summary.time_to_converge, one.time_to_converge);
  EXPECT_TRUE(back.summary.faults == one.faults);
  EXPECT_EQ(back.summary.step_times.us, one.step_times.us);
  EXPECT_EQ(vc::fault_values(back.config.run), vc::fault_values(c.run));

  // The step times: the merge's histogram is the shards' together, and its percentiles are those
  // of the sample the histograms hold.
  vc::StepTimes both = sa.step_times;
  both += sb.step_times;
  EXPECT_EQ(s.step_times.us, both.us);
  std::vector<double> sample;
  for (const vc::StepTimes* h : {&sa.step_times, &sb.step_times}) {
    for (const auto& [us, n] : h->us)
      sample.insert(sample.end(), n, 1e-3 * static_cast<double>(us));
  }
  EXPECT_EQ(static_cast<long>(sample.size()), s.steps);
  for (const double p : {0.0, 0.5, 0.9, 0.99, 1.0}) {
    EXPECT_EQ(s.step_times.percentile_ms(p), vpc::app::percentile(sample, p)) << p;
  }
}

// The percentiles of a histogram are those of its sample, ties and interpolation included.
TEST(CampaignMerge, StepTimePercentilesAreThoseOfTheSample) {
  vc::StepTimes h;
  std::vector<double> sample;
  for (const double s : {0.0021, 0.0021, 0.0150004, 0.0009996, 0.0030001, 0.25, 0.0021}) {
    h.add(s);
    sample.push_back(1e-3 * static_cast<double>(std::llround(s * 1e6)));
  }
  EXPECT_EQ(h.count(), 7);
  EXPECT_EQ(h.us.at(2100), 3);
  EXPECT_EQ(h.us.at(1000), 1);  // rounded to the nearest microsecond
  for (const double p : {0.0, 0.1, 0.5, 0.75, 0.99, 1.0}) {
    EXPECT_EQ(h.percentile_ms(p), vpc::app::percentile(sample, p)) << p;
  }
  EXPECT_TRUE(std::isnan(vc::StepTimes{}.percentile_ms(0.5)));
}

// A shard folder with a campaign.json of config c over the scenarios r and CSVs to match.
fs::path fake_shard(const std::string& name,
                    const vc::CampaignConfig& c,
                    const vc::ScenarioRanges& r) {
  const fs::path dir = fresh_folder(name);
  vc::Summary s;
  s.scenarios = r;
  s.runs = s.runs_ok = vc::scenario_count(r);
  write_text(dir / "campaign.json", vc::campaign_json(s, c, 1.0));
  std::string runs = vc::runs_csv_header();
  for (int k = 0; k < s.runs; ++k) runs += "run\n";
  write_text(dir / "runs.csv", runs);
  write_text(dir / "targets.csv", vc::targets_csv_header());
  return dir;
}

void expect_merge_error(const std::vector<fs::path>& dirs, const std::vector<std::string>& texts) {
  std::vector<std::string> d;
  for (const fs::path& p : dirs) d.push_back(p.string());
  try {
    vc::merge_campaigns(d);
    ADD_FAILURE() << "merged; expected an error";
  } catch (const vc::MergeError& e) {
    for (const std::string& t : texts) EXPECT_THAT(e.what(), HasSubstr(t));
  }
}

TEST(CampaignMerge, RefusesShardsOfAnotherCampaignOrOverlapping) {
  const vc::CampaignConfig c = faulted_campaign();
  const fs::path a = fake_shard("fa", c, {{0, 2}});
  const fs::path b = fake_shard("fb", c, {{2, 4}});
  const vc::MergedCampaign ok = vc::merge_campaigns({a.string(), b.string()});
  EXPECT_EQ(ok.record.summary.runs, 4);
  EXPECT_EQ(std::count(ok.runs_csv.begin(), ok.runs_csv.end(), '\n'), 5);

  vc::CampaignConfig other = c;
  other.seed = 8;
  expect_merge_error(
      {a, fake_shard("seed", other, {{2, 4}})},
      {"shard " + (fs::temp_directory_path() / "vpc_test_campaign_merge_seed").string(),
       "seed = 8 differs from 7 in shard " + a.string()});
  other = c;
  other.run.faults.loss_rate = 0.004;
  expect_merge_error({a, fake_shard("loss", other, {{2, 4}})},
                     {"faults.options.loss_rate = 0.004 differs from 0.03"});
  other = c;
  other.run.controller.outlier_gate.reset();
  expect_merge_error({a, fake_shard("gate", other, {{2, 4}})},
                     {"faults.options.outlier_gate = 0 differs from 0.2"});
  other = c;
  other.run.controller.max_time_s = 0.003;
  expect_merge_error({a, fake_shard("deadline", other, {{2, 4}})},
                     {"deadline_s = 0.003 differs from 1"});
  other = c;
  other.run.duration = 8.0;
  expect_merge_error({a, fake_shard("duration", other, {{2, 4}})},
                     {"duration_per_target_s = 8 differs from 0.6"});
  other = c;
  other.run.tolerance = 2e-3;
  expect_merge_error({a, fake_shard("tolerance", other, {{2, 4}})}, {"tolerance = 0.002"});
  other = c;
  other.run.controller.strategy.arms = vpc::ArmSplit::WhileApart;
  expect_merge_error({a, fake_shard("arms", other, {{2, 4}})},
                     {"arms = while_apart differs from in_turn"});
  other = c;
  const bool real = c.run.vpc.depth == vpc::DepthPolicy::Real;
  other.run.vpc.depth = real ? vpc::DepthPolicy::Desired : vpc::DepthPolicy::Real;
  expect_merge_error(
      {a, fake_shard("depth", other, {{2, 4}})},
      {real ? "depth = desired differs from real" : "depth = real differs from desired"});
  other = c;
  other.run.vpc.control_horizon = c.run.vpc.control_horizon == 4 ? 2 : 4;
  expect_merge_error({a, fake_shard("nc", other, {{2, 4}})},
                     {"control_horizon = " + std::to_string(other.run.vpc.control_horizon) +
                      " differs from " + std::to_string(c.run.vpc.control_horizon)});
  other = c;
  other.run.controller.target_motion = vpc::TargetMotion{};
  expect_merge_error({a, fake_shard("motion", other, {{2, 4}})},
                     {"target_motion = 1 differs from 0"});
  other = c;
  other.run.wall_clock = true;
  expect_merge_error({a, fake_shard("clock", other, {{2, 4}})},
                     {"deadline_clock = steady differs from thread_cpu"});
  expect_merge_error({a, fake_shard("overlap", c, {{1, 3}})},
                     {"its scenarios [1, 3) overlap the scenarios [0, 2) of shard " + a.string()});
  expect_merge_error({a, a}, {"overlap"});
  expect_merge_error({fake_shard("gaps", c, {{0, 2}, {6, 8}}), fake_shard("between", c, {{3, 5}})},
                     {"its scenarios [3, 5) fall between the scenarios [0, 2), [6, 8)"});
  // Files that cannot be read or do not match their campaign.json.
  const fs::path missing = fresh_folder("missing");
  expect_merge_error({a, missing}, {(missing / "campaign.json").string(), "cannot read the file"});
  const fs::path bad = fake_shard("badcsv", c, {{2, 4}});
  write_text(bad / "runs.csv", vc::runs_csv_header() + "run\n");
  expect_merge_error({a, bad}, {"runs.csv: 1 lines after the header; campaign.json says 2"});
  write_text(bad / "runs.csv", "run,completed\n");
  expect_merge_error({a, bad}, {"runs.csv: its header is not that of this version's runs.csv"});
  write_text(bad / "campaign.json", "{\"seed\": 7}\n");
  expect_merge_error({a, bad}, {"campaign.json: jobs: missing"});
  write_text(bad / "campaign.json", "[1, 2\n");
  expect_merge_error({a, bad}, {"campaign.json: not a campaign.json document"});
}

// A target lost for good holds its arm (TargetLost) and fails with a cause of its own; every
// constraint holds meanwhile.
TEST(CampaignFaults, ATargetLostForGoodHasItsOwnFailureCause) {
  const vc::Scenario sc = vc::generate_scenario(merge_robot(), 1, 0);
  vc::RunOptions ro;
  ro.duration = 1.0;
  ro.faults.loss_rate = 1.0;
  ro.faults.loss_max_periods = 100000;  // lost from the first period to the end
  const vc::RunResult r = vc::run_scenario(merge_robot(), sc, ro);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_FALSE(r.targets.empty());
  for (const vc::TargetOutcome& t : r.targets) {
    EXPECT_FALSE(t.reached);
    EXPECT_EQ(t.cause, "target lost: the arm was held (TargetLost) in the last second");
    EXPECT_EQ(t.dominant_status, vpc::StepStatus::TargetLost);
  }
  EXPECT_EQ(r.faults.target_lost_steps, r.steps);
  EXPECT_EQ(r.faults.held_arms, 2 * r.steps);
  EXPECT_GE(r.faults.injected.losses, 2);  // one per arm and segment
  EXPECT_EQ(r.faults.injected.lost_periods, 2 * r.steps);
  EXPECT_EQ(r.truth.violations.total(), 0);
  EXPECT_EQ(r.truth.max_abs_dq, 0.0);  // both arms held still
}

// The fault keys: the preset turns every kind on; an unknown key or a bad value is named.
TEST(CampaignFaults, KeysAreReadAndCheckedByName) {
  vc::RunOptions ro;
  EXPECT_FALSE(ro.faults.any());
  vc::apply_fault_preset(ro);
  EXPECT_GT(ro.faults.occlusion_rate, 0.0);
  EXPECT_GT(ro.faults.loss_rate, 0.0);
  EXPECT_GT(ro.faults.outlier_rate, 0.0);
  EXPECT_GT(ro.faults.delay_rate, 0.0);
  EXPECT_GT(ro.faults.joint_noise_std, 0.0);
  EXPECT_GT(ro.faults.loss_max_periods, ro.controller.max_lost_periods);
  ASSERT_TRUE(ro.controller.outlier_gate.has_value());
  EXPECT_LT(*ro.controller.outlier_gate, ro.faults.outlier_min);
  EXPECT_EQ(vc::check_faults(ro), "");
  EXPECT_EQ(vc::set_fault_key(ro, "delay_max_periods", "3"), "");
  EXPECT_EQ(ro.faults.delay_max_periods, 3);
  EXPECT_EQ(vc::set_fault_key(ro, "outlier_gate", "0"), "");
  EXPECT_FALSE(ro.controller.outlier_gate.has_value());
  EXPECT_THAT(vc::set_fault_key(ro, "occlusion", "0.1"),
              HasSubstr("unknown key 'faults.occlusion'; expected faults.<key> with a key among "
                        "occlusion_rate, occlusion_max_periods, loss_rate"));
  EXPECT_THAT(vc::set_fault_key(ro, "loss_rate", "often"),
              HasSubstr("faults.loss_rate: expected a number, got 'often'"));
  EXPECT_THAT(vc::set_fault_key(ro, "loss_max_periods", "2.5"),
              HasSubstr("faults.loss_max_periods: expected an integer number of periods"));
  EXPECT_EQ(vc::set_fault_key(ro, "loss_rate", "1.5"), "");
  EXPECT_THAT(vc::check_faults(ro), HasSubstr("loss_rate = 1.5; expected a probability in [0, 1]"));
  ro.faults.loss_rate = 0.0;
  EXPECT_EQ(vc::set_fault_key(ro, "outlier_gate", "-1"), "");
  EXPECT_THAT(vc::check_faults(ro), HasSubstr("faults.outlier_gate = -1; expected a finite"));
}

// The controller plans for the injected joint noise, whatever the order of the keys, unless
// planned_joint_noise_std is given; campaign.json writes both.
TEST(CampaignFaults, TheControllerPlansForTheInjectedJointNoiseUnlessToldOtherwise) {
  vc::RunOptions ro;
  vc::apply_fault_preset(ro);
  vc::plan_for_joint_noise(ro, {});
  EXPECT_EQ(ro.vpc.joint_noise_std, ro.faults.joint_noise_std);
  for (const bool planned_first : {true, false}) {
    vc::RunOptions r;
    std::vector<std::string> keys = {"planned_joint_noise_std", "joint_noise_std"};
    std::vector<std::string> values = {"0", "2e-4"};
    if (!planned_first) {
      std::swap(keys[0], keys[1]);
      std::swap(values[0], values[1]);
    }
    for (std::size_t i = 0; i < keys.size(); ++i) {
      EXPECT_EQ(vc::set_fault_key(r, keys[i], values[i]), "");
    }
    vc::plan_for_joint_noise(r, keys);
    EXPECT_EQ(r.faults.joint_noise_std, 2e-4);
    EXPECT_EQ(r.vpc.joint_noise_std, 0.0) << "planned first: " << planned_first;
    EXPECT_EQ(vc::check_faults(r), "");
  }
  vc::RunOptions r;
  EXPECT_EQ(vc::set_fault_key(r, "joint_noise_std", "3e-4"), "");
  vc::plan_for_joint_noise(r, {"joint_noise_std"});
  EXPECT_EQ(r.vpc.joint_noise_std, 3e-4);
  bool written = false;
  for (const auto& [key, value] : vc::fault_values(r)) {
    if (key == "planned_joint_noise_std") written = value == 3e-4;
  }
  EXPECT_TRUE(written);
  EXPECT_EQ(vc::set_fault_key(r, "planned_joint_noise_std", "-1"), "");
  EXPECT_THAT(vc::check_faults(r),
              HasSubstr("faults.planned_joint_noise_std = -1; expected a finite standard "
                        "deviation >= 0 rad"));
}

}  // namespace
