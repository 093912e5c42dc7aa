#include "campaign_summary.hpp"

#include <algorithm>
#include <cmath>

namespace vpc::campaign {

Summary& Summary::operator+=(const Summary& o) {
  scenarios = join_ranges(scenarios, o.scenarios);
  shards += o.shards;
  runs += o.runs;
  runs_ok += o.runs_ok;
  runs_succeeded += o.runs_succeeded;
  steps += o.steps;
  targets += o.targets;
  targets_reached += o.targets_reached;
  moving_targets += o.moving_targets;
  moving_reached += o.moving_reached;
  moving_rms_error.insert(moving_rms_error.end(), o.moving_rms_error.begin(),
                          o.moving_rms_error.end());
  moving_final_error.insert(moving_final_error.end(), o.moving_final_error.begin(),
                            o.moving_final_error.end());
  truth += o.truth;
  runs_with_violations += o.runs_with_violations;
  time_to_converge.insert(time_to_converge.end(), o.time_to_converge.begin(),
                          o.time_to_converge.end());
  step_times += o.step_times;
  deadline_overruns += o.deadline_overruns;
  deadline_overruns_cpu += o.deadline_overruns_cpu;
  faults += o.faults;
  for (const auto& [k, v] : o.status_counts) status_counts[k] += v;
  for (const auto& [k, v] : o.source_counts) source_counts[k] += v;
  for (const auto& [k, v] : o.failure_causes) failure_causes[k] += v;
  for (const auto& [k, v] : o.failure_status) failure_status[k] += v;
  for (const auto& [k, v] : o.errors) errors[k] += v;
  for (const auto& [k, v] : o.zero_reasons) zero_reasons[k] += v;
  sim_time_ns += o.sim_time_ns;
  return *this;
}

Summary summarize(const std::vector<RunResult>& results) {
  Summary s;
  for (const RunResult& r : results) {
    s.scenarios = join_ranges(s.scenarios, {{r.index, r.index + 1}});
    ++s.runs;
    if (!r.ok) {
      ++s.errors[r.error];
      continue;
    }
    ++s.runs_ok;
    s.runs_succeeded += r.succeeded() ? 1 : 0;
    s.steps += r.steps;
    s.truth += r.truth;
    s.runs_with_violations += r.truth.violations.total() > 0 ? 1 : 0;
    for (const TargetOutcome& t : r.targets) {
      ++s.targets;
      s.targets_reached += t.reached ? 1 : 0;
      s.moving_targets += t.moving ? 1 : 0;
      s.moving_reached += t.moving && t.reached ? 1 : 0;
      if (t.moving) {
        s.moving_rms_error.push_back(t.rms_error);
        s.moving_final_error.push_back(t.final_error);
      }
      if (t.reached) {
        s.time_to_converge.push_back(t.time_to_converge);
      } else {
        ++s.failure_causes[t.cause];
        ++s.failure_status[to_string(t.dominant_status)];
      }
    }
    s.step_times += r.step_times;
    s.deadline_overruns += r.deadline_overruns;
    s.deadline_overruns_cpu += r.deadline_overruns_cpu;
    s.faults += r.faults;
    for (const auto& [k, v] : r.status_counts) s.status_counts[k] += v;
    for (const auto& [k, v] : r.source_counts) s.source_counts[k] += v;
    for (const auto& [k, v] : r.zero_reasons) s.zero_reasons[k] += v;
    s.sim_time_ns += std::llround(r.sim_time * 1e9);
  }
  return s;
}

ScenarioRanges join_ranges(ScenarioRanges a, const ScenarioRanges& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  ScenarioRanges out;
  for (const auto& r : a) {
    if (!out.empty() && r.first <= out.back().second) {
      out.back().second = std::max(out.back().second, r.second);
    } else {
      out.push_back(r);
    }
  }
  return out;
}

int scenario_count(const ScenarioRanges& r) {
  int n = 0;
  for (const auto& [first, end] : r) n += end - first;
  return n;
}

std::string ranges_text(const ScenarioRanges& r) {
  std::string s;
  for (const auto& [first, end] : r) {
    s += (s.empty() ? "[" : ", [") + std::to_string(first) + ", " + std::to_string(end) + ")";
  }
  return s.empty() ? "none" : s;
}

}  // namespace vpc::campaign
