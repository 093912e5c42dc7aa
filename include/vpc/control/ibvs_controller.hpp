/// @file
/// @brief Classical image-based visual servoing (IBVS) of several arms, the baseline that VPC is
/// measured against: per arm, q_dot = -lambda (L J)^+ (s - s*) with the current interaction
/// matrix, scaled so that no joint exceeds the first input's velocity bound. It needs no
/// optimiser, and it handles no constraint: no joint limit, no image bound, no distance.
///
/// Same measurements, results and live targets as VpcController, so a loop runs either.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vpc/control/resolved_rate.hpp>
#include <vpc/control/step_result.hpp>
#include <vpc/control/vpc_options.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/detail/measurement_check.hpp>

namespace vpc {

/// Options of IbvsController beyond the task's (VpcOptions: dt, velocity_bound_first, depth).
struct IbvsOptions {
  double gain = 1.0;  ///< lambda > 0, 1/s: the image error decays as exp(-lambda t) while the
                      ///< command is not scaled down.
};

/// @brief IBVS of several arms. State: the arms' targets (set_target()) and work space sized at
/// construction.
class IbvsController {
 public:
  /// @throws vpc::InvalidArgument for bad options or tasks, naming the field.
  IbvsController(std::vector<ArmTask> tasks,
                 const VpcOptions& options = {},
                 const IbvsOptions& ibvs = {})
      : tasks_(std::move(tasks)), options_(options), ibvs_(ibvs) {
    detail::validate(options_);
    detail::validate(tasks_, options_);
    VPC_CHECK(std::isfinite(ibvs_.gain) && ibvs_.gain > 0, "IbvsOptions",
              "gain = " + detail::to_text(ibvs_.gain) + "; expected a finite value > 0 (1/s)");
    for (const ArmTask& t : tasks_) {
      rates_.push_back(std::make_unique<ResolvedRate>(t.model, t.s_star.size() / 2));
    }
  }

  Index arms() const { return static_cast<Index>(tasks_.size()); }
  const ArmTask& task(Index a) const { return tasks_[checked(a, "IbvsController::task")]; }
  const VpcOptions& options() const { return options_; }
  /// The period T_s.
  double dt() const { return options_.dt; }

  /// @brief Gives arm a a new target with as many points. @throws vpc::InvalidArgument.
  void set_target(Index a, const VecX& s_star, const VecX& z_star) {
    const std::size_t k = checked(a, "IbvsController::set_target");
    VPC_CHECK_SIZE("IbvsController::set_target", "s_star", tasks_[k].s_star.size(), s_star.size());
    detail::validate_target("IbvsController::set_target", a, s_star, z_star, options_);
    tasks_[k].s_star = s_star;
    tasks_[k].z_star = z_star;
  }

  /// @brief One step: the IBVS command of every arm. Never throws: a bad measurement is
  /// InvalidInput with a zero command; otherwise the status is Solved and `plan` holds the
  /// commands (no constraint is checked).
  StepResult step(const std::vector<ArmMeasurement>& measurements, double t) {
    StepResult res;
    step(measurements, t, res);
    return res;
  }
  void step(const std::vector<ArmMeasurement>& m, double t, StepResult& res) {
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
          res.command[a] =
              rates_[a]->command(m[a].q, m[a].s, real ? m[a].z : task.z_star, task.s_star,
                                 ibvs_.gain, options_.velocity_bound_first);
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

 private:
  std::size_t checked(Index a, const char* where) const {
    VPC_CHECK(
        a >= 0 && a < arms(), where,
        "arm " + std::to_string(a) + " out of range; expected 0 .. " + std::to_string(arms() - 1));
    return static_cast<std::size_t>(a);
  }

  std::vector<ArmTask> tasks_;
  VpcOptions options_;
  IbvsOptions ibvs_;
  std::vector<std::unique_ptr<ResolvedRate>> rates_;
};

}  // namespace vpc
