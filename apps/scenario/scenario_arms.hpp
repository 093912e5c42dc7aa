/// @file
/// @brief The arms of a scenario (internal to the scenario reader): their joint vectors and their
/// targets, with what each camera sees at q_init (scenario_robot.hpp reads their robots).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <vpc/core/types.hpp>
#include <vpc/problem/vpc_options.hpp>

#include "scenario_types.hpp"

namespace vpc::app::detail {

class Reader;

/// @brief Reads `key` (q_init or q_star) of every arm of `sc`: per arm, or stacked at the top
/// level, converted to the URDF convention and checked against the joint limits.
/// @return one entry per arm; q_init is required, a missing q_star is empty.
std::vector<std::optional<VecX>> read_joint_vectors(const Reader& r,
                                                    const YAML::Node& top,
                                                    const YAML::Node& arms,
                                                    const std::string& key,
                                                    const Scenario& sc);

/// An arm's resolved target and what its camera sees at q_init.
struct ArmTarget {
  ScenarioTarget target;              ///< the first target.
  std::vector<ScenarioTarget> next;   ///< `targets`: the ones after it, in order.
  VecX s_init;                        ///< features at q_init (2N).
  VecX z_init;                        ///< depths at q_init (N).
  std::vector<std::string> warnings;  ///< points outside the image bounds.
};

/// Reads the target of arms[i] (`a`) of `arm` (whose joint vectors are read), or its list of
/// `targets` (each square at its own q_star, if it gives one), with warnings for points outside
/// the image bounds `c`.
ArmTarget read_target(const Reader& r,
                      const YAML::Node& a,
                      std::size_t i,
                      const VpcOptions& c,
                      const ScenarioArm& arm,
                      JointConvention convention);

}  // namespace vpc::app::detail
