/// @file
/// @brief The definitions of <vpc/simulation/simulator.hpp>, which includes this file unless
/// VPC_COMPILED is defined (vpc/core/compiled.hpp).
#pragma once

#include <vpc/simulation/simulator.hpp>

namespace vpc {

VPC_INLINE Simulator::Simulator(std::vector<ArmModel<double>> arms,
                                std::vector<SimulatedTarget> targets,
                                SimulatorOptions options)
    : arms_(std::move(arms)), targets_(std::move(targets)), options_(options), rng_(options.seed) {
  constexpr const char* kWhere = "Simulator";
  VPC_CHECK(!arms_.empty(), kWhere, "no arm; expected at least one");
  VPC_CHECK_SIZE(kWhere, "targets (one per arm)", arms_.size(), targets_.size());
  VPC_CHECK(std::isfinite(options_.feature_noise_std) && options_.feature_noise_std >= 0.0, kWhere,
            "options.feature_noise_std = " + detail::to_text(options_.feature_noise_std) +
                "; expected a finite standard deviation >= 0 (normalised units; 0 for none)");
  for (std::size_t i = 0; i < targets_.size(); ++i) check_target(kWhere, i, targets_[i]);
  q_.reserve(arms_.size());
  data_.reserve(arms_.size());
  for (const ArmModel<double>& arm : arms_) {
    q_.push_back(VecX::Zero(arm.dof()));
    data_.emplace_back(arm);
    forward_kinematics(arm, q_.back(), data_.back());
  }
}

VPC_INLINE void Simulator::reset(const std::vector<VecX>& q0, double t0) {
  constexpr const char* kWhere = "Simulator::reset";
  VPC_CHECK_SIZE(kWhere, "q0 (one joint vector per arm)", arms_.size(), q0.size());
  VPC_CHECK(std::isfinite(t0), kWhere,
            "t0 = " + detail::to_text(t0) + "; expected a finite time in s");
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    check_arm_vector(kWhere, "q0", i, q0[i]);
  }
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    q_[i] = q0[i];
    forward_kinematics(arms_[i], q_[i], data_[i]);
  }
  t_ = t0;
  rng_.seed(options_.seed);
}

VPC_INLINE void Simulator::step(const std::vector<VecX>& dq, double dt) {
  constexpr const char* kWhere = "Simulator::step";
  VPC_CHECK_SIZE(kWhere, "dq (one joint-velocity vector per arm)", arms_.size(), dq.size());
  VPC_CHECK(std::isfinite(dt) && dt > 0.0, kWhere,
            "dt = " + detail::to_text(dt) + "; expected a finite duration > 0 s");
  for (std::size_t i = 0; i < arms_.size(); ++i) check_arm_vector(kWhere, "dq", i, dq[i]);
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    q_[i] += dq[i] * dt;
    forward_kinematics(arms_[i], q_[i], data_[i]);
  }
  t_ += dt;
}

VPC_INLINE void Simulator::set_target(Index arm, SimulatedTarget target) {
  const std::size_t a = checked(arm, "Simulator::set_target");
  check_target("Simulator::set_target", a, target);
  targets_[a] = std::move(target);
}

VPC_INLINE std::vector<Vec3> Simulator::target_points(Index arm, double t) const {
  const SimulatedTarget& target = targets_[checked(arm, "Simulator::target_points")];
  if (!target.motion) return target.points;
  const Pose base_T_target = target.motion(t);
  std::vector<Vec3> out;
  out.reserve(target.points.size());
  for (const Vec3& p : target.points) out.push_back(base_T_target * p);
  return out;
}

VPC_INLINE CameraMeasurement Simulator::measure(Index arm) {
  const std::size_t a = checked(arm, "Simulator::measure");
  const std::vector<Vec3> base_points = target_points(arm, t_);
  const Pose cam_T_base = data_[a].base_T_tip.inverse();
  const Index n = static_cast<Index>(base_points.size());
  CameraMeasurement m{VecX(2 * n), VecX(n), ProjectionStatus::Ok};
  // normal_distribution requires a std > 0; with no noise it is never drawn from.
  const double noise_std = options_.feature_noise_std;
  std::normal_distribution<double> noise(0.0, noise_std > 0.0 ? noise_std : 1.0);
  for (Index i = 0; i < n; ++i) {
    const Vec3 cam_p = cam_T_base * base_points[static_cast<std::size_t>(i)];
    m.z(i) = cam_p.z();
    Vec2 s;
    const ProjectionStatus status = project<double>(cam_p, &s);
    if (status != ProjectionStatus::Ok) {
      if (m.status == ProjectionStatus::Ok) m.status = status;
      m.s.segment<2>(2 * i).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    if (noise_std > 0.0) {
      s.x() += noise(rng_);
      s.y() += noise(rng_);
    }
    m.s.segment<2>(2 * i) = s;
  }
  return m;
}

VPC_INLINE std::size_t Simulator::checked(Index arm, const char* where) const {
  VPC_CHECK(
      arm >= 0 && arm < arms(), where,
      "arm " + std::to_string(arm) + " out of range; expected 0 .. " + std::to_string(arms() - 1));
  return static_cast<std::size_t>(arm);
}

VPC_INLINE void Simulator::check_target(const char* where,
                                        std::size_t i,
                                        const SimulatedTarget& target) {
  VPC_CHECK(!target.points.empty(), where,
            "targets[" + std::to_string(i) + "] has no point; expected at least one");
  for (std::size_t k = 0; k < target.points.size(); ++k) {
    const Vec3& p = target.points[k];
    VPC_CHECK(p.allFinite(), where,
              "targets[" + std::to_string(i) + "].points[" + std::to_string(k) + "] = " +
                  detail::vector_text(p) + "; expected finite coordinates in metres (base frame)");
  }
}

VPC_INLINE void Simulator::check_arm_vector(const char* where,
                                            const char* what,
                                            std::size_t i,
                                            const VecX& v) const {
  const std::string name = "arms[" + std::to_string(i) + "]: " + what;
  VPC_CHECK_SIZE(where, name.c_str(), arms_[i].dof(), v.size());
  VPC_CHECK_FINITE(v, where, name, "finite joint values");
}

}  // namespace vpc
