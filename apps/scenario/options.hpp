/// @file
/// @brief The one place where the apps map their keys to the library's option structs
/// (vpc::VpcOptions, vpc::ControllerOptions with its vpc::SolverOptions, vpc::ClosedLoopOptions):
/// the keys of the scenario sections `controller`, `solver` and `simulation`, their readers,
/// their JSON in scenario.json, the names of the choices, and the paper's settings that
/// vpc_campaign runs with. A key added to an option struct is added here (and in
/// docs/scenarios.md).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <vpc/control/controller_options.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/solver/nlopt_solver.hpp>

#include "scenario_types.hpp"

namespace vpc::app {

class JsonWriter;
namespace detail {
class Reader;
}

/// @name The keys of the option sections of a scenario file
/// @{
const std::vector<std::string>& controller_keys();  ///< `controller` (VpcOptions).
const std::vector<std::string>& constraint_keys();  ///< `controller.constraints` (VpcOptions).
const std::vector<std::string>& solver_keys();      ///< `solver` (ControllerOptions).
const std::vector<std::string>& simulation_keys();  ///< `simulation` (SimulationConfig).
/// @}

/// @name Readers of the option sections: `defaults` with the keys of node `n` read over them
/// @{
VpcOptions read_controller(const detail::Reader& r, const YAML::Node& n, VpcOptions defaults);
ControllerOptions read_solver(const detail::Reader& r,
                              const YAML::Node& n,
                              ControllerOptions defaults);
/// `controller.kind` and `controller.ibvs_gain` of node `n` into sc.kind and sc.ibvs.
void read_controller_kind(const detail::Reader& r, const YAML::Node& n, Scenario& sc);
SimulationConfig read_simulation(const detail::Reader& r,
                                 const YAML::Node& n,
                                 SimulationConfig defaults);
/// @}

/// @name The option sections of scenario.json: the member `key` and its object, every key
/// @{
void write_controller(JsonWriter& w, const std::string& key, const Scenario& sc);
void write_solver(JsonWriter& w, const std::string& key, const ControllerOptions& s);
void write_simulation(JsonWriter& w, const std::string& key, const SimulationConfig& s);
/// @}

/// Name of an ArmSplit as written in the files and on the command line: "in_turn",
/// "while_apart" or "never".
std::string arms_name(ArmSplit a);
/// The ArmSplit of a name arms_name() gives; nullopt for any other text.
std::optional<ArmSplit> arms_from_name(const std::string& name);

/// Name of a DepthPolicy as written in the files and on the command line: "real" or "desired".
std::string depth_name(DepthPolicy d);
/// The DepthPolicy of a name depth_name() gives; nullopt for any other text.
std::optional<DepthPolicy> depth_from_name(const std::string& name);

/// Name of the NLopt algorithm as written in the file ("slsqp", "mma", "ccsaq"), or its NLopt name.
std::string algorithm_name(SolverAlgorithm a);

/// The controller settings vpc_campaign runs with: the library's defaults, with a deadline of
/// 1 s, so that the evaluation cap ends every solve and a campaign gives the same runs on any
/// machine and with any number of threads.
ControllerOptions campaign_controller_options();

}  // namespace vpc::app
