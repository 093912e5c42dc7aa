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

#include <vpc/core/compiled.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/perception/measurement_check.hpp>
#include <vpc/prediction/resolved_rate.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/solver/step_result.hpp>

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
                 const IbvsOptions& ibvs = {});

  Index arms() const { return static_cast<Index>(tasks_.size()); }
  const ArmTask& task(Index a) const { return tasks_[checked(a, "IbvsController::task")]; }
  const VpcOptions& options() const { return options_; }
  /// The period T_s.
  double dt() const { return options_.dt; }

  /// @brief Gives arm a a new target with as many points. @throws vpc::InvalidArgument.
  void set_target(Index a, const VecX& s_star, const VecX& z_star);

  /// @brief One step: the IBVS command of every arm. Never throws: a bad measurement is
  /// InvalidInput with a zero command; otherwise the status is Solved and `plan` holds the
  /// commands (no constraint is checked).
  StepResult step(const std::vector<ArmMeasurement>& measurements, double t);
  void step(const std::vector<ArmMeasurement>& m, double t, StepResult& res);

 private:
  std::size_t checked(Index a, const char* where) const;

  std::vector<ArmTask> tasks_;
  VpcOptions options_;
  IbvsOptions ibvs_;
  std::vector<std::unique_ptr<ResolvedRate>> rates_;
};

}  // namespace vpc

#ifndef VPC_COMPILED
#include <vpc/control/ibvs_controller.hxx>
#endif
