#include "campaign_report.hpp"

#include <algorithm>
#include <sstream>
#include <utility>

#include "campaign_faults.hpp"
#include "json_writer.hpp"
#include "report_format.hpp"

namespace vpc::campaign {

using app::JsonWriter;
using app::num;
using app::percentile;

namespace {

constexpr JsonWriter::Layout kInline = JsonWriter::Layout::Inline;

/// The member `key`: the percentiles `ps` (name, p) of the sample v, on one line.
void stats(JsonWriter& w,
           const std::string& key,
           const std::vector<double>& v,
           const std::vector<std::pair<std::string, double>>& ps) {
  w.key(key);
  w.begin_object(kInline);
  for (const auto& [name, p] : ps) w.member(name, percentile(v, p));
  w.end_object();
}

/// The member `key`: the counts of m, on one line.
template <typename Count>
void counts(JsonWriter& w, const std::string& key, const std::map<std::string, Count>& m) {
  w.key(key);
  w.begin_object(kInline);
  for (const auto& [k, v] : m) w.member(k, v);
  w.end_object();
}

/// The member `key`: the fault options, the faults injected and the controller's counts.
void faults(JsonWriter& w, const std::string& key, const Summary& s, const CampaignConfig& c) {
  const FaultCounts& i = s.faults.injected;
  const FaultTally& f = s.faults;
  w.key(key);
  w.begin_object();
  w.key("options");
  w.begin_object(kInline);
  const JsonWriter::Numbers was = w.set_numbers(JsonWriter::Numbers::Exact);
  for (const auto& [k, v] : fault_values(c.run)) w.member(k, v);
  w.set_numbers(was);
  w.end_object();
  w.key("injected");
  w.begin_object(kInline);
  w.member("frames", i.frames);
  w.member("occlusions", i.occlusions);
  w.member("occluded_point_periods", i.occluded_point_periods);
  w.member("losses", i.losses);
  w.member("lost_periods", i.lost_periods);
  w.member("outliers", i.outliers);
  w.member("delayed_frames", i.delayed_frames);
  w.member("delay_periods", i.delay_periods);
  w.end_object();
  w.key("controller");
  w.begin_object(kInline);
  w.member("steps_on_prediction", f.steps_on_prediction);
  w.member("predicted_points", f.predicted_points);
  w.member("outliers_rejected", f.outliers_rejected);
  w.member("held_arms", f.held_arms);
  w.member("target_lost_steps", f.target_lost_steps);
  w.end_object();
  w.end_object();
}

/// The member `key`: what a merge needs beyond the counts, every number exact.
void statistics(JsonWriter& w, const std::string& key, const Summary& s) {
  const JsonWriter::Numbers was = w.set_numbers(JsonWriter::Numbers::Exact);
  w.key(key);
  w.begin_object();
  w.member("sim_time_ns", s.sim_time_ns);
  w.key("ground_truth");
  w.begin_object(kInline);
  w.member("min_d_arms", s.truth.min_d_arms);
  w.member("min_d_obstacle", s.truth.min_d_obstacle);
  w.member("min_d_self", s.truth.min_d_self);
  w.member("min_joint_margin", s.truth.min_joint_margin);
  w.member("max_abs_dq", s.truth.max_abs_dq);
  w.member("velocity_bound_arms", s.truth.violations.velocity_bound_arms);
  w.key("first");
  if (const auto& first = s.truth.violations.first) {
    w.begin_object(kInline);
    w.member("kind", violation_kind_key(first->kind));
    w.member("value", first->value);
    w.member("t", first->t);
    w.end_object();
  } else {
    w.null();
  }
  w.end_object();
  w.key("time_to_converge_s");
  w.numbers(s.time_to_converge);
  w.key("moving_rms_error");
  w.numbers(s.moving_rms_error);
  w.key("moving_final_error");
  w.numbers(s.moving_final_error);
  w.key("step_time_us");
  w.begin_object(kInline);
  for (const auto& [us, n] : s.step_times.us) w.member(std::to_string(us), n);
  w.end_object();
  w.end_object();
  w.set_numbers(was);
}

/// Every value of Enum the library names, with its count (0 if absent).
template <typename Enum>
std::map<std::string, long> every(const std::map<Enum, long>& m) {
  std::map<std::string, long> out;
  for (Enum k : known_values<Enum>()) {
    const auto it = m.find(k);
    out[to_string(k)] = it == m.end() ? 0 : it->second;
  }
  return out;
}

}  // namespace

const char* violation_kind_key(app::ViolationKind k) {
  switch (k) {
    case app::ViolationKind::ArmDistance:
      return "arm_distance";
    case app::ViolationKind::ObstacleDistance:
      return "obstacle_distance";
    case app::ViolationKind::SelfDistance:
      return "self_distance";
    case app::ViolationKind::JointLimit:
      return "joint_limit";
    case app::ViolationKind::VelocityBound:
      return "velocity_bound";
  }
  return "unknown";
}

std::string campaign_json(const Summary& s, const CampaignConfig& c, double wall_time_s) {
  const app::Violations& v = s.truth.violations;
  JsonWriter w(JsonWriter::Numbers::TenDigits);
  w.begin_object();
  w.member("n", scenario_count(s.scenarios));
  w.member("seed", c.seed);
  w.key("scenarios");
  w.begin_array(kInline);
  for (const auto& [first, end] : s.scenarios) {
    w.begin_array(kInline);
    w.value(first);
    w.value(end);
    w.end_array();
  }
  w.end_array();
  w.member("shards", s.shards);
  w.member("jobs", c.jobs);
  const JsonWriter::Numbers was = w.set_numbers(JsonWriter::Numbers::Exact);
  w.member("duration_per_target_s", c.run.duration);
  w.member("tolerance", c.run.tolerance);
  w.member("tracking_tolerance", c.run.tracking_tolerance);
  w.member("target_motion", c.run.controller.target_motion.has_value());
  w.member("arms", app::arms_name(c.run.controller.strategy.arms));
  w.member("depth", app::depth_name(c.run.vpc.depth));
  w.member("control_horizon", c.run.vpc.control_horizon);
  w.member("deadline_s", c.run.controller.max_time_s);
  w.member("deadline_clock", deadline_clock_name(c.run));
  w.set_numbers(was);
  w.member("runs", s.runs);
  w.member("runs_completed", s.runs_ok);
  w.member("runs_succeeded", s.runs_succeeded);
  w.member("steps", s.steps);
  w.member("simulated_time_s", s.sim_time());
  w.member("targets", s.targets);
  w.member("targets_reached", s.targets_reached);
  w.member("success_rate", s.success_rate());
  w.key("static_targets");
  w.begin_object(kInline);
  w.member("targets", s.targets - s.moving_targets);
  w.member("reached", s.targets_reached - s.moving_reached);
  w.end_object();
  w.key("moving_targets");
  w.begin_object(kInline);
  w.member("targets", s.moving_targets);
  w.member("reached", s.moving_reached);
  w.member("rms_error_median", percentile(s.moving_rms_error, 0.5));
  w.member("final_error_median", percentile(s.moving_final_error, 0.5));
  w.end_object();
  w.key("violations");
  w.begin_object(kInline);
  w.member("d_min", v.d_min());
  w.member("d_min_arms", v.d_min_arms);
  w.member("d_min_obstacle", v.d_min_obstacle);
  w.member("d_min_self", v.d_min_self);
  w.member("joint_limits", v.joint_limits);
  w.member("velocity_bound", v.velocity_bound);
  w.member("total", v.total());
  w.member("runs", s.runs_with_violations);
  w.key("first");
  if (v.first) {
    w.value(app::describe(*v.first));
  } else {
    w.null();
  }
  w.end_object();
  w.key("ground_truth_extremes");
  w.begin_object(kInline);
  w.member("min_d_arms", s.truth.min_d_arms);
  w.member("min_d_obstacle", s.truth.min_d_obstacle);
  w.member("min_d_self", s.truth.min_d_self);
  w.member("min_joint_margin", s.truth.min_joint_margin);
  w.member("max_abs_dq", s.truth.max_abs_dq);
  w.end_object();
  stats(w, "time_to_converge", s.time_to_converge, {{"median", 0.5}, {"p90", 0.9}, {"max", 1.0}});
  w.key("step_time_ms");
  w.begin_object(kInline);
  for (const auto& [name, p] :
       {std::pair<const char*, double>{"median", 0.5}, {"p99", 0.99}, {"max", 1.0}}) {
    w.member(name, s.step_times.percentile_ms(p));
  }
  w.end_object();
  w.member("deadline_overruns", s.deadline_overruns);
  w.member("deadline_overruns_cpu", s.deadline_overruns_cpu);
  faults(w, "faults", s, c);
  counts(w, "status_counts", every(s.status_counts));
  counts(w, "source_counts", every(s.source_counts));
  counts(w, "failure_causes", s.failure_causes);
  counts(w, "failure_dominant_status", s.failure_status);
  counts(w, "zero_command_reasons", s.zero_reasons);
  counts(w, "run_errors", s.errors);
  w.member("wall_time_s", wall_time_s);
  statistics(w, "statistics", s);
  w.end_object();
  return w.str();
}

std::string runs_csv_header() {
  return "run,completed,targets,reached,moving,obstacles,noise_std,steps,sim_time_s,wall_time_s,"
         "violations,v_d_min,v_joint_limits,v_velocity_bound,min_d_arms,min_d_obstacle,"
         "min_joint_margin,max_abs_dq,zero_commands,deadline_overruns,deadline_overruns_cpu,"
         "occlusions,"
         "occluded_point_periods,losses,lost_periods,outliers_injected,delayed_frames,"
         "steps_on_prediction,predicted_points,outliers_rejected,held_arms,target_lost_steps,"
         "statuses,first_failure,error\n";
}

std::string targets_csv_header() {
  return "run,arm,target,moving,reached,time_to_converge_s,start_error,final_error,cause,"
         "dominant_status\n";
}

std::string runs_csv(const std::vector<RunResult>& results) {
  std::ostringstream f;
  f << runs_csv_header();
  for (const RunResult& r : results) {
    std::string failure;
    for (const TargetOutcome& t : r.targets) {
      if (!t.reached) {
        failure = "arm " + std::to_string(t.arm + 1) + " target " + std::to_string(t.index + 1) +
                  ": " + t.cause;
        break;
      }
    }
    std::string err = r.error;
    std::replace(err.begin(), err.end(), '"', '\'');
    std::string statuses;
    for (const auto& [k, v] : r.status_counts) {
      statuses +=
          (statuses.empty() ? "" : ";") + std::string(to_string(k)) + ":" + std::to_string(v);
    }
    const auto zero = r.source_counts.find(CommandSource::Zero);
    const app::Violations& v = r.truth.violations;
    const FaultCounts& fi = r.faults.injected;
    f << r.index << "," << (r.ok ? 1 : 0) << "," << r.targets.size() << "," << r.reached() << ","
      << r.moving << "," << r.obstacles << "," << num(r.noise_std) << "," << r.steps << ","
      << num(r.sim_time) << "," << num(r.wall_time) << "," << v.total() << "," << v.d_min() << ","
      << v.joint_limits << "," << v.velocity_bound << "," << num(r.truth.min_d_arms) << ","
      << num(r.truth.min_d_obstacle) << "," << num(r.truth.min_joint_margin) << ","
      << num(r.truth.max_abs_dq) << "," << (zero == r.source_counts.end() ? 0L : zero->second)
      << "," << r.deadline_overruns << "," << r.deadline_overruns_cpu << "," << fi.occlusions << ","
      << fi.occluded_point_periods << "," << fi.losses << "," << fi.lost_periods << ","
      << fi.outliers << "," << fi.delayed_frames << "," << r.faults.steps_on_prediction << ","
      << r.faults.predicted_points << "," << r.faults.outliers_rejected << "," << r.faults.held_arms
      << "," << r.faults.target_lost_steps << ",\"" << statuses << "\",\"" << failure << "\",\""
      << err << "\"\n";
  }
  return f.str();
}

std::string targets_csv(const std::vector<RunResult>& results) {
  std::ostringstream f;
  f << targets_csv_header();
  for (const RunResult& r : results) {
    for (const TargetOutcome& t : r.targets) {
      f << r.index << "," << t.arm + 1 << "," << t.index + 1 << "," << (t.moving ? 1 : 0) << ","
        << (t.reached ? 1 : 0) << "," << num(t.time_to_converge) << "," << num(t.start_error) << ","
        << num(t.final_error) << ",\"" << t.cause << "\",\"" << to_string(t.dominant_status)
        << "\"\n";
    }
  }
  return f.str();
}

std::string log_csv_header() {
  std::string h =
      "t,target_arm1,target_arm2,error_arm1,error_arm2,d_arms,d_obstacle_arm1,d_obstacle_arm2,"
      "joint_margin,status,source,step_ms,evaluations,max_abs_dq,predicted_points,outliers,"
      "held_arms,message";
  for (int a = 1; a <= kArms; ++a) {
    for (int j = 1; j <= 7; ++j) h += ",q" + std::to_string(j) + "_arm" + std::to_string(a);
  }
  return h + "\n";
}
std::string log_csv_line(const StepLog& l) {
  std::ostringstream f;
  f << num(l.t) << "," << l.target[0] + 1 << "," << l.target[1] + 1 << "," << num(l.error[0]) << ","
    << num(l.error[1]) << "," << num(l.d.arms) << "," << num(l.d.obstacle[0]) << ","
    << num(l.d.obstacle[1]) << "," << num(l.joint_margin) << "," << to_string(l.status) << ","
    << to_string(l.source) << "," << num(l.step_ms) << "," << l.evaluations << ","
    << num(l.max_abs_dq) << "," << l.predicted_points << "," << l.outliers << "," << l.held_arms
    << ",\"" << l.message << "\"";
  for (const VecX& q : l.q) {
    for (Index j = 0; j < q.size(); ++j) f << "," << num(q(j));
  }
  f << "\n";
  return f.str();
}

std::string scenario_json(const Scenario& sc) {
  JsonWriter w(JsonWriter::Numbers::TenDigits);
  w.begin_object();
  w.member("seed", sc.seed);
  w.member("index", sc.index);
  w.member("attempts", sc.attempts);
  w.member("noise_std", sc.noise_std);
  w.key("arms");
  w.begin_array();
  for (std::size_t a = 0; a < sc.q_start.size(); ++a) {
    w.begin_object(kInline);
    w.member("arm", a + 1);
    w.key("q_start");
    w.numbers(sc.q_start[a]);
    w.key("targets");
    w.begin_array();  // one target a line
    for (const TargetSpec& t : sc.targets[a]) {
      w.begin_object(kInline);
      w.key("q_goal");
      w.numbers(t.q_goal);
      w.member("side", t.side);
      w.member("depth", t.depth);
      w.member("depth_error", t.depth_error);
      w.member("moving", t.moving);
      if (t.moving) {
        w.key("direction");
        w.numbers(t.direction);
        w.member("amplitude", t.amplitude);
        w.member("frequency", t.frequency);
        w.member("phase", t.phase);
      }
      w.key("s_star");
      w.numbers(t.s_star);
      w.end_object();
    }
    w.end_array();
    w.end_object();
  }
  w.end_array();
  w.key("obstacles");
  w.begin_array(kInline);
  for (const Obstacle& o : sc.obstacles) {
    w.begin_object(kInline);
    w.key("center");
    w.numbers(o.base_T_obstacle.translation());
    w.member("radius", o.radius);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  return w.str();
}

}  // namespace vpc::campaign
