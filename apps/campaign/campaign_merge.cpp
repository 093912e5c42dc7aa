#include "campaign_merge.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "campaign_faults.hpp"
#include "report_format.hpp"

namespace vpc::campaign {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A campaign.json document: its members by key path, each read or named in a MergeError.
class JsonDoc {
 public:
  JsonDoc(const std::string& text, std::string name) : name_(std::move(name)) {
    try {
      root_ = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw MergeError(name_ + ": not a campaign.json document: " + e.what());
    }
    if (!root_.IsMap()) throw MergeError(name_ + ": not a campaign.json document (no object)");
  }

  /// The member `path` (keys joined by '.'), which must exist.
  YAML::Node at(const std::string& path) const {
    YAML::Node n = root_;
    std::size_t from = 0;
    for (;;) {
      const std::size_t dot = path.find('.', from);
      const std::string key = path.substr(from, dot == std::string::npos ? dot : dot - from);
      const YAML::Node& parent = n;  // const: a lookup never adds the key
      if (!parent.IsMap()) fail(path, "missing");
      const YAML::Node child = parent[key];
      if (!child.IsDefined()) fail(path, "missing");
      n.reset(child);  // rebinds n (assignment would overwrite the parent's value in the tree)
      if (dot == std::string::npos) return n;
      from = dot + 1;
    }
  }

  /// The scalar `node` (at `path`) as T.
  template <typename T>
  T as(const YAML::Node& node, const std::string& path, const char* expected) const {
    if (!node.IsScalar()) fail(path, std::string("expected ") + expected);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(path, std::string("expected ") + expected + ", got '" + node.Scalar() + "'");
    }
  }
  template <typename T>
  T as(const std::string& path, const char* expected) const {
    return as<T>(at(path), path, expected);
  }
  /// A number; null (how campaign.json writes inf) reads +inf.
  double real(const YAML::Node& node, const std::string& path) const {
    return node.IsNull() ? kInf : as<double>(node, path, "a number");
  }
  double real(const std::string& path) const { return real(at(path), path); }
  long integer(const std::string& path) const { return as<long>(path, "an integer"); }

  /// An array of numbers.
  std::vector<double> reals(const std::string& path) const {
    const YAML::Node n = at(path);
    if (!n.IsSequence()) fail(path, "expected an array of numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) {
      v.push_back(real(n[i], path + "[" + std::to_string(i) + "]"));
    }
    return v;
  }

  /// An object of counts, by key (zero counts left out).
  template <typename Count>
  std::map<std::string, Count> counts(const std::string& path) const {
    const YAML::Node n = at(path);
    if (!n.IsMap()) fail(path, "expected an object of counts");
    std::map<std::string, Count> m;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      const Count c = as<Count>(kv.second, path + "." + key, "an integer count");
      if (c != 0) m[key] = c;
    }
    return m;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw MergeError(name_ + ": " + path + ": " + problem);
  }

 private:
  std::string name_;
  YAML::Node root_;
};

/// Counts by the names of Enum's values (to_string()), back into Enum keys.
template <typename Enum>
std::map<Enum, long> by_enum(const JsonDoc& d,
                             const std::string& path,
                             const std::map<std::string, long>& m) {
  std::map<Enum, long> out;
  for (const auto& [name, count] : m) {
    bool known = false;
    for (Enum e : known_values<Enum>()) {
      if (name != to_string(e)) continue;
      out[e] = count;
      known = true;
    }
    if (!known) d.fail(path + "." + name, "not a name this version of vpc knows");
  }
  return out;
}

void read_config(const JsonDoc& d, CampaignConfig& c) {
  c.seed = d.as<std::uint64_t>("seed", "an integer in [0, 2^64)");
  c.jobs = static_cast<int>(d.integer("jobs"));
  RunOptions& ro = c.run;
  ro.duration = d.real("duration_per_target_s");
  ro.tolerance = d.real("tolerance");
  ro.tracking_tolerance = d.real("tracking_tolerance");
  ro.controller.target_motion.reset();  // on by default: the document says which
  if (d.as<bool>("target_motion", "true or false")) ro.controller.target_motion = TargetMotion{};
  const std::string arms = d.as<std::string>("arms", "in_turn, while_apart or never");
  const std::optional<ArmSplit> split = app::arms_from_name(arms);
  if (!split) d.fail("arms", "'" + arms + "'; expected in_turn, while_apart or never");
  ro.controller.strategy.arms = *split;
  const std::string depth = d.as<std::string>("depth", "real or desired");
  const std::optional<DepthPolicy> policy = app::depth_from_name(depth);
  if (!policy) d.fail("depth", "'" + depth + "'; expected real or desired");
  ro.vpc.depth = *policy;
  ro.vpc.control_horizon = static_cast<int>(d.integer("control_horizon"));
  ro.controller.max_time_s = d.real("deadline_s");
  const std::string clock = d.as<std::string>("deadline_clock", "thread_cpu or steady");
  if (clock != "thread_cpu" && clock != "steady") {
    d.fail("deadline_clock", "'" + clock + "'; expected thread_cpu or steady");
  }
  ro.wall_clock = clock == "steady";
  for (const std::string& key : fault_keys()) {
    const std::string path = "faults.options." + key;
    const YAML::Node n = d.at(path);
    const std::string why = set_fault_key(ro, key, d.as<std::string>(n, path, "a number"));
    if (!why.empty()) d.fail(path, why);
  }
}

void read_faults(const JsonDoc& d, FaultTally& f) {
  FaultCounts& i = f.injected;
  const std::string in = "faults.injected.", ctl = "faults.controller.";
  i.frames = d.integer(in + "frames");
  i.occlusions = d.integer(in + "occlusions");
  i.occluded_point_periods = d.integer(in + "occluded_point_periods");
  i.losses = d.integer(in + "losses");
  i.lost_periods = d.integer(in + "lost_periods");
  i.outliers = d.integer(in + "outliers");
  i.delayed_frames = d.integer(in + "delayed_frames");
  i.delay_periods = d.integer(in + "delay_periods");
  f.steps_on_prediction = d.integer(ctl + "steps_on_prediction");
  f.predicted_points = d.integer(ctl + "predicted_points");
  f.outliers_rejected = d.integer(ctl + "outliers_rejected");
  f.held_arms = d.integer(ctl + "held_arms");
  f.target_lost_steps = d.integer(ctl + "target_lost_steps");
}

void read_truth(const JsonDoc& d, app::GroundTruthRecord& t) {
  app::Violations& v = t.violations;
  v.d_min_arms = d.integer("violations.d_min_arms");
  v.d_min_obstacle = d.integer("violations.d_min_obstacle");
  v.d_min_self = d.integer("violations.d_min_self");
  v.joint_limits = d.integer("violations.joint_limits");
  v.velocity_bound = d.integer("violations.velocity_bound");
  const std::string g = "statistics.ground_truth.";
  v.velocity_bound_arms = d.integer(g + "velocity_bound_arms");
  t.min_d_arms = d.real(g + "min_d_arms");
  t.min_d_obstacle = d.real(g + "min_d_obstacle");
  t.min_d_self = d.real(g + "min_d_self");
  t.min_joint_margin = d.real(g + "min_joint_margin");
  t.max_abs_dq = d.real(g + "max_abs_dq");
  const YAML::Node first = d.at(g + "first");
  if (first.IsNull()) return;
  const std::string kind = d.as<std::string>(g + "first.kind", "a violation kind");
  app::Violation f;
  bool known = false;
  for (app::ViolationKind k :
       {app::ViolationKind::ArmDistance, app::ViolationKind::ObstacleDistance,
        app::ViolationKind::SelfDistance, app::ViolationKind::JointLimit,
        app::ViolationKind::VelocityBound}) {
    if (kind != violation_kind_key(k)) continue;
    f.kind = k;
    known = true;
  }
  if (!known) d.fail(g + "first.kind", "unknown violation kind '" + kind + "'");
  f.value = d.real(g + "first.value");
  f.t = d.real(g + "first.t");
  v.first = f;
}

ScenarioRanges read_ranges(const JsonDoc& d) {
  const YAML::Node n = d.at("scenarios");
  if (!n.IsSequence()) d.fail("scenarios", "expected an array of [first, end] ranges");
  ScenarioRanges r;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string path = "scenarios[" + std::to_string(i) + "]";
    if (!n[i].IsSequence() || n[i].size() != 2) d.fail(path, "expected [first, end]");
    const int first = d.as<int>(n[i][0], path, "an integer");
    const int end = d.as<int>(n[i][1], path, "an integer");
    if (first < 0 || end <= first) d.fail(path, "expected 0 <= first < end");
    r.emplace_back(first, end);
  }
  if (r.empty()) d.fail("scenarios", "expected at least one range of scenarios");
  return r;
}

void read_summary(const JsonDoc& d, Summary& s) {
  s.scenarios = read_ranges(d);
  s.shards = static_cast<int>(d.integer("shards"));
  s.runs = static_cast<int>(d.integer("runs"));
  s.runs_ok = static_cast<int>(d.integer("runs_completed"));
  s.runs_succeeded = static_cast<int>(d.integer("runs_succeeded"));
  s.steps = d.integer("steps");
  s.targets = static_cast<int>(d.integer("targets"));
  s.targets_reached = static_cast<int>(d.integer("targets_reached"));
  s.moving_targets = static_cast<int>(d.integer("moving_targets.targets"));
  s.moving_reached = static_cast<int>(d.integer("moving_targets.reached"));
  s.moving_rms_error = d.reals("statistics.moving_rms_error");
  s.moving_final_error = d.reals("statistics.moving_final_error");
  read_truth(d, s.truth);
  s.runs_with_violations = static_cast<int>(d.integer("violations.runs"));
  s.time_to_converge = d.reals("statistics.time_to_converge_s");
  for (const auto& [us, n] : d.counts<long>("statistics.step_time_us")) {
    std::size_t pos = 0;
    long long t = -1;
    try {
      t = std::stoll(us, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos == 0 || pos != us.size() || t < 0) {
      d.fail("statistics.step_time_us." + us, "expected microseconds, an integer >= 0");
    }
    s.step_times.us[t] = n;
  }
  s.deadline_overruns = d.integer("deadline_overruns");
  s.deadline_overruns_cpu = d.integer("deadline_overruns_cpu");
  read_faults(d, s.faults);
  s.status_counts = by_enum<StepStatus>(d, "status_counts", d.counts<long>("status_counts"));
  s.source_counts = by_enum<CommandSource>(d, "source_counts", d.counts<long>("source_counts"));
  s.failure_causes = d.counts<int>("failure_causes");
  s.failure_status = d.counts<int>("failure_dominant_status");
  s.errors = d.counts<int>("run_errors");
  s.zero_reasons = d.counts<long>("zero_command_reasons");
  s.sim_time_ns = d.as<long long>("statistics.sim_time_ns", "an integer");
  if (scenario_count(s.scenarios) != s.runs) {
    d.fail("runs", std::to_string(s.runs) + " runs, but the scenarios " + ranges_text(s.scenarios) +
                       " are " + std::to_string(scenario_count(s.scenarios)));
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw MergeError(path.string() + ": cannot read the file");
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

/// The lines of a CSV file after its header, which must be `header`; `lines` of them.
std::string csv_body(const std::filesystem::path& path, const std::string& header, long lines) {
  const std::string text = read_file(path);
  if (text.compare(0, header.size(), header) != 0) {
    throw MergeError(path.string() + ": its header is not that of this version's " +
                     path.filename().string());
  }
  std::string body = text.substr(header.size());
  if (lines >= 0 && std::count(body.begin(), body.end(), '\n') != lines) {
    throw MergeError(path.string() + ": " +
                     std::to_string(std::count(body.begin(), body.end(), '\n')) +
                     " lines after the header; campaign.json says " + std::to_string(lines));
  }
  return body;
}

/// "" if the configurations agree, else the first key that differs, with both values.
std::string config_difference(const CampaignConfig& a, const CampaignConfig& b) {
  const auto differs = [](const std::string& key, const std::string& x, const std::string& y) {
    return key + " = " + y + " differs from " + x;
  };
  if (a.seed != b.seed) return differs("seed", std::to_string(a.seed), std::to_string(b.seed));
  const std::vector<std::pair<std::string, std::pair<double, double>>> reals = {
      {"duration_per_target_s", {a.run.duration, b.run.duration}},
      {"tolerance", {a.run.tolerance, b.run.tolerance}},
      {"tracking_tolerance", {a.run.tracking_tolerance, b.run.tracking_tolerance}},
      {"deadline_s", {a.run.controller.max_time_s, b.run.controller.max_time_s}},
      {"target_motion",
       {a.run.controller.target_motion ? 1.0 : 0.0, b.run.controller.target_motion ? 1.0 : 0.0}},
  };
  if (a.run.controller.strategy.arms != b.run.controller.strategy.arms) {
    return differs("arms", app::arms_name(a.run.controller.strategy.arms),
                   app::arms_name(b.run.controller.strategy.arms));
  }
  if (a.run.vpc.depth != b.run.vpc.depth) {
    return differs("depth", app::depth_name(a.run.vpc.depth), app::depth_name(b.run.vpc.depth));
  }
  if (a.run.vpc.control_horizon != b.run.vpc.control_horizon) {
    return differs("control_horizon", std::to_string(a.run.vpc.control_horizon),
                   std::to_string(b.run.vpc.control_horizon));
  }
  if (a.run.wall_clock != b.run.wall_clock) {
    return differs("deadline_clock", deadline_clock_name(a.run), deadline_clock_name(b.run));
  }
  for (const auto& [key, v] : reals) {
    if (v.first != v.second)
      return differs(key, app::format_exact(v.first), app::format_exact(v.second));
  }
  const auto fa = fault_values(a.run), fb = fault_values(b.run);
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].second != fb[i].second) {
      return differs("faults.options." + fa[i].first, app::format_exact(fa[i].second),
                     app::format_exact(fb[i].second));
    }
  }
  return "";
}

}  // namespace

CampaignRecord read_campaign_json(const std::string& text, const std::string& name) {
  const JsonDoc d(text, name);
  CampaignRecord r;
  read_config(d, r.config);
  read_summary(d, r.summary);
  r.wall_time_s = d.real("wall_time_s");
  const std::string why = check_faults(r.config.run);
  if (!why.empty()) d.fail("faults.options", why);
  return r;
}

MergedCampaign merge_campaigns(const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  if (dirs.empty()) throw MergeError("no shard to merge; expected at least one folder");
  struct Shard {
    std::string dir;
    CampaignRecord record;
  };
  std::vector<Shard> shards;
  for (const std::string& dir : dirs) {
    const fs::path json = fs::path(dir) / "campaign.json";
    shards.push_back({dir, read_campaign_json(read_file(json), json.string())});
  }
  // The same campaign: every shard's configuration is the first one's.
  for (std::size_t k = 1; k < shards.size(); ++k) {
    const std::string why = config_difference(shards[0].record.config, shards[k].record.config);
    if (!why.empty()) {
      throw MergeError("shard " + shards[k].dir + ": " + why + " in shard " + shards[0].dir +
                       "; the shards of a merge must be of one campaign");
    }
  }
  // No scenario twice: the ranges of all shards, sorted, must not overlap.
  std::vector<std::pair<std::pair<int, int>, std::size_t>> ranges;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    for (const auto& r : shards[k].record.summary.scenarios) ranges.push_back({r, k});
  }
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t i = 1; i < ranges.size(); ++i) {
    const auto& [a, ka] = ranges[i - 1];
    const auto& [b, kb] = ranges[i];
    if (b.first < a.second) {
      throw MergeError("shard " + shards[kb].dir + ": its scenarios " + ranges_text({b}) +
                       " overlap the scenarios " + ranges_text({a}) + " of shard " +
                       shards[ka].dir + "; each scenario must be in one shard only");
    }
  }
  // In the order of their scenarios: the summaries' samples then follow one process's order.
  std::stable_sort(shards.begin(), shards.end(), [](const Shard& x, const Shard& y) {
    return x.record.summary.scenarios.front() < y.record.summary.scenarios.front();
  });
  for (std::size_t k = 1; k < shards.size(); ++k) {
    const ScenarioRanges& before = shards[k - 1].record.summary.scenarios;
    const ScenarioRanges& after = shards[k].record.summary.scenarios;
    if (before.back().second > after.front().first) {
      throw MergeError("shard " + shards[k].dir + ": its scenarios " + ranges_text(after) +
                       " fall between the scenarios " + ranges_text(before) + " of shard " +
                       shards[k - 1].dir +
                       "; merge shards whose scenarios follow each other (or all in one merge)");
    }
  }
  MergedCampaign m;
  m.record.config = shards[0].record.config;
  m.record.summary.shards = 0;
  m.runs_csv = runs_csv_header();
  m.targets_csv = targets_csv_header();
  for (const Shard& s : shards) {
    m.record.summary += s.record.summary;
    m.record.wall_time_s += s.record.wall_time_s;
    m.record.config.jobs = std::max(m.record.config.jobs, s.record.config.jobs);
    m.runs_csv += csv_body(fs::path(s.dir) / "runs.csv", runs_csv_header(), s.record.summary.runs);
    m.targets_csv +=
        csv_body(fs::path(s.dir) / "targets.csv", targets_csv_header(), s.record.summary.targets);
  }
  m.record.config.first = m.record.summary.scenarios.front().first;
  m.record.config.n = m.record.summary.runs;
  return m;
}

}  // namespace vpc::campaign
