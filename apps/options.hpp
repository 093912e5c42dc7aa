/// @file
/// @brief The one place where the apps map their keys to the library's option structs
/// (vpc::VpcOptions, vpc::ControllerOptions with its vpc::SolverOptions, vpc::ClosedLoopOptions):
/// the keys of the scenario sections `controller`, `solver` and `simulation`, their readers,
/// their JSON in scenario.json, the names of the choices, and the paper's settings that
/// vpc_campaign runs with. A key added to an option struct is added here (and in
/// docs/scenarios.md).
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <vpc/control/nlopt_solver.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/control/vpc_problem.hpp>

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
SimulationConfig read_simulation(const detail::Reader& r,
                                 const YAML::Node& n,
                                 SimulationConfig defaults);
/// @}

/// @name The option sections of scenario.json: the member `key` and its object, every key
/// @{
void write_controller(JsonWriter& w, const std::string& key, const VpcOptions& c);
void write_solver(JsonWriter& w, const std::string& key, const ControllerOptions& s);
void write_simulation(JsonWriter& w, const std::string& key, const SimulationConfig& s);
/// @}

/// Name of the NLopt algorithm as written in the file ("slsqp", "mma", "ccsaq"), or its NLopt name.
std::string algorithm_name(nlopt_algorithm a);

/// The controller settings of the paper's scenarios (section 5; examples/scenarios/5.5-*.yaml):
/// local RK4 model with z*, Np = 5, T_s = 50 ms, |dq| <= 0.2 / 5 rad/s, image bounds +-4,
/// d_min = 0.1 m, every constraint group on, and the files' two added cost terms (lambda = 1e-7,
/// input rate rho = 1e-4). vpc_campaign runs with them.
VpcOptions paper_vpc_options();

/// The solver settings of the paper's scenarios: an evaluation cap of 60 (the same run on any
/// machine), a 1 s time budget per step and row screening. vpc_campaign runs with them.
ControllerOptions paper_controller_options();

}  // namespace vpc::app
