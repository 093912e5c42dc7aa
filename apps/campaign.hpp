/// @file
/// @brief vpc_campaign: randomized closed-loop campaigns of the two PR2 arms against the
/// ground-truth simulator (docs/robustness.md).
///
/// Scenario i of a campaign is a pure function of (seed, i): random starts near the paper's
/// q_init, 1-3 targets per arm in the shared zone in front of the robot (each seen at S* from a
/// random collision-free goal configuration), 0-3 sphere obstacles, feature noise, an error of up
/// to +-30 % on the controller's z*, and targets that sway like fruit on a branch. Every applied
/// step is checked in the simulator's ground truth: d_min between the arms and to every obstacle,
/// the joint limits and the applied velocity bound. Runs are spread over a thread pool and
/// collected by index, so the figures do not depend on the number of threads.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/constraints/collision.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/simulation/simulator.hpp>
#include <vpc/simulation/square_target.hpp>

#include "report_format.hpp"

namespace vpc::campaign {

using vpc::app::json_num;
using vpc::app::num;
using vpc::app::percentile;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr int kArms = 2;  ///< arm 0 = right arm (the paper's arm 1), arm 1 = left arm.

// --- Random numbers ------------------------------------------------------------------------------

/// @brief The random stream of one scenario: std::mt19937_64 seeded (std::seed_seq) from the
/// campaign seed, the scenario index and a stream number. The uniform numbers are built from the
/// raw 64-bit output (not std::uniform_real_distribution, whose algorithm differs between standard
/// libraries), so a scenario is the same on every platform.
class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0) {
    std::seed_seq seq{lo(seed),   hi(seed),   lo(index),  hi(index),
                      lo(stream), hi(stream), 0x76706331u};
    rng_.seed(seq);
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(rng_() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [a, b] (a <= b).
  int integer(int a, int b) {
    const int k = a + static_cast<int>(std::floor(uniform() * static_cast<double>(b - a + 1)));
    return std::min(k, b);
  }
  /// True with probability p.
  bool chance(double p) { return uniform() < p; }
  /// Uniform direction on the unit sphere.
  Vec3 unit_vector() {
    const double z = uniform(-1.0, 1.0);
    const double phi = uniform(0.0, 2.0 * kPi);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Vec3(r * std::cos(phi), r * std::sin(phi), z);
  }
  /// 64 raw bits.
  std::uint64_t bits() { return rng_(); }

 private:
  static std::uint32_t lo(std::uint64_t v) { return static_cast<std::uint32_t>(v & 0xffffffffu); }
  static std::uint32_t hi(std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); }
  std::mt19937_64 rng_;
};

// --- Robot and options ---------------------------------------------------------------------------

/// The two PR2 arms of models/pr2_arms.urdf: base torso_lift_link, cameras
/// r_/l_camera_optical_frame.
struct Robot {
  std::vector<ArmModel<double>> arms;  ///< [right arm, left arm].
};

/// @throws vpc::ModelError if the file cannot be read or lacks the chains.
inline Robot load_pr2(const std::string& urdf_file) {
  Robot r;
  r.arms.push_back(
      ArmModel<double>::from_urdf_file(urdf_file, "torso_lift_link", "r_camera_optical_frame"));
  r.arms.push_back(
      ArmModel<double>::from_urdf_file(urdf_file, "torso_lift_link", "l_camera_optical_frame"));
  return r;
}

/// The controller settings of the paper's scenarios (section 5; examples/scenarios/5.5-*.yaml):
/// local RK4 model with z*, Np = 5, T_s = 50 ms, |dq| <= 0.2 / 5 rad/s, image bounds +-4,
/// d_min = 0.1 m, every constraint group on, and the files' two added cost terms (lambda = 1e-7,
/// input rate rho = 1e-4).
inline VpcOptions paper_vpc_options() {
  VpcOptions o;
  o.input_weight = 1e-7;
  o.input_rate_weight = 1e-4;
  return o;
}

/// The solver settings of the paper's scenarios: an evaluation cap of 60 (the same run on any
/// machine), a 1 s time budget per step and row screening.
inline ControllerOptions paper_controller_options() {
  ControllerOptions c;
  c.solver.max_evaluations = 60;
  c.solver.max_time_s = 1.0;
  c.screening = true;
  return c;
}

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

// --- Scenario ------------------------------------------------------------------------------------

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

  VecX z_star() const { return z_true * (1.0 + depth_error); }
  Vec3 offset(double t) const {
    return moving ? Vec3(direction * amplitude * std::sin(2.0 * kPi * frequency * t + phase))
                  : Vec3::Zero();
  }
  SimulatedTarget simulated() const {
    SimulatedTarget st{points, {}};
    if (moving) {
      const TargetSpec copy = *this;
      st.motion = [copy](double t) {
        Pose p = Pose::Identity();
        p.translation() = copy.offset(t);
        return p;
      };
    }
    return st;
  }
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

  int target_count() const {
    int n = 0;
    for (const auto& t : targets) n += static_cast<int>(t.size());
    return n;
  }
  int moving_count() const {
    int n = 0;
    for (const auto& ts : targets) {
      for (const auto& t : ts) n += t.moving ? 1 : 0;
    }
    return n;
  }
};

// --- Geometry ------------------------------------------------------------------------------------

/// Smallest inter-arm and arm-obstacle distances (per arm) of a distance set at given FK data.
struct Distances {
  double arms = std::numeric_limits<double>::infinity();
  std::array<double, kArms> obstacle{
      {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
  double min_obstacle() const { return std::min(obstacle[0], obstacle[1]); }
};

inline Distances min_distances(const DistanceSet& set,
                               const std::vector<const ArmData<double>*>& data,
                               double t) {
  VecX d(set.size());
  MatX J(set.size(), set.total_dof());
  set.compute(data, t, d, J);
  Distances out;
  for (Index i = 0; i < set.size(); ++i) {
    const DistancePair& p = set.pair(i);
    if (p.kind == DistancePairKind::ArmArm) {
      out.arms = std::min(out.arms, d(i));
    } else {
      double& o = out.obstacle[static_cast<std::size_t>(p.arm_a)];
      o = std::min(o, d(i));
    }
  }
  return out;
}

/// Smallest distance of a limited joint to its limits (negative: beyond a limit).
inline double joint_margin(const ArmModel<double>& model, const VecX& q) {
  double m = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < model.dof(); ++i) {
    if (model.is_continuous(i)) continue;
    m = std::min({m, q(i) - model.lower_limits()(i), model.upper_limits()(i) - q(i)});
  }
  return m;
}

/// Largest |s - s*| of a camera (noise-free), +inf if a point has no image.
inline double feature_error(const Pose& base_T_camera,
                            const std::vector<Vec3>& base_points,
                            const VecX& s_star) {
  const Pose cam_T_base = base_T_camera.inverse();
  double e = 0.0;
  for (std::size_t i = 0; i < base_points.size(); ++i) {
    Vec2 s;
    if (project<double>(cam_T_base * base_points[i], &s) != ProjectionStatus::Ok) {
      return std::numeric_limits<double>::infinity();
    }
    const Index k = 2 * static_cast<Index>(i);
    e = std::max({e, std::abs(s.x() - s_star(k)), std::abs(s.y() - s_star(k + 1))});
  }
  return e;
}

// --- Generator -----------------------------------------------------------------------------------

namespace detail {

inline double mirror_sign(std::size_t arm, std::size_t joint) {
  return arm == 1 && joint % 2 == 0 ? -1.0 : 1.0;  // the left arm: pan and rolls change sign
}

inline VecX draw_joints(Random& rng,
                        std::size_t arm,
                        const std::array<double, 7>& lo,
                        const std::array<double, 7>& hi) {
  VecX q(7);
  for (std::size_t j = 0; j < 7; ++j) {
    q(static_cast<Index>(j)) = mirror_sign(arm, j) * rng.uniform(lo[j], hi[j]);
  }
  return q;
}

/// True if every target point (at rest and at both ends of its sway) is in front of the camera
/// at q, at least min_depth away, and within |X|, |Y| <= limit.
inline bool visible_from(const ArmModel<double>& model,
                         const VecX& q,
                         const TargetSpec& t,
                         double min_depth,
                         double limit) {
  ArmData<double> data(model);
  forward_kinematics(model, q, data);
  const Pose cam_T_base = data.base_T_tip.inverse();
  const double amp = t.moving ? t.amplitude : 0.0;
  for (double sgn : {0.0, 1.0, -1.0}) {
    for (const Vec3& p : t.points) {
      const Vec3 c = cam_T_base * (p + sgn * amp * t.direction);
      if (!(c.z() >= min_depth)) return false;
      if (std::abs(c.x() / c.z()) > limit || std::abs(c.y() / c.z()) > limit) return false;
    }
  }
  return true;
}

inline bool inside_limits(const ArmModel<double>& model, const VecX& q) {
  return joint_margin(model, q) >= 0.0;
}

/// The geometry the generator checks, built once per scenario.
class GeneratorGeometry {
 public:
  GeneratorGeometry(const Robot& robot, double link_radius) : robot_(robot) {
    DistanceSetOptions o;
    o.inter_arm = true;
    o.obstacles = false;
    o.link_radius = link_radius;
    arms_ = std::make_unique<DistanceSet>(
        std::vector<const ArmModel<double>*>{&robot.arms[0], &robot.arms[1]},
        std::vector<Obstacle>{}, o);
    link_radius_ = link_radius;
  }
  double arm_distance(const VecX& q0, const VecX& q1) const {
    ArmData<double> d0(robot_.arms[0]), d1(robot_.arms[1]);
    forward_kinematics(robot_.arms[0], q0, d0);
    forward_kinematics(robot_.arms[1], q1, d1);
    return min_distances(*arms_, {&d0, &d1}, 0.0).arms;
  }
  double obstacle_distance(std::size_t arm, const VecX& q, const Obstacle& obstacle) const {
    DistanceSetOptions o;
    o.inter_arm = false;
    o.obstacles = true;
    o.link_radius = link_radius_;
    const DistanceSet set({&robot_.arms[arm]}, {obstacle}, o);
    ArmData<double> d(robot_.arms[arm]);
    forward_kinematics(robot_.arms[arm], q, d);
    return min_distances(set, {&d}, 0.0).obstacle[0];
  }

 private:
  const Robot& robot_;
  std::unique_ptr<DistanceSet> arms_;
  double link_radius_ = 0.0;
};

}  // namespace detail

/// @brief Scenario `index` of the campaign `seed`: a pure function of its arguments.
/// Every start and goal is inside the joint limits, keeps d >= d_min + margin between the arms
/// and to every obstacle (every start/goal of one arm against every start/goal of the other), the
/// synchronous straight joint paths between successive goals keep the arms d_min + margin apart,
/// and every target is in view of the configuration it is approached from.
/// @throws vpc::InvalidArgument if no scenario passes the checks in g.max_attempts draws.
inline Scenario generate_scenario(const Robot& robot,
                                  std::uint64_t seed,
                                  int index,
                                  const GeneratorOptions& g = {},
                                  const VpcOptions& vpc = paper_vpc_options()) {
  VPC_CHECK(robot.arms.size() == static_cast<std::size_t>(kArms), "generate_scenario",
            "expected the two PR2 arms");
  Random rng(seed, static_cast<std::uint64_t>(index));
  const detail::GeneratorGeometry geo(robot, vpc.link_radius);
  const double clear = vpc.d_min + g.margin;
  for (int attempt = 1; attempt <= g.max_attempts; ++attempt) {
    Scenario sc;
    sc.seed = seed;
    sc.index = index;
    sc.attempts = attempt;
    sc.noise_std = rng.uniform(0.0, g.noise_max);
    std::array<int, kArms> count{};
    for (int& c : count) c = rng.integer(g.min_targets, g.max_targets);
    const int n_obstacles = rng.integer(0, g.max_obstacles);
    // Start near q_init.
    for (std::size_t a = 0; a < kArms; ++a) {
      sc.q_start.push_back(detail::draw_joints(rng, a, g.start_lo, g.start_hi));
    }
    if (!detail::inside_limits(robot.arms[0], sc.q_start[0]) ||
        !detail::inside_limits(robot.arms[1], sc.q_start[1]) ||
        geo.arm_distance(sc.q_start[0], sc.q_start[1]) < clear) {
      continue;
    }
    // The sequence of each arm.
    bool ok = true;
    sc.targets.resize(kArms);
    for (std::size_t a = 0; a < kArms && ok; ++a) {
      const ArmModel<double>& model = robot.arms[a];
      ArmData<double> from_data(model), goal_data(model);
      VecX q_from = sc.q_start[a];
      for (int k = 0; k < count[a] && ok; ++k) {
        forward_kinematics(model, q_from, from_data);
        bool found = false;
        for (int tries = 0; tries < g.goal_attempts && !found; ++tries) {
          TargetSpec t;
          t.q_goal = detail::draw_joints(rng, a, g.goal_lo, g.goal_hi);
          t.side = rng.uniform(g.side_min, g.side_max);
          t.depth = rng.uniform(g.depth_min, g.depth_max);
          t.depth_error = rng.uniform(-g.depth_error, g.depth_error);
          t.moving = rng.chance(g.moving_probability);
          if (t.moving) {
            t.direction = rng.unit_vector();
            t.amplitude = rng.uniform(g.amplitude_min, g.amplitude_max);
            t.frequency = rng.uniform(g.frequency_min, g.frequency_max);
            t.phase = rng.uniform(0.0, 2.0 * kPi);
          }
          if (!detail::inside_limits(model, t.q_goal)) continue;
          if ((t.q_goal - q_from).cwiseAbs().maxCoeff() > g.max_joint_travel) continue;
          forward_kinematics(model, t.q_goal, goal_data);
          const Vec3 p = goal_data.base_T_tip.translation();
          if ((p.array() < g.zone_min.array()).any() || (p.array() > g.zone_max.array()).any()) {
            continue;
          }
          if (goal_data.base_T_tip.linear().col(2).x() < g.min_forward) continue;
          const double move = (p - from_data.base_T_tip.translation()).norm();
          const double turn = Eigen::AngleAxisd(from_data.base_T_tip.linear().transpose() *
                                                goal_data.base_T_tip.linear())
                                  .angle();
          if (move < g.min_camera_move && turn < g.min_camera_turn) continue;
          const SquareTarget sq = square_target(goal_data.base_T_tip, t.depth, t.side);
          t.points = sq.base_points;
          t.s_star = sq.s_star;
          t.z_true = sq.z_star;
          if (!detail::visible_from(model, q_from, t, g.min_point_depth, g.image_limit)) continue;
          if (!detail::visible_from(model, t.q_goal, t, g.min_point_depth, g.image_limit)) {
            continue;  // a swaying target stays in view at the goal
          }
          found = true;
          q_from = t.q_goal;
          sc.targets[a].push_back(std::move(t));
        }
        ok = found;
      }
    }
    if (!ok) continue;
    // The configurations of each arm (start, goals), every one against every one of the other.
    std::array<std::vector<VecX>, kArms> configs;
    for (std::size_t a = 0; a < kArms; ++a) {
      configs[a].push_back(sc.q_start[a]);
      for (const TargetSpec& t : sc.targets[a]) configs[a].push_back(t.q_goal);
    }
    for (const VecX& q0 : configs[0]) {
      for (const VecX& q1 : configs[1]) ok = ok && geo.arm_distance(q0, q1) >= clear;
    }
    // Synchronous straight joint paths, segment k of both arms (an arm done holds its goal).
    const std::size_t segments = std::max(configs[0].size(), configs[1].size()) - 1;
    for (std::size_t k = 0; k < segments && ok; ++k) {
      std::array<VecX, kArms> from, to;
      for (std::size_t a = 0; a < kArms; ++a) {
        const std::size_t last = configs[a].size() - 1;
        from[a] = configs[a][std::min(k, last)];
        to[a] = configs[a][std::min(k + 1, last)];
      }
      for (int s = 1; s <= g.path_samples && ok; ++s) {
        const double u = static_cast<double>(s) / static_cast<double>(g.path_samples + 1);
        const VecX q0 = (1 - u) * from[0] + u * to[0];
        const VecX q1 = (1 - u) * from[1] + u * to[1];
        ok = geo.arm_distance(q0, q1) >= clear;
      }
    }
    if (!ok) continue;
    // Obstacles: uniform in a box, or next to an arm's straight path between two of its goals.
    for (int o = 0; o < n_obstacles; ++o) {
      for (int tries = 0; tries < g.obstacle_attempts; ++tries) {
        const double radius = rng.uniform(0.0, g.obstacle_radius_max);
        Vec3 c;
        if (rng.chance(g.obstacle_near_path_probability)) {
          const std::size_t a = static_cast<std::size_t>(rng.integer(0, kArms - 1));
          const int k = rng.integer(0, static_cast<int>(configs[a].size()) - 2);
          const double u = rng.uniform(0.2, 0.8);
          const VecX q = (1 - u) * configs[a][static_cast<std::size_t>(k)] +
                         u * configs[a][static_cast<std::size_t>(k + 1)];
          ArmData<double> d(robot.arms[a]);
          forward_kinematics(robot.arms[a], q, d);
          // A point on the upper arm, forearm or wrist-to-camera link.
          const int j = rng.integer(1, 3);
          const Vec3 p0 = d.origins.col(j == 1 ? 1 : (j == 2 ? 3 : 5));
          const Vec3 p1 =
              j == 3 ? Vec3(d.base_T_tip.translation()) : Vec3(d.origins.col(j == 1 ? 3 : 5));
          const Vec3 p = p0 + rng.uniform() * (p1 - p0);
          c = p + rng.unit_vector() *
                      (radius + rng.uniform(g.obstacle_offset_min, g.obstacle_offset_max));
        } else {
          for (int i = 0; i < 3; ++i) {
            c(i) = rng.uniform(g.obstacle_zone_min(i), g.obstacle_zone_max(i));
          }
        }
        const Obstacle obstacle =
            Obstacle::sphere(c, radius, "sphere " + std::to_string(sc.obstacles.size() + 1));
        bool clear_everywhere = true;
        for (std::size_t a = 0; a < kArms && clear_everywhere; ++a) {
          for (const VecX& q : configs[a]) {
            if (geo.obstacle_distance(a, q, obstacle) < clear) {
              clear_everywhere = false;
              break;
            }
          }
        }
        if (clear_everywhere) {
          sc.obstacles.push_back(obstacle);
          break;
        }
      }
    }
    return sc;
  }
  ::vpc::detail::raise("generate_scenario",
                       "no valid scenario in " + std::to_string(g.max_attempts) + " draws (seed " +
                           std::to_string(seed) + ", index " + std::to_string(index) + ")");
}

// --- Ground truth --------------------------------------------------------------------------------

/// Ground-truth constraint violations, counted per checked state (or applied command) and kind.
struct Violations {
  long d_min_arms = 0;      ///< states with a true inter-arm distance < d_min - 1e-6.
  long d_min_obstacle = 0;  ///< states with a true arm-obstacle distance < d_min - 1e-6.
  long joint_limits = 0;    ///< states with a joint beyond a limit by more than 1e-9.
  long velocity_bound = 0;  ///< applied commands with |dq_i| > velocity_bound_first + 1e-9.
  std::string first;        ///< description of the first one.

  long d_min() const { return d_min_arms + d_min_obstacle; }
  long total() const { return d_min() + joint_limits + velocity_bound; }
  Violations& operator+=(const Violations& o) {
    if (first.empty() && !o.first.empty()) first = o.first;
    d_min_arms += o.d_min_arms;
    d_min_obstacle += o.d_min_obstacle;
    joint_limits += o.joint_limits;
    velocity_bound += o.velocity_bound;
    return *this;
  }
};

/// The true state of the constraints at the simulator's state.
struct TrueState {
  Distances d;                         ///< true distances.
  std::array<double, kArms> margin{};  ///< per arm, smallest distance of a joint to its limits.
};

/// @brief Measures the constraints in the simulator's ground truth (its joints and FK, the true
/// obstacles) and counts the violations, independently of the controller.
class GroundTruth {
 public:
  static constexpr double kDistanceTolerance = 1e-6;  ///< m.
  static constexpr double kJointTolerance = 1e-9;     ///< rad.
  static constexpr double kVelocityTolerance = 1e-9;  ///< rad/s.

  /// `arms` must outlive this object.
  GroundTruth(const std::vector<ArmModel<double>>& arms,
              std::vector<Obstacle> obstacles,
              const VpcOptions& o)
      : options_(o) {
    DistanceSetOptions dopt;
    dopt.inter_arm = o.arm_distances;
    dopt.obstacles = o.obstacle_distances;
    dopt.link_radius = o.link_radius;
    std::vector<const ArmModel<double>*> models;
    for (const auto& a : arms) models.push_back(&a);
    set_ = std::make_unique<DistanceSet>(models, std::move(obstacles), dopt);
  }

  TrueState measure(const Simulator& sim) const {
    std::vector<const ArmData<double>*> data;
    TrueState s;
    for (Index a = 0; a < sim.arms(); ++a) {
      data.push_back(&sim.data(a));
      s.margin[static_cast<std::size_t>(a)] = joint_margin(sim.model(a), sim.q(a));
    }
    s.d = min_distances(*set_, data, sim.time());
    return s;
  }

  /// Counts the violations of a state at time t into v; returns how many kinds were violated.
  int check_state(const TrueState& s, double t, Violations* v) const {
    int n = 0;
    const double d_lim = options_.d_min - kDistanceTolerance;
    if (options_.arm_distances && s.d.arms < d_lim) {
      ++v->d_min_arms;
      note(v, "inter-arm distance " + std::to_string(s.d.arms) + " m < d_min", t);
      ++n;
    }
    if (options_.obstacle_distances && s.d.min_obstacle() < d_lim) {
      ++v->d_min_obstacle;
      note(v, "obstacle distance " + std::to_string(s.d.min_obstacle()) + " m < d_min", t);
      ++n;
    }
    if (options_.joint_limits && std::min(s.margin[0], s.margin[1]) < -kJointTolerance) {
      ++v->joint_limits;
      note(v,
           "joint beyond its limit by " + std::to_string(-std::min(s.margin[0], s.margin[1])) +
               " rad",
           t);
      ++n;
    }
    return n;
  }

  /// Counts an applied command beyond velocity_bound_first into v; returns 1 if so.
  int check_command(const std::vector<VecX>& dq, double t, Violations* v) const {
    double m = 0.0;
    for (const VecX& d : dq) {
      if (d.size() > 0) m = std::max(m, d.cwiseAbs().maxCoeff());
      if (!d.allFinite()) m = std::numeric_limits<double>::infinity();
    }
    if (m > options_.velocity_bound_first + kVelocityTolerance) {
      ++v->velocity_bound;
      note(v, "applied |dq| = " + std::to_string(m) + " rad/s > velocity_bound_first", t);
      return 1;
    }
    return 0;
  }

  const DistanceSet& distance_set() const { return *set_; }

 private:
  static void note(Violations* v, const std::string& what, double t) {
    if (v->first.empty()) v->first = what + " at t = " + std::to_string(t) + " s";
  }
  VpcOptions options_;
  std::unique_ptr<DistanceSet> set_;
};

// --- Runs ----------------------------------------------------------------------------------------

/// How a run is simulated and judged.
struct RunOptions {
  double duration = 8.0;    ///< simulated time allowed per target, s.
  double tolerance = 1e-3;  ///< a static target is reached when its true (noise-free) feature
                            ///< error max |s - s*| <= tolerance + noise_factor * noise std.
  double noise_factor = 3.0;
  double tracking_tolerance = 0.02;  ///< a swaying target is reached when the true error stays
                                     ///< <= tracking_tolerance + noise_factor * noise std ...
  double tracking_hold = 0.5;        ///< ... for this long, s.
  double stall_window = 1.0;         ///< failure analysis: the error of the last window (s) ...
  double stall_progress = 0.8;       ///< ... fell below this fraction: "still converging".
  double active_margin = 0.01;       ///< a constraint within this (m, rad) of its bound is active.
  VpcOptions vpc = paper_vpc_options();
  ControllerOptions controller = paper_controller_options();
};

/// Every StepStatus (or CommandSource) the library names: the values 0, 1, ... up to the first
/// one whose to_string() is "unknown", so that a status added to the library is counted too.
template <typename Enum>
std::vector<Enum> known_values() {
  std::vector<Enum> v;
  for (int k = 0; k < 64; ++k) {
    const Enum e = static_cast<Enum>(k);
    if (std::string(to_string(e)) == "unknown") break;
    v.push_back(e);
  }
  return v;
}

/// Counts per status or command source.
using StatusCounts = std::map<StepStatus, long>;
using SourceCounts = std::map<CommandSource, long>;

/// What happened to one target of a sequence.
struct TargetOutcome {
  int arm = 0;
  int index = 0;  ///< position in the arm's sequence.
  bool moving = false;
  bool reached = false;
  double time_to_converge = std::numeric_limits<double>::quiet_NaN();  ///< from its start, s.
  double start_error = 0.0;  ///< true feature error when it was set.
  double final_error = 0.0;  ///< true feature error when it was reached or abandoned.
  std::string cause;         ///< for a target not reached: why (see classify in run_scenario).
  StepStatus dominant_status = StepStatus::Solved;  ///< most frequent status while it was active.
};

/// One step of a run, for the log of a replayed run (--only).
struct StepLog {
  double t = 0.0;
  std::array<VecX, kArms> q;  ///< true joints per arm.
  std::array<int, kArms> target{};
  std::array<double, kArms> error{};  ///< true feature error per arm.
  Distances d;
  double joint_margin = 0.0;
  StepStatus status = StepStatus::Solved;
  CommandSource source = CommandSource::Zero;
  double step_ms = 0.0;
  double max_abs_dq = 0.0;
  int evaluations = 0;
  std::string message;  ///< the controller's explanation of a status other than Solved.
};

/// Result of one run.
struct RunResult {
  int index = 0;
  bool ok = false;    ///< the run completed (no exception).
  std::string error;  ///< the exception's message otherwise.
  int obstacles = 0;
  int moving = 0;
  double noise_std = 0.0;
  int attempts = 0;
  long steps = 0;
  double sim_time = 0.0;
  double wall_time = 0.0;
  Violations violations;
  std::vector<TargetOutcome> targets;
  StatusCounts status_counts;
  SourceCounts source_counts;
  std::map<std::string, long> zero_reasons;  ///< steps with a zero command, by controller message.
  std::vector<double> step_ms;
  double min_d_arms = std::numeric_limits<double>::infinity();
  double min_d_obstacle = std::numeric_limits<double>::infinity();
  double min_joint_margin = std::numeric_limits<double>::infinity();
  double max_abs_dq = 0.0;

  int reached() const {
    int n = 0;
    for (const auto& t : targets) n += t.reached ? 1 : 0;
    return n;
  }
  bool succeeded() const { return ok && reached() == static_cast<int>(targets.size()); }
};

/// The controller's message without its figures (numbers become '#', the largest violation and
/// its row are dropped), so that the steps with the same reason are counted together.
inline std::string message_kind(const std::string& message) {
  std::string m = message.substr(0, message.find("; largest violation"));
  std::string out;
  bool in_number = false;
  for (std::size_t i = 0; i < m.size() && out.size() < 160; ++i) {
    const char c = m[i];
    const bool digit = std::isdigit(static_cast<unsigned char>(c)) != 0 ||
                       (in_number && (c == '.' || c == 'e' || c == '-' || c == '+'));
    if (digit) {
      if (!in_number) out += '#';
      in_number = true;
    } else {
      in_number = false;
      out += c == '"' ? '\'' : c;
    }
  }
  return out.empty() ? "(no message)" : out;
}

/// @brief Runs a scenario in closed loop: at every period, measure, check the ground truth, step
/// the controller, apply its command. Each arm works through its sequence: when its target is
/// reached (or its time is up) the next one is set, by building a new controller and simulator
/// from the current joints and time. The run ends when every arm is through its sequence, so it
/// lasts at most (longest sequence) x duration of simulated time, and each step at most the
/// solver's budget of wall time.
inline RunResult run_scenario(const Robot& robot,
                              const Scenario& sc,
                              const RunOptions& ro = {},
                              const std::function<void(const StepLog&)>& on_step = {}) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  RunResult r;
  r.index = sc.index;
  r.obstacles = static_cast<int>(sc.obstacles.size());
  r.moving = sc.moving_count();
  r.noise_std = sc.noise_std;
  r.attempts = sc.attempts;
  const std::vector<ArmModel<double>> arms = robot.arms;  // this run's own copies
  const GroundTruth gt(arms, sc.obstacles, ro.vpc);
  const double dt = ro.vpc.dt;
  const double tol = ro.tolerance + ro.noise_factor * sc.noise_std;
  const double track_tol = ro.tracking_tolerance + ro.noise_factor * sc.noise_std;
  const long hold_steps = std::max(1L, std::lround(ro.tracking_hold / dt));
  const long window = std::max(1L, std::lround(ro.stall_window / dt));

  struct ArmState {
    std::size_t current = 0;
    bool done = false;
    double started = 0.0;
    double start_error = 0.0;
    long below = 0;  // consecutive steps within the tracking tolerance
    std::vector<double> errors;
    StatusCounts status;
    std::vector<bool> invalid;  // per step: the measurement was rejected
    std::vector<bool> zero;     // per step: no feasible command, zero applied
  };
  std::array<ArmState, kArms> st;

  std::vector<VecX> q = sc.q_start;
  std::unique_ptr<VpcController> controller;
  std::unique_ptr<Simulator> sim;
  int segment = 0;
  double t = 0.0;
  const auto build = [&]() {
    std::vector<ArmTask> tasks;
    std::vector<SimulatedTarget> targets;
    for (std::size_t a = 0; a < kArms; ++a) {
      const TargetSpec& tg = sc.targets[a][st[a].current];
      tasks.push_back({arms[a], tg.s_star, tg.z_star()});
      targets.push_back(tg.simulated());
    }
    controller = std::make_unique<VpcController>(tasks, sc.obstacles, ro.vpc, ro.controller);
    SimulatorOptions so;
    so.feature_noise_std = sc.noise_std;
    Random seeds(sc.seed, static_cast<std::uint64_t>(sc.index),
                 1 + static_cast<std::uint64_t>(segment));
    so.seed = static_cast<unsigned>(seeds.bits() & 0xffffffffu);
    sim = std::make_unique<Simulator>(arms, targets, so);
    sim->reset(q, t);
  };
  build();

  std::vector<ArmMeasurement> m(kArms);
  std::vector<CameraMeasurement> cm(kArms);
  for (;;) {
    t = sim->time();
    const TrueState truth = gt.measure(*sim);
    gt.check_state(truth, t, &r.violations);
    r.min_d_arms = std::min(r.min_d_arms, truth.d.arms);
    r.min_d_obstacle = std::min(r.min_d_obstacle, truth.d.min_obstacle());
    r.min_joint_margin = std::min({r.min_joint_margin, truth.margin[0], truth.margin[1]});
    for (std::size_t a = 0; a < kArms; ++a) cm[a] = sim->measure(static_cast<Index>(a));

    bool changed = false;
    std::array<double, kArms> err{};
    for (std::size_t a = 0; a < kArms; ++a) {
      const Index ai = static_cast<Index>(a);
      ArmState& s = st[a];
      const TargetSpec& tg = sc.targets[a][s.current];
      err[a] = feature_error(sim->data(ai).base_T_tip, sim->target_points(ai, t), tg.s_star);
      if (s.done) continue;
      if (s.errors.empty()) s.start_error = err[a];
      s.errors.push_back(err[a]);
      bool reached = false;
      if (tg.moving) {
        s.below = err[a] <= track_tol ? s.below + 1 : 0;
        reached = s.below >= hold_steps;
      } else {
        reached = err[a] <= tol;
      }
      const bool timeout = t - s.started >= ro.duration - 1e-9;
      if (!reached && !timeout) continue;
      TargetOutcome out;
      out.arm = static_cast<int>(a);
      out.index = static_cast<int>(s.current);
      out.moving = tg.moving;
      out.reached = reached;
      out.start_error = s.start_error;
      out.final_error = err[a];
      long most = -1;
      for (const auto& [status, count] : s.status) {
        if (count > most) {
          most = count;
          out.dominant_status = status;
        }
      }
      if (reached) {
        // A swaying target: from the first step of the window it stayed within the tolerance.
        out.time_to_converge =
            t - s.started - (tg.moving ? static_cast<double>(hold_steps - 1) * dt : 0.0);
      } else {
        // Why it was not reached, from the last window of the target's time.
        const std::size_t n = s.errors.size();
        const double before = n > static_cast<std::size_t>(window)
                                  ? s.errors[n - 1 - static_cast<std::size_t>(window)]
                                  : s.start_error;
        long invalid = 0, zero = 0;
        for (std::size_t i = s.invalid.size() > static_cast<std::size_t>(window)
                                 ? s.invalid.size() - static_cast<std::size_t>(window)
                                 : 0;
             i < s.invalid.size(); ++i) {
          invalid += s.invalid[i] ? 1 : 0;
          zero += s.zero[i] ? 1 : 0;
        }
        double image = 0.0;
        if (cm[a].s.allFinite()) image = cm[a].s.cwiseAbs().maxCoeff();
        const double img_lim = std::min({ro.vpc.image_max.x(), ro.vpc.image_max.y(),
                                         -ro.vpc.image_min.x(), -ro.vpc.image_min.y()});
        const double active = ro.vpc.d_min + ro.active_margin;
        if (!std::isfinite(err[a]) || 2 * invalid > window) {
          out.cause = "target out of view";
        } else if (2 * zero > window) {
          out.cause = "no feasible command (zero input applied)";
        } else if (!tg.moving && err[a] < ro.stall_progress * before) {
          out.cause = "still converging at the time limit";
        } else if (truth.d.arms < active) {
          out.cause = "stalled at d_min between the arms";
        } else if (truth.d.obstacle[a] < active) {
          out.cause = "stalled at d_min from an obstacle";
        } else if (truth.margin[a] < ro.active_margin) {
          out.cause = "stalled at a joint limit";
        } else if (image > img_lim - 0.1) {
          out.cause = "stalled at the image bound";
        } else if (tg.moving) {
          out.cause = "swaying target: tracking error above the tolerance";
        } else {
          out.cause = "stalled away from the constraints (local minimum)";
        }
      }
      r.targets.push_back(out);
      if (s.current + 1 < sc.targets[a].size()) {
        ++s.current;
        s.started = t;
        s.errors.clear();
        s.invalid.clear();
        s.zero.clear();
        s.status.clear();
        s.below = 0;
        changed = true;
      } else {
        s.done = true;
      }
    }
    if (std::all_of(st.begin(), st.end(), [](const ArmState& s) { return s.done; })) break;
    if (changed) {
      for (std::size_t a = 0; a < kArms; ++a) q[a] = sim->q(static_cast<Index>(a));
      ++segment;
      build();
      for (std::size_t a = 0; a < kArms; ++a) {
        const Index ai = static_cast<Index>(a);
        cm[a] = sim->measure(ai);
        err[a] = feature_error(sim->data(ai).base_T_tip, sim->target_points(ai, t),
                               sc.targets[a][st[a].current].s_star);
        if (!st[a].done && st[a].errors.empty()) {
          st[a].start_error = err[a];
          st[a].errors.push_back(err[a]);
        }
      }
    }
    for (std::size_t a = 0; a < kArms; ++a) {
      m[a].q = sim->q(static_cast<Index>(a));
      m[a].s = cm[a].s;
      m[a].z = cm[a].z;
    }
    const StepResult step = controller->step(m, t);
    ++r.steps;
    ++r.status_counts[step.status];
    ++r.source_counts[step.source];
    if (step.source == CommandSource::Zero) ++r.zero_reasons[message_kind(step.message)];
    r.step_ms.push_back(1e3 * step.solve_time_s);
    for (std::size_t a = 0; a < kArms; ++a) {
      if (st[a].done) continue;
      ++st[a].status[step.status];
      st[a].invalid.push_back(step.status == StepStatus::InvalidInput);
      st[a].zero.push_back(step.source == CommandSource::Zero);
    }
    gt.check_command(step.command, t, &r.violations);
    double max_dq = 0.0;
    for (const VecX& d : step.command) max_dq = std::max(max_dq, d.cwiseAbs().maxCoeff());
    r.max_abs_dq = std::max(r.max_abs_dq, max_dq);
    if (on_step) {
      StepLog l;
      l.t = t;
      for (std::size_t a = 0; a < kArms; ++a) {
        l.target[a] = static_cast<int>(st[a].current);
        l.q[a] = m[a].q;
      }
      l.error = err;
      l.d = truth.d;
      l.joint_margin = std::min(truth.margin[0], truth.margin[1]);
      l.status = step.status;
      l.source = step.source;
      l.step_ms = 1e3 * step.solve_time_s;
      l.max_abs_dq = max_dq;
      l.evaluations = step.evaluations;
      l.message = step.message;
      std::replace(l.message.begin(), l.message.end(), '"', '\'');
      on_step(l);
    }
    sim->step(step.command, dt);
  }
  r.sim_time = sim->time();
  r.ok = true;
  r.wall_time = std::chrono::duration<double>(Clock::now() - wall0).count();
  return r;
}

// --- Campaign ------------------------------------------------------------------------------------

/// A campaign: which scenarios, how many threads, how they are run.
struct CampaignConfig {
  int n = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  GeneratorOptions generator;
  RunOptions run;
};

/// Generates and runs scenario i; never throws (an exception becomes RunResult::error).
inline RunResult run_one(const Robot& robot, const CampaignConfig& c, int i) {
  try {
    const Scenario sc = generate_scenario(robot, c.seed, i, c.generator, c.run.vpc);
    return run_scenario(robot, sc, c.run);
  } catch (const std::exception& e) {
    RunResult r;
    r.index = i;
    r.error = e.what();
    return r;
  }
}

/// @brief Runs scenarios 0 .. n-1 on c.jobs threads; results by index (independent of jobs).
/// @param[in] progress  optional, called (serialised) after each run with the number done.
inline std::vector<RunResult> run_campaign(
    const Robot& robot,
    const CampaignConfig& c,
    const std::function<void(const RunResult&, int)>& progress = {}) {
  std::vector<RunResult> results(static_cast<std::size_t>(std::max(c.n, 0)));
  std::atomic<int> next{0};
  std::mutex mutex;
  int finished = 0;
  const auto worker = [&]() {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= c.n) return;
      RunResult r = run_one(robot, c, i);
      const std::lock_guard<std::mutex> lock(mutex);
      results[static_cast<std::size_t>(i)] = std::move(r);
      ++finished;
      if (progress) progress(results[static_cast<std::size_t>(i)], finished);
    }
  };
  const int jobs = std::max(1, std::min(c.jobs, c.n));
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (std::thread& th : threads) th.join();
  return results;
}

// --- Summary -------------------------------------------------------------------------------------

/// The figures of a campaign.
struct Summary {
  int runs = 0;
  int runs_ok = 0;  ///< completed without exception.
  int runs_succeeded = 0;
  long steps = 0;
  int targets = 0;
  int targets_reached = 0;
  int moving_targets = 0;
  int moving_reached = 0;
  Violations violations;
  int runs_with_violations = 0;
  std::vector<double> time_to_converge;
  std::vector<double> step_ms;
  StatusCounts status_counts;
  SourceCounts source_counts;
  std::map<std::string, int> failure_causes;
  std::map<std::string, int> failure_status;  ///< dominant status of the targets not reached.
  std::map<std::string, int> errors;          ///< exceptions, by message.
  std::map<std::string, long> zero_reasons;   ///< zero-command steps, by controller message.
  double min_d_arms = std::numeric_limits<double>::infinity();
  double min_d_obstacle = std::numeric_limits<double>::infinity();
  double min_joint_margin = std::numeric_limits<double>::infinity();
  double max_abs_dq = 0.0;
  double sim_time = 0.0;

  double success_rate() const {
    return targets > 0 ? static_cast<double>(targets_reached) / targets : 0.0;
  }
};

inline Summary summarize(const std::vector<RunResult>& results) {
  Summary s;
  for (const RunResult& r : results) {
    ++s.runs;
    if (!r.ok) {
      ++s.errors[r.error];
      continue;
    }
    ++s.runs_ok;
    s.runs_succeeded += r.succeeded() ? 1 : 0;
    s.steps += r.steps;
    s.violations += r.violations;
    s.runs_with_violations += r.violations.total() > 0 ? 1 : 0;
    for (const TargetOutcome& t : r.targets) {
      ++s.targets;
      s.targets_reached += t.reached ? 1 : 0;
      s.moving_targets += t.moving ? 1 : 0;
      s.moving_reached += t.moving && t.reached ? 1 : 0;
      if (t.reached) {
        s.time_to_converge.push_back(t.time_to_converge);
      } else {
        ++s.failure_causes[t.cause];
        ++s.failure_status[to_string(t.dominant_status)];
      }
    }
    s.step_ms.insert(s.step_ms.end(), r.step_ms.begin(), r.step_ms.end());
    for (const auto& [k, v] : r.status_counts) s.status_counts[k] += v;
    for (const auto& [k, v] : r.source_counts) s.source_counts[k] += v;
    for (const auto& [k, v] : r.zero_reasons) s.zero_reasons[k] += v;
    s.min_d_arms = std::min(s.min_d_arms, r.min_d_arms);
    s.min_d_obstacle = std::min(s.min_d_obstacle, r.min_d_obstacle);
    s.min_joint_margin = std::min(s.min_joint_margin, r.min_joint_margin);
    s.max_abs_dq = std::max(s.max_abs_dq, r.max_abs_dq);
    s.sim_time += r.sim_time;
  }
  return s;
}

// --- Output --------------------------------------------------------------------------------------

/// JSON string literal of s: quotes, backslashes and control characters escaped.
inline std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      o += buf;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

inline std::string stats_json(const std::vector<double>& v,
                              const std::vector<std::pair<std::string, double>>& ps) {
  std::string s = "{";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    s += (i ? ", " : "") + json_str(ps[i].first) + ": " + json_num(percentile(v, ps[i].second));
  }
  return s + "}";
}

template <typename Count>
std::string counts_json(const std::map<std::string, Count>& m) {
  std::string s = "{";
  bool first = true;
  for (const auto& [k, v] : m) {
    s += (first ? "" : ", ") + json_str(k) + ": " + std::to_string(v);
    first = false;
  }
  return s + "}";
}

/// campaign.json.
inline std::string campaign_json(const Summary& s, const CampaignConfig& c, double wall_time_s) {
  std::ostringstream f;
  const Violations& v = s.violations;
  f << "{\n";
  f << "  \"n\": " << c.n << ",\n";
  f << "  \"seed\": " << c.seed << ",\n";
  f << "  \"jobs\": " << c.jobs << ",\n";
  f << "  \"duration_per_target_s\": " << json_num(c.run.duration) << ",\n";
  f << "  \"tolerance\": " << json_num(c.run.tolerance) << ",\n";
  f << "  \"tracking_tolerance\": " << json_num(c.run.tracking_tolerance) << ",\n";
  f << "  \"runs\": " << s.runs << ",\n";
  f << "  \"runs_completed\": " << s.runs_ok << ",\n";
  f << "  \"runs_succeeded\": " << s.runs_succeeded << ",\n";
  f << "  \"steps\": " << s.steps << ",\n";
  f << "  \"simulated_time_s\": " << json_num(s.sim_time) << ",\n";
  f << "  \"targets\": " << s.targets << ",\n";
  f << "  \"targets_reached\": " << s.targets_reached << ",\n";
  f << "  \"success_rate\": " << json_num(s.success_rate()) << ",\n";
  f << "  \"static_targets\": {\"targets\": " << s.targets - s.moving_targets
    << ", \"reached\": " << s.targets_reached - s.moving_reached << "},\n";
  f << "  \"moving_targets\": {\"targets\": " << s.moving_targets
    << ", \"reached\": " << s.moving_reached << "},\n";
  f << "  \"violations\": {\"d_min\": " << v.d_min() << ", \"d_min_arms\": " << v.d_min_arms
    << ", \"d_min_obstacle\": " << v.d_min_obstacle << ", \"joint_limits\": " << v.joint_limits
    << ", \"velocity_bound\": " << v.velocity_bound << ", \"total\": " << v.total()
    << ", \"runs\": " << s.runs_with_violations
    << ", \"first\": " << (v.first.empty() ? std::string("null") : json_str(v.first)) << "},\n";
  f << "  \"ground_truth_extremes\": {\"min_d_arms\": " << json_num(s.min_d_arms)
    << ", \"min_d_obstacle\": " << json_num(s.min_d_obstacle)
    << ", \"min_joint_margin\": " << json_num(s.min_joint_margin)
    << ", \"max_abs_dq\": " << json_num(s.max_abs_dq) << "},\n";
  f << "  \"time_to_converge\": "
    << stats_json(s.time_to_converge, {{"median", 0.5}, {"p90", 0.9}, {"max", 1.0}}) << ",\n";
  f << "  \"step_time_ms\": "
    << stats_json(s.step_ms, {{"median", 0.5}, {"p99", 0.99}, {"max", 1.0}}) << ",\n";
  std::map<std::string, long> status, source;
  for (StepStatus k : known_values<StepStatus>()) {
    const auto it = s.status_counts.find(k);
    status[to_string(k)] = it == s.status_counts.end() ? 0 : it->second;
  }
  for (CommandSource k : known_values<CommandSource>()) {
    const auto it = s.source_counts.find(k);
    source[to_string(k)] = it == s.source_counts.end() ? 0 : it->second;
  }
  f << "  \"status_counts\": " << counts_json(status) << ",\n";
  f << "  \"source_counts\": " << counts_json(source) << ",\n";
  f << "  \"failure_causes\": " << counts_json(s.failure_causes) << ",\n";
  f << "  \"failure_dominant_status\": " << counts_json(s.failure_status) << ",\n";
  f << "  \"zero_command_reasons\": " << counts_json(s.zero_reasons) << ",\n";
  f << "  \"run_errors\": " << counts_json(s.errors) << ",\n";
  f << "  \"wall_time_s\": " << json_num(wall_time_s) << "\n";
  f << "}\n";
  return f.str();
}

/// runs.csv: one line per run.
inline std::string runs_csv(const std::vector<RunResult>& results) {
  std::ostringstream f;
  f << "run,completed,targets,reached,moving,obstacles,noise_std,steps,sim_time_s,wall_time_s,"
       "violations,v_d_min,v_joint_limits,v_velocity_bound,min_d_arms,min_d_obstacle,"
       "min_joint_margin,max_abs_dq,zero_commands,statuses,first_failure,error\n";
  for (const RunResult& r : results) {
    std::string failure;
    for (const TargetOutcome& t : r.targets) {
      if (!t.reached) {
        failure = "arm " + std::to_string(t.arm + 1) + " target " + std::to_string(t.index + 1) +
                  ": " + t.cause;
        break;
      }
    }
    std::string err = r.error;
    std::replace(err.begin(), err.end(), '"', '\'');
    std::string statuses;
    for (const auto& [k, v] : r.status_counts) {
      statuses +=
          (statuses.empty() ? "" : ";") + std::string(to_string(k)) + ":" + std::to_string(v);
    }
    const auto zero = r.source_counts.find(CommandSource::Zero);
    f << r.index << "," << (r.ok ? 1 : 0) << "," << r.targets.size() << "," << r.reached() << ","
      << r.moving << "," << r.obstacles << "," << num(r.noise_std) << "," << r.steps << ","
      << num(r.sim_time) << "," << num(r.wall_time) << "," << r.violations.total() << ","
      << r.violations.d_min() << "," << r.violations.joint_limits << ","
      << r.violations.velocity_bound << "," << num(r.min_d_arms) << "," << num(r.min_d_obstacle)
      << "," << num(r.min_joint_margin) << "," << num(r.max_abs_dq) << ","
      << (zero == r.source_counts.end() ? 0L : zero->second) << ",\"" << statuses << "\",\""
      << failure << "\",\"" << err << "\"\n";
  }
  return f.str();
}

/// targets.csv: one line per target of every run.
inline std::string targets_csv(const std::vector<RunResult>& results) {
  std::ostringstream f;
  f << "run,arm,target,moving,reached,time_to_converge_s,start_error,final_error,cause,"
       "dominant_status\n";
  for (const RunResult& r : results) {
    for (const TargetOutcome& t : r.targets) {
      f << r.index << "," << t.arm + 1 << "," << t.index + 1 << "," << (t.moving ? 1 : 0) << ","
        << (t.reached ? 1 : 0) << "," << num(t.time_to_converge) << "," << num(t.start_error) << ","
        << num(t.final_error) << ",\"" << t.cause << "\",\"" << to_string(t.dominant_status)
        << "\"\n";
    }
  }
  return f.str();
}

/// The step log of a replayed run: the header, then one line per step.
inline std::string log_csv_header() {
  std::string h =
      "t,target_arm1,target_arm2,error_arm1,error_arm2,d_arms,d_obstacle_arm1,d_obstacle_arm2,"
      "joint_margin,status,source,step_ms,evaluations,max_abs_dq,message";
  for (int a = 1; a <= kArms; ++a) {
    for (int j = 1; j <= 7; ++j) h += ",q" + std::to_string(j) + "_arm" + std::to_string(a);
  }
  return h + "\n";
}
inline std::string log_csv_line(const StepLog& l) {
  std::ostringstream f;
  f << num(l.t) << "," << l.target[0] + 1 << "," << l.target[1] + 1 << "," << num(l.error[0]) << ","
    << num(l.error[1]) << "," << num(l.d.arms) << "," << num(l.d.obstacle[0]) << ","
    << num(l.d.obstacle[1]) << "," << num(l.joint_margin) << "," << to_string(l.status) << ","
    << to_string(l.source) << "," << num(l.step_ms) << "," << l.evaluations << ","
    << num(l.max_abs_dq) << ",\"" << l.message << "\"";
  for (const VecX& q : l.q) {
    for (Index j = 0; j < q.size(); ++j) f << "," << num(q(j));
  }
  f << "\n";
  return f.str();
}

inline std::string vec_json(const VecX& v) {
  std::string s = "[";
  for (Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_num(v(i));
  return s + "]";
}
inline std::string vec3_json(const Vec3& v) { return vec_json(VecX(v)); }

/// A scenario as JSON (what --only prints).
inline std::string scenario_json(const Scenario& sc) {
  std::ostringstream f;
  f << "{\n  \"seed\": " << sc.seed << ",\n  \"index\": " << sc.index
    << ",\n  \"attempts\": " << sc.attempts << ",\n  \"noise_std\": " << json_num(sc.noise_std)
    << ",\n  \"arms\": [\n";
  for (std::size_t a = 0; a < sc.q_start.size(); ++a) {
    f << "    {\"arm\": " << a + 1 << ", \"q_start\": " << vec_json(sc.q_start[a])
      << ", \"targets\": [\n";
    for (std::size_t k = 0; k < sc.targets[a].size(); ++k) {
      const TargetSpec& t = sc.targets[a][k];
      f << "      {\"q_goal\": " << vec_json(t.q_goal) << ", \"side\": " << json_num(t.side)
        << ", \"depth\": " << json_num(t.depth) << ", \"depth_error\": " << json_num(t.depth_error)
        << ", \"moving\": " << (t.moving ? "true" : "false");
      if (t.moving) {
        f << ", \"direction\": " << vec3_json(t.direction)
          << ", \"amplitude\": " << json_num(t.amplitude)
          << ", \"frequency\": " << json_num(t.frequency) << ", \"phase\": " << json_num(t.phase);
      }
      f << ", \"s_star\": " << vec_json(t.s_star) << "}"
        << (k + 1 < sc.targets[a].size() ? "," : "") << "\n";
    }
    f << "    ]}" << (a + 1 < sc.q_start.size() ? "," : "") << "\n";
  }
  f << "  ],\n  \"obstacles\": [";
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o) {
    f << (o ? ", " : "")
      << "{\"center\": " << vec3_json(sc.obstacles[o].base_T_obstacle.translation())
      << ", \"radius\": " << json_num(sc.obstacles[o].radius) << "}";
  }
  f << "]\n}\n";
  return f.str();
}

// --- Command line --------------------------------------------------------------------------------

/// The command line of vpc_campaign.
struct CliOptions {
  int n = 1000;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string out = "results/campaign";
  double duration = 8.0;
  int only = -1;  ///< >= 0: replay this run alone.
  bool quiet = false;
  bool help = false;
  std::string model;  ///< URDF file; empty = the caller's default.
};

inline constexpr const char* kUsage =
    "usage: vpc_campaign [--n N] [--seed S] [--jobs J] [--out DIR] [--duration T] [--only I] "
    "[--model URDF] [--quiet]";

namespace detail {

inline bool parse_integer(const std::string& text, long long lo, long long hi, long long* out) {
  if (text.empty()) return false;
  std::size_t pos = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &pos, 10);
  } catch (const std::exception&) {
    return false;
  }
  if (pos != text.size() || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace detail

/// @brief Parses the arguments (without the program name). On an error, `error` is one line
/// naming the option and the expected value, and the result is false.
inline bool parse_cli(const std::vector<std::string>& args, CliOptions* o, std::string* error) {
  const auto fail = [&](const std::string& what) {
    *error = "vpc_campaign: " + what + "; " + kUsage;
    return false;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--quiet") {
      o->quiet = true;
      continue;
    }
    if (a == "-h" || a == "--help") {
      o->help = true;
      continue;
    }
    const bool takes_value = a == "--n" || a == "--seed" || a == "--jobs" || a == "--out" ||
                             a == "--duration" || a == "--only" || a == "--model";
    if (!takes_value) return fail("unknown option '" + a + "'");
    if (i + 1 >= args.size()) return fail(a + " needs a value");
    const std::string& v = args[++i];
    long long k = 0;
    if (a == "--n") {
      if (!detail::parse_integer(v, 1, 100000000, &k)) {
        return fail("--n: expected an integer >= 1, got '" + v + "'");
      }
      o->n = static_cast<int>(k);
    } else if (a == "--jobs") {
      if (!detail::parse_integer(v, 1, 4096, &k)) {
        return fail("--jobs: expected an integer in [1, 4096], got '" + v + "'");
      }
      o->jobs = static_cast<int>(k);
    } else if (a == "--only") {
      if (!detail::parse_integer(v, 0, 100000000, &k)) {
        return fail("--only: expected a run index >= 0, got '" + v + "'");
      }
      o->only = static_cast<int>(k);
    } else if (a == "--seed") {
      std::size_t pos = 0;
      unsigned long long s = 0;
      bool good = !v.empty() && std::isdigit(static_cast<unsigned char>(v[0]));
      if (good) {
        try {
          s = std::stoull(v, &pos, 10);
        } catch (const std::exception&) {
          good = false;
        }
      }
      if (!good || pos != v.size()) {
        return fail("--seed: expected an integer in [0, 2^64), got '" + v + "'");
      }
      o->seed = static_cast<std::uint64_t>(s);
    } else if (a == "--duration") {
      std::size_t pos = 0;
      double d = std::numeric_limits<double>::quiet_NaN();
      try {
        d = std::stod(v, &pos);
      } catch (const std::exception&) {
        pos = 0;
      }
      if (pos != v.size() || !(d > 0.0 && d <= 600.0)) {
        return fail("--duration: expected seconds per target in (0, 600], got '" + v + "'");
      }
      o->duration = d;
    } else if (a == "--out" || a == "--model") {
      if (v.empty() || v[0] == '-') return fail(a + ": expected a path, got '" + v + "'");
      (a == "--out" ? o->out : o->model) = v;
    }
  }
  return true;
}

}  // namespace vpc::campaign
