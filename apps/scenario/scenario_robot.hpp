/// @file
/// @brief The robot of each arm of a scenario (internal to the scenario reader): its model file
/// (its own `arms[i].model_file` or the top-level one), read with the URDF's collision shapes and
/// the `packages` their mesh names use, its chain and camera axes, its base placed in F_b
/// (`base_pose`) and the self-collision pairs its SRDF leaves out (`srdf`).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <vpc/core/types.hpp>
#include <vpc/parsers/mesh_file.hpp>

#include "model_file.hpp"
#include "scenario_types.hpp"

namespace vpc::app::detail {

class Reader;

/// Rotation of URDF roll-pitch-yaw angles: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rpy_rotation(const Vec3& rpy);

/// The top-level `model_file`, if the scenario gives one.
struct TopModel {
  std::optional<ModelText> model;  ///< nullopt: every arm must give its own.
  YAML::Node node;                 ///< the `model_file` node (undefined without one).
};

/// Reads the top-level `model_file` of `top`, if it is there.
TopModel read_top_model(const Reader& r, const YAML::Node& top);

/// @brief Checks that every arm of `arms` has a model file: its own or the top-level one.
/// @throws ScenarioError naming `model_file` when no arm gives one, else the first arm without.
void check_model_files(const Reader& r, const YAML::Node& arms, const TopModel& top);

/// Reads `packages` of `top` (if any): package name -> absolute folder, each checked to exist.
PackageMap read_packages(const Reader& r, const YAML::Node& top);

/// One arm's robot, read, and the remarks about it.
struct ArmRobot {
  ScenarioArm arm;                    ///< name, model, links, pose, camera axes, SRDF pairs.
  std::vector<std::string> warnings;  ///< its model file's, and an SRDF with no pair of it.
};

/// @brief Reads the robot of arms[i] (`a`): name, links, model file, camera axes, base pose and
/// SRDF, and builds its model with the URDF's collision shapes, placed in F_b. `sc` holds the
/// arms read before it, the packages, the joint convention and the controller's options. Joint
/// vectors and targets come later.
ArmRobot read_arm_robot(
    const Reader& r, const YAML::Node& a, std::size_t i, const TopModel& top, const Scenario& sc);

}  // namespace vpc::app::detail
