/// @file
/// @brief The scenario reader of vpc_run: a YAML scenario file (docs/scenarios.md) read, checked
/// and resolved into a Scenario.
///
/// Every problem in a file (YAML syntax, unknown or missing key, wrong type, out-of-range value,
/// missing or malformed model file, bad expression, wrong vector size, a file too large or nested
/// too deeply) throws one ScenarioError whose what() is a single line
/// `<file>: <key.path>: <problem>`. Reading only parses and checks: it never runs a simulation,
/// and the size limits (scenario_types.hpp) keep the controller that vpc_run builds from it of a
/// modest size.
#pragma once

#include <string>
#include <vector>

#include "scenario_error.hpp"
#include "scenario_types.hpp"

namespace vpc::app {

/// @brief Reads, checks and resolves a scenario held in memory: what load_scenario() does after
/// reading the file. Entry point of the parser's fuzz target too.
/// @param[in] text       the YAML text, at most kMaxScenarioBytes.
/// @param[in] name       the scenario's name in messages (load_scenario() passes the file's path);
///                       its stem is the default `name`, and Scenario::source_file is set to it.
/// @param[in] base_dir   the folder a relative `model_file` is resolved against (the file's
///                       folder, for load_scenario()); "" is the current folder.
/// @param[in] overrides  as for load_scenario().
/// @return the fully resolved scenario.
/// @throws ScenarioError for every problem (one line naming `name`, the key path and the
///         problem); no other exception escapes. It only parses and checks: it never runs a
///         simulation, and the size limits (kMaxHorizon, ...) bound what it reads and builds.
Scenario load_scenario_string(const std::string& text,
                              const std::string& name,
                              const std::string& base_dir,
                              const std::vector<std::string>& overrides = {});

/// @brief Reads, checks and resolves a scenario file.
/// @param[in] path       the YAML file (at most kMaxScenarioBytes); a relative `model_file` in it
///                       is resolved against its folder.
/// @param[in] overrides  `key.path=value` strings (vpc_run's `--set`), applied to the YAML tree
///                       before it is resolved; the value is read as YAML (`3`, `[1, 2]`, `pi/8`).
///                       List entries are addressed as `arms[0].q_init` or `arms.0.q_init`.
/// @return the fully resolved scenario.
/// @throws ScenarioError for every problem (one line naming the file, the key path and the
///         problem); no other exception escapes.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace vpc::app
