// Shared by the scenario reader tests (test_scenario.cpp, test_scenario_errors.cpp): the
// paper's scenario files, a valid base file, and a fixture that writes scenario files into a
// temporary folder and checks the one-line error a malformed one gives.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/control/controller_options.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/simulation/closed_loop_types.hpp>

#include "json_writer.hpp"
#include "scenario.hpp"

namespace vpc_scenario_test {

using vpc::Index;
using vpc::Vec2;
using vpc::Vec3;
using vpc::VecX;
using vpc::app::load_scenario;
using vpc::app::Scenario;
using vpc::app::ScenarioError;

constexpr double kPi = 3.14159265358979323846;

// The scenario holds the library's option structs themselves, not copies of them.
static_assert(std::is_same_v<decltype(Scenario::controller), vpc::VpcOptions>);
static_assert(std::is_same_v<decltype(Scenario::solver), vpc::ControllerOptions>);
static_assert(std::is_same_v<decltype(vpc::app::SimulationConfig::loop), vpc::ClosedLoopOptions>);

inline std::string scenario_path(const std::string& name) {
  return std::string(VPC_SCENARIOS_DIR) + "/" + name;
}

inline const std::vector<std::string>& paper_files() {
  static const std::vector<std::string> files = {
      "5.1-model-comparison.yaml", "5.2-collision-free.yaml", "5.3-auto-collision.yaml",
      "5.4-external-collision.yaml", "5.5-auto-external-collision.yaml"};
  return files;
}

/// Largest |X| or |Y| of the target points seen at q (throws if one is behind the camera).
inline double max_image_coordinate(const vpc::app::ScenarioArm& arm,
                                   const VecX& q,
                                   double* min_depth) {
  vpc::ArmData<double> data(*arm.model);
  vpc::forward_kinematics(*arm.model, q, data);
  double worst = 0.0;
  *min_depth = INFINITY;
  for (const Vec3& p : arm.target.points) {
    const Vec3 cam_p = data.base_T_tip.inverse() * p;
    *min_depth = std::min(*min_depth, cam_p.z());
    const Vec2 s = vpc::project_or_throw(cam_p);
    worst = std::max({worst, std::abs(s.x()), std::abs(s.y())});
  }
  return worst;
}

/// Writes scenario files into a fresh temporary directory.
class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("vpc_test_scenario_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  /// A valid two-arm scenario (paper §5.2); `replace` swaps one substring for another first.
  static std::string base_yaml() {
    return "model_file: " + std::string(VPC_MODELS_DIR) +
           "/pr2_arms.urdf\n"
           "joint_convention: pr2_paper\n"
           "arms:\n"
           "  - name: right\n"
           "    base_link: torso_lift_link\n"
           "    camera_link: r_camera_optical_frame\n"
           "    target: {square: {side: 0.1, depth: 1.0}}\n"
           "  - name: left\n"
           "    base_link: torso_lift_link\n"
           "    camera_link: l_camera_optical_frame\n"
           "    target: {square: {side: 0.1, depth: 1.0}}\n"
           "q_init: [0, pi/2, 0, 0, 0, 0, 0,  0, pi/2, 0, 0, 0, 0, 0]\n"
           "q_star: [-pi/16, 3*pi/8, 0, pi/4, 0, pi/8, 0,  pi/16, pi/2, pi/4, pi/8, 0, 0, 0]\n"
           "controller:\n"
           "  horizon: 5\n"
           "  dt: 0.05\n"
           "  constraints: {terminal: true}\n"
           "simulation:\n"
           "  duration: 2\n";
  }
  static std::string edited(const std::string& from, const std::string& to) {
    std::string y = base_yaml();
    const std::size_t at = y.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) y.replace(at, from.size(), to);
    return y;
  }

  std::string write(const std::string& text, const std::string& name = "scenario.yaml") const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  /// Loads `text` and expects one ScenarioError naming the file, `key_path` and `problem`.
  void expect_error(const std::string& text,
                    const std::string& key_path,
                    const std::string& problem,
                    const std::vector<std::string>& overrides = {}) {
    const std::string path = write(text);
    try {
      load_scenario(path, overrides);
      ADD_FAILURE() << "no error; expected " << key_path << ": " << problem;
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path, 0), 0u) << what;
      EXPECT_NE(what.find(key_path), std::string::npos) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_EQ(what.find("[vpc]"), std::string::npos) << what;
      EXPECT_FALSE(e.is_internal()) << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ScenarioError: " << e.what();
    }
  }

  std::filesystem::path dir_;
};

}  // namespace vpc_scenario_test
