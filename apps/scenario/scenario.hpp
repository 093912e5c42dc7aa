/// @file
/// @brief Scenario files of the vpc_run program (docs/scenarios.md), in one include: the reader
/// (load_scenario), the resolved Scenario, its errors, the expression evaluator and scenario.json.
///
/// App code, not part of the installed library: compiled once into the static library vpc_app
/// (apps/CMakeLists.txt), which links yaml-cpp.
#pragma once

#include "expression.hpp"
#include "scenario_error.hpp"
#include "scenario_json.hpp"
#include "scenario_reader.hpp"
#include "scenario_types.hpp"
