/// @file
/// @brief The scenarios of vpc_campaign (docs/campaigns.md): scenario i of a campaign is a pure
/// function of (seed, i): random starts near the paper's q_init, 1-3 targets per arm in the
/// shared zone in front of the robot (each seen at S* from a random collision-free goal
/// configuration), 0-3 sphere obstacles, feature noise, an error of up to +-30 % on the
/// controller's z*, and targets that sway like fruit on a branch.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/problem/vpc_options.hpp>
#include <vpc/simulation/simulator.hpp>

#include "options.hpp"

namespace vpc::campaign {

inline constexpr int kArms = 2;  ///< arm 0 = right arm (the paper's arm 1), arm 1 = left arm.

/// @brief The random stream of one scenario: std::mt19937_64 seeded (std::seed_seq) from the
/// campaign seed, the scenario index and a stream number. The uniform numbers are built from the
/// raw 64-bit output (not std::uniform_real_distribution, whose algorithm differs between standard
/// libraries), so a scenario is the same on every platform.
class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0);
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [a, b] (a <= b).
  int integer(int a, int b);
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Uniform direction on the unit sphere.
  Vec3 unit_vector();
  /// 64 raw bits.
  std::uint64_t bits() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

/// The two PR2 arms of models/pr2_arms.urdf: base torso_lift_link, cameras
/// r_/l_camera_optical_frame.
struct Robot {
  std::vector<ArmModel<double>> arms;  ///< [right arm, left arm].
};

/// @throws vpc::ModelError if the file cannot be read or lacks the chains.
Robot load_pr2(const std::string& urdf_file);

/// @brief Ranges of the scenario generator. Joint ranges are for the right arm in the URDF
/// convention (q = 0: both arms straight forward, the paper's q_init); the left arm uses the
/// mirror image (pan and the three rolls change sign).
struct GeneratorOptions {
  /// Start = q_init + a uniform offset in [start_lo, start_hi] per joint.
  std::array<double, 7> start_lo{{-0.15, -0.15, -0.15, -0.30, -0.20, -0.30, -0.20}};
  std::array<double, 7> start_hi{{0.15, 0.15, 0.15, -0.005, 0.20, -0.005, 0.20}};
  /// Goal configuration of a target = q_init + a uniform offset in [goal_lo, goal_hi].
  std::array<double, 7> goal_lo{{-0.45, -0.30, -0.60, -1.30, -0.60, -1.00, -0.60}};
  std::array<double, 7> goal_hi{{0.35, 0.50, 0.60, -0.05, 0.60, -0.05, 0.60}};
  double max_joint_travel = 0.9;      ///< largest |q_goal - q_previous| of one joint, rad.
  double min_camera_move = 0.05;      ///< a goal moves the camera by at least this (m) ...
  double min_camera_turn = 0.09;      ///< ... or turns it by at least this (rad).
  Vec3 zone_min{0.50, -0.50, -0.35};  ///< the shared zone: box of the goal camera positions, F_b.
  Vec3 zone_max{1.05, 0.50, 0.35};
  double min_forward = 0.6;  ///< the goal optical axis makes at most acos(0.6) = 53 deg with +x.
  int min_targets = 1;       ///< targets per arm (a sequence), uniform in [min, max].
  int max_targets = 3;
  double side_min = 0.05;  ///< side of the square target, m.
  double side_max = 0.10;
  double depth_min = 0.3;  ///< distance of the target from the goal camera, m.
  double depth_max = 1.0;
  double depth_error = 0.3;  ///< the controller's z* = true depth * (1 + e), e in [-this, this].
  double noise_max = 0.002;  ///< feature noise std uniform in [0, this] (normalised), per run.
  double moving_probability = 0.3;  ///< a target sways with this probability.
  double amplitude_min = 0.01;      ///< sway amplitude, m.
  double amplitude_max = 0.05;
  double frequency_min = 0.2;  ///< sway frequency, Hz.
  double frequency_max = 1.0;
  int max_obstacles = 3;                       ///< sphere obstacles per run, uniform in [0, this].
  double obstacle_radius_max = 0.05;           ///< radius uniform in [0, this], m.
  Vec3 obstacle_zone_min{0.25, -0.60, -0.45};  ///< box of uniformly placed obstacle centres.
  Vec3 obstacle_zone_max{1.20, 0.60, 0.45};
  double obstacle_near_path_probability = 0.5;  ///< else uniform in the box: next to an arm's
                                                ///< straight joint path between two goals ...
  double obstacle_offset_min = 0.12;  ///< ... at this distance (sphere surface to the link, m).
  double obstacle_offset_max = 0.25;
  double margin = 0.03;      ///< every start and goal keeps d >= d_min + margin (arms, obstacles).
  int path_samples = 9;      ///< points checked on the synchronous straight joint paths.
  double image_limit = 1.0;  ///< every target point within |X|, |Y| <= this (45 deg off the axis)
                             ///< from where it is approached (the image bounds are +-4).
  double min_point_depth = 0.15;  ///< and at least this far in front of the camera, m.
  int goal_attempts = 200;        ///< tries per target before the whole scenario is redrawn.
  int obstacle_attempts = 200;    ///< tries per obstacle before it is left out.
  int max_attempts = 20000;       ///< scenarios drawn before giving up (an exception).
};

/// One target of an arm's sequence.
struct TargetSpec {
  VecX q_goal;               ///< goal configuration: the camera sees the target at S* there.
  double side = 0.1;         ///< side of the square, m.
  double depth = 1.0;        ///< true distance from the goal camera, m.
  double depth_error = 0.0;  ///< e: the controller's z* = depth (1 + e).
  bool moving = false;       ///< sways: base_p(t) = p + direction a sin(2 pi f t + phase).
  Vec3 direction = Vec3::UnitX();
  double amplitude = 0.0;    ///< a, m.
  double frequency = 0.0;    ///< f, Hz.
  double phase = 0.0;        ///< rad.
  std::vector<Vec3> points;  ///< the four corners in F_b, at rest.
  VecX s_star;               ///< features at the goal (true, the controller's S*).
  VecX z_true;               ///< true depths at the goal.

  /// The controller's z*: the true depths with the depth error.
  VecX z_star() const;
  /// The sway at time t (zero for a static target).
  Vec3 offset(double t) const;
  /// The target as the simulator moves it.
  SimulatedTarget simulated() const;
};

/// A random scenario of a campaign: a pure function of (seed, index).
struct Scenario {
  std::uint64_t seed = 0;
  int index = 0;
  std::vector<VecX> q_start;                     ///< one per arm (URDF convention).
  std::vector<std::vector<TargetSpec>> targets;  ///< per arm, the sequence (1-3 targets).
  std::vector<Obstacle> obstacles;               ///< static spheres.
  double noise_std = 0.0;                        ///< feature noise std (normalised).
  int attempts = 0;                              ///< scenarios drawn until this one was accepted.

  /// Targets of every arm.
  int target_count() const;
  /// Swaying targets of every arm.
  int moving_count() const;
};

/// @brief Scenario `index` of the campaign `seed`: a pure function of its arguments.
/// Every start and goal is inside the joint limits, keeps d >= d_min + margin between the arms
/// and to every obstacle (every start/goal of one arm against every start/goal of the other), the
/// synchronous straight joint paths between successive goals keep the arms d_min + margin apart,
/// and every target is in view of the configuration it is approached from.
/// @throws vpc::InvalidArgument if no scenario passes the checks in g.max_attempts draws.
Scenario generate_scenario(const Robot& robot,
                           std::uint64_t seed,
                           int index,
                           const GeneratorOptions& g = {},
                           const VpcOptions& vpc = VpcOptions{});

}  // namespace vpc::campaign
