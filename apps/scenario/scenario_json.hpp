/// @file
/// @brief scenario.json: a resolved Scenario as JSON.
#pragma once

#include <string>

#include "scenario_types.hpp"

namespace vpc::app {

/// @brief The fully resolved scenario as JSON (vpc_run writes it as scenario.json): every target
/// point in F_b, desired and initial features, obstacles, joint names and limits in the URDF
/// convention from the model, camera links and every option. Infinite limits (continuous joints)
/// are written as null. Doubles are written in the shortest form that reads back exactly.
std::string to_json(const Scenario& sc);

}  // namespace vpc::app
