/// @file
/// @brief The definitions of <vpc/perception/tracker.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/perception/tracker.hpp>

namespace vpc::detail {

VPC_INLINE Tracker::Tracker(const VpcProblem& problem, const TrackerSettings& settings)
    : settings_(settings),
      fresh_(static_cast<std::size_t>(problem.arms()), 1),
      trusted_(static_cast<std::size_t>(problem.arms()), 0),
      vision_(problem.arms()) {
  for (Index a = 0; a < problem.arms(); ++a) {
    const ArmTask& t = problem.task(a);
    history_.push_back(std::make_unique<CommandHistory>(t.model, t.s_star.size() / 2));
    late_.push_back(t.s_star);
    q_.push_back(VecX::Zero(t.model.dof()));
    s_.push_back(t.s_star);
    z_.push_back(t.z_star);
    expected_.push_back(t.s_star);
    drift_.push_back(VecX::Zero(t.s_star.size()));
  }
}

VPC_INLINE bool Tracker::prepare(const VpcProblem& problem,
                                 const std::vector<ArmMeasurement>& m,
                                 double t,
                                 StepResult& res) {
  const auto task_of = [&problem](Index a) -> const ArmTask& { return problem.task(a); };
  const bool real = problem.options().depth == DepthPolicy::Real;
  if (!measurement_valid("[vpc] VpcController::step: ", problem.arms(), task_of, real, m, t,
                         &res.message, true) ||
      !bring_forward(problem, m, t, res.message)) {
    expected_valid_ = false;
    vision_.clear_holds();
    return false;
  }
  const double dt = problem.options().dt;
  const bool follows = expected_valid_ && std::abs(t - expected_t_ - dt) <= kNextStepPeriods * dt;
  for (std::size_t a = 0; a < m.size(); ++a) {
    const ArmTask& task = problem.task(static_cast<Index>(a));
    q_[a] = m[a].q;
    const VecX* predicted = follows && trusted_[a] != 0 ? &expected_[a] : nullptr;
    const Sight sight =
        vision_.fill(a, m[a], m[a].captured_at ? late_[a] : m[a].s, predicted,
                     settings_.outlier_gate, settings_.outlier_reacquire_periods,
                     settings_.max_lost_periods, s_[a], res.predicted_points, res.outliers);
    if (sight != Sight::Held) continue;
    ++res.held_arms;
    res.held[a] = true;
    s_[a] = task.s_star;  // no image error: the solver leaves the arm where it is
  }
  return true;
}

VPC_INLINE bool Tracker::bring_forward(const VpcProblem& problem,
                                       const std::vector<ArmMeasurement>& m,
                                       double t,
                                       std::string& why) {
  const bool real = problem.options().depth == DepthPolicy::Real;
  const double dt = problem.options().dt;
  for (std::size_t a = 0; a < m.size(); ++a) {
    const ArmTask& task = problem.task(static_cast<Index>(a));
    for (Index i = 0; i < z_[a].size(); ++i) {
      z_[a](i) = !real ? task.z_star(i) : point_seen(m[a], i) ? m[a].z(i) : z_[a](i);
    }
    if (!m[a].captured_at) continue;
    const double tc = *m[a].captured_at;
    late_[a] = m[a].s;
    if (std::isfinite(tc) && tc <= t &&
        (tc >= t - kSameInstantPeriods * dt ||
         history_[a]->advance(late_[a], m[a].seen, z_[a], task.s_star, tc, t, dt))) {
      continue;
    }
    why = "[vpc] VpcController::step: arm " + std::to_string(a + 1) +
          ": captured_at = " + to_text(tc) + " s; expected a finite time <= t = " + to_text(t) +
          " s, within the " + std::to_string(CommandHistory::kPeriods) +
          " periods of commands kept since the last invalid step";
    return false;
  }
  return true;
}

VPC_INLINE void Tracker::estimate_motion(VpcProblem& problem, double t) {
  if (!settings_.motion_gain) return;
  const double dt = problem.options().dt;
  const bool follows = expected_valid_ && std::abs(t - expected_t_ - dt) <= kNextStepPeriods * dt;
  for (Index a = 0; a < problem.arms(); ++a) {
    const std::size_t k = static_cast<std::size_t>(a);
    drift_[k] = problem.feature_drift(a);
    if (follows && fresh_[k] == 0 && !vision_.held(k)) {
      drift_[k] += (*settings_.motion_gain / dt) * (s_[k] - expected_[k]);
    } else {
      drift_[k].setZero();
    }
    problem.set_feature_drift(a, drift_[k]);
  }
  expected_valid_ = false;
}

VPC_INLINE void Tracker::observe(VpcProblem& problem, const StepResult& res, double t) {
  try {
    problem.evaluate(res.plan, false);
    for (Index a = 0; a < problem.arms(); ++a) {
      const std::size_t k = static_cast<std::size_t>(a);
      if (vision_.held(k)) continue;
      expected_[k] = problem.predicted_features(a).head(problem.task(a).s_star.size());
      trusted_[k] = 1;
    }
    expected_t_ = t;
    expected_valid_ = true;
  } catch (const std::exception&) {
    expected_valid_ = false;
  }
}

VPC_INLINE void Tracker::record(double t, double dt, const StepResult& res) {
  for (std::size_t a = 0; a < history_.size(); ++a) {
    if (!std::isfinite(t)) {
      history_[a]->clear();
    } else if (res.status == StepStatus::InvalidInput) {  // the command was zero
      history_[a]->record_stop(t, dt);
    } else {
      history_[a]->record(t, q_[a], res.command[a]);
    }
  }
}

}  // namespace vpc::detail
