/// @file
/// @brief The definitions of <vpc/control/ibvs_controller.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/control/ibvs_controller.hpp>

namespace vpc {

VPC_INLINE IbvsController::IbvsController(std::vector<ArmTask> tasks,
                                          const VpcOptions& options,
                                          const IbvsOptions& ibvs)
    : tasks_(std::move(tasks)), options_(options), ibvs_(ibvs) {
  detail::validate(options_);
  detail::validate(tasks_, options_);
  VPC_CHECK(std::isfinite(ibvs_.gain) && ibvs_.gain > 0, "IbvsOptions",
            "gain = " + detail::to_text(ibvs_.gain) + "; expected a finite value > 0 (1/s)");
  for (const ArmTask& t : tasks_) {
    rates_.push_back(std::make_unique<ResolvedRate>(t.model, t.s_star.size() / 2));
  }
}

VPC_INLINE void IbvsController::set_target(Index a, const VecX& s_star, const VecX& z_star) {
  const std::size_t k = checked(a, "IbvsController::set_target");
  VPC_CHECK_SIZE("IbvsController::set_target", "s_star", tasks_[k].s_star.size(), s_star.size());
  detail::validate_target("IbvsController::set_target", a, s_star, z_star, options_);
  tasks_[k].s_star = s_star;
  tasks_[k].z_star = z_star;
}

VPC_INLINE StepResult IbvsController::step(const std::vector<ArmMeasurement>& measurements,
                                           double t) {
  StepResult res;
  step(measurements, t, res);
  return res;
}

VPC_INLINE void IbvsController::step(const std::vector<ArmMeasurement>& m,
                                     double t,
                                     StepResult& res) {
  const auto start = std::chrono::steady_clock::now();
  res = StepResult{};
  res.command.resize(tasks_.size());
  res.held.assign(tasks_.size(), false);  // IBVS holds no arm
  Index n = 0;
  for (std::size_t a = 0; a < tasks_.size(); ++a) {
    res.command[a].setZero(tasks_[a].model.dof());
    n += tasks_[a].model.dof();
  }
  res.plan.setZero(n);
  const auto task_of = [this](Index a) -> const ArmTask& { return tasks_[std::size_t(a)]; };
  const bool real = options_.depth == DepthPolicy::Real;
  if (!detail::measurement_valid("[vpc] IbvsController::step: ", arms(), task_of, real, m, t,
                                 &res.message)) {
    res.status = StepStatus::InvalidInput;
  } else {
    res.status = StepStatus::Solved;
    res.source = CommandSource::Solution;
    res.solver_status = SolverStatus::Converged;
    Index off = 0;
    for (std::size_t a = 0; a < tasks_.size(); ++a) {
      const ArmTask& task = tasks_[a];
      try {
        res.command[a] = rates_[a]->command(m[a].q, m[a].s, real ? m[a].z : task.z_star,
                                            task.s_star, ibvs_.gain, options_.velocity_bound_first);
      } catch (const std::exception& e) {  // a degenerate state: this arm holds
        res.status = StepStatus::SolverFailure;
        res.message.append(e.what());
      }
      res.plan.segment(off, task.model.dof()) = res.command[a];
      off += task.model.dof();
    }
  }
  res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

VPC_INLINE std::size_t IbvsController::checked(Index a, const char* where) const {
  VPC_CHECK(
      a >= 0 && a < arms(), where,
      "arm " + std::to_string(a) + " out of range; expected 0 .. " + std::to_string(arms() - 1));
  return static_cast<std::size_t>(a);
}

}  // namespace vpc
