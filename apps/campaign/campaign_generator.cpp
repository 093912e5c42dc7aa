#include "campaign_generator.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <utility>

#include <vpc/constraints/collision.hpp>
#include <vpc/core/error.hpp>
#include <vpc/simulation/square_target.hpp>

#include "ground_truth.hpp"

namespace vpc::campaign {

using app::joint_margin;
using app::smallest_distances;

// --- Random numbers ------------------------------------------------------------------------------

namespace {

std::uint32_t lo(std::uint64_t v) { return static_cast<std::uint32_t>(v & 0xffffffffu); }
std::uint32_t hi(std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); }

}  // namespace

Random::Random(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  std::seed_seq seq{lo(seed), hi(seed), lo(index), hi(index), lo(stream), hi(stream), 0x76706331u};
  rng_.seed(seq);
}

int Random::integer(int a, int b) {
  const int k = a + static_cast<int>(std::floor(uniform() * static_cast<double>(b - a + 1)));
  return std::min(k, b);
}

Vec3 Random::unit_vector() {
  const double z = uniform(-1.0, 1.0);
  const double phi = uniform(0.0, 2.0 * kPi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// --- Robot and scenario --------------------------------------------------------------------------

Robot load_pr2(const std::string& urdf_file) {
  Robot r;
  UrdfOptions kinematics;  // the campaign's PR2 scenes keep the paper's segments
  kinematics.collision = false;
  r.arms.push_back(ArmModel<double>::from_urdf_file(urdf_file, "torso_lift_link",
                                                    "r_camera_optical_frame", kinematics));
  r.arms.push_back(ArmModel<double>::from_urdf_file(urdf_file, "torso_lift_link",
                                                    "l_camera_optical_frame", kinematics));
  return r;
}

VecX TargetSpec::z_star() const { return z_true * (1.0 + depth_error); }

Vec3 TargetSpec::offset(double t) const {
  return moving ? Vec3(direction * amplitude * std::sin(2.0 * kPi * frequency * t + phase))
                : Vec3::Zero();
}

SimulatedTarget TargetSpec::simulated() const {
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

int Scenario::target_count() const {
  int n = 0;
  for (const auto& t : targets) n += static_cast<int>(t.size());
  return n;
}

int Scenario::moving_count() const {
  int n = 0;
  for (const auto& ts : targets) {
    for (const auto& t : ts) n += t.moving ? 1 : 0;
  }
  return n;
}

// --- Generator -----------------------------------------------------------------------------------

namespace {

double mirror_sign(std::size_t arm, std::size_t joint) {
  return arm == 1 && joint % 2 == 0 ? -1.0 : 1.0;  // the left arm: pan and rolls change sign
}

VecX draw_joints(Random& rng,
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
bool visible_from(const ArmModel<double>& model,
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

bool inside_limits(const ArmModel<double>& model, const VecX& q) {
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
    return smallest_distances(*arms_, {&d0, &d1}, 0.0).arms;
  }
  double obstacle_distance(std::size_t arm, const VecX& q, const Obstacle& obstacle) const {
    DistanceSetOptions o;
    o.inter_arm = false;
    o.obstacles = true;
    o.link_radius = link_radius_;
    const DistanceSet set({&robot_.arms[arm]}, {obstacle}, o);
    ArmData<double> d(robot_.arms[arm]);
    forward_kinematics(robot_.arms[arm], q, d);
    return smallest_distances(set, {&d}, 0.0).obstacle[0];
  }

 private:
  const Robot& robot_;
  std::unique_ptr<DistanceSet> arms_;
  double link_radius_ = 0.0;
};

/// @brief A random target for arm `a` of `model`, approached from q_from (its camera at
/// `from`): its goal configuration, square and sway. Empty when the draw breaks a rule (limits,
/// joint travel, zone, view); the random numbers are drawn either way.
std::optional<TargetSpec> draw_target(Random& rng,
                                      const ArmModel<double>& model,
                                      std::size_t a,
                                      const VecX& q_from,
                                      const Pose& from,
                                      const GeneratorOptions& g) {
  TargetSpec t;
  t.q_goal = draw_joints(rng, a, g.goal_lo, g.goal_hi);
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
  if (!inside_limits(model, t.q_goal)) return std::nullopt;
  if ((t.q_goal - q_from).cwiseAbs().maxCoeff() > g.max_joint_travel) return std::nullopt;
  ArmData<double> goal_data(model);
  forward_kinematics(model, t.q_goal, goal_data);
  const Vec3 p = goal_data.base_T_tip.translation();
  if ((p.array() < g.zone_min.array()).any() || (p.array() > g.zone_max.array()).any()) {
    return std::nullopt;
  }
  if (goal_data.base_T_tip.linear().col(2).x() < g.min_forward) return std::nullopt;
  const double move = (p - from.translation()).norm();
  const double turn =
      Eigen::AngleAxisd(from.linear().transpose() * goal_data.base_T_tip.linear()).angle();
  if (move < g.min_camera_move && turn < g.min_camera_turn) return std::nullopt;
  const SquareTarget sq = square_target(goal_data.base_T_tip, t.depth, t.side);
  t.points = sq.base_points;
  t.s_star = sq.s_star;
  t.z_true = sq.z_star;
  if (!visible_from(model, q_from, t, g.min_point_depth, g.image_limit)) return std::nullopt;
  if (!visible_from(model, t.q_goal, t, g.min_point_depth, g.image_limit)) {
    return std::nullopt;  // a swaying target stays in view at the goal
  }
  return t;
}

/// The sequence of `count` targets of arm `a` from q_start, each found in at most
/// g.goal_attempts draws; empty when one is not.
std::optional<std::vector<TargetSpec>> draw_sequence(Random& rng,
                                                     const ArmModel<double>& model,
                                                     std::size_t a,
                                                     const VecX& q_start,
                                                     int count,
                                                     const GeneratorOptions& g) {
  std::vector<TargetSpec> sequence;
  ArmData<double> from(model);
  VecX q_from = q_start;
  for (int k = 0; k < count; ++k) {
    forward_kinematics(model, q_from, from);
    std::optional<TargetSpec> t;
    for (int tries = 0; tries < g.goal_attempts && !t; ++tries) {
      t = draw_target(rng, model, a, q_from, from.base_T_tip, g);
    }
    if (!t) return std::nullopt;
    q_from = t->q_goal;
    sequence.push_back(std::move(*t));
  }
  return sequence;
}

/// True if the arms stay `clear` apart: every configuration of one arm (start, goals) against
/// every one of the other, and g.path_samples points of the synchronous straight joint paths,
/// segment k of both arms (an arm done holds its goal).
bool arms_apart(const GeneratorGeometry& geo,
                const std::array<std::vector<VecX>, kArms>& configs,
                const GeneratorOptions& g,
                double clear) {
  bool ok = true;
  for (const VecX& q0 : configs[0]) {
    for (const VecX& q1 : configs[1]) ok = ok && geo.arm_distance(q0, q1) >= clear;
  }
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
  return ok;
}

/// @brief Sphere obstacle number `number`: uniform in a box, or next to an arm's straight path
/// between two of its configurations, `clear` from every configuration of both arms. Empty
/// when none is found in g.obstacle_attempts draws.
std::optional<Obstacle> draw_obstacle(Random& rng,
                                      const Robot& robot,
                                      const GeneratorGeometry& geo,
                                      const std::array<std::vector<VecX>, kArms>& configs,
                                      const GeneratorOptions& g,
                                      double clear,
                                      std::size_t number) {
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
      c = p +
          rng.unit_vector() * (radius + rng.uniform(g.obstacle_offset_min, g.obstacle_offset_max));
    } else {
      for (int i = 0; i < 3; ++i)
        c(i) = rng.uniform(g.obstacle_zone_min(i), g.obstacle_zone_max(i));
    }
    const Obstacle obstacle = Obstacle::sphere(c, radius, "sphere " + std::to_string(number));
    bool clear_everywhere = true;
    for (std::size_t a = 0; a < kArms && clear_everywhere; ++a) {
      for (const VecX& q : configs[a]) {
        if (geo.obstacle_distance(a, q, obstacle) < clear) {
          clear_everywhere = false;
          break;
        }
      }
    }
    if (clear_everywhere) return obstacle;
  }
  return std::nullopt;
}

}  // namespace

Scenario generate_scenario(const Robot& robot,
                           std::uint64_t seed,
                           int index,
                           const GeneratorOptions& g,
                           const VpcOptions& vpc) {
  VPC_CHECK(robot.arms.size() == static_cast<std::size_t>(kArms), "generate_scenario",
            "expected the two PR2 arms");
  Random rng(seed, static_cast<std::uint64_t>(index));
  const GeneratorGeometry geo(robot, vpc.link_radius);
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
      sc.q_start.push_back(draw_joints(rng, a, g.start_lo, g.start_hi));
    }
    if (!inside_limits(robot.arms[0], sc.q_start[0]) ||
        !inside_limits(robot.arms[1], sc.q_start[1]) ||
        geo.arm_distance(sc.q_start[0], sc.q_start[1]) < clear) {
      continue;
    }
    // The sequence of each arm.
    bool ok = true;
    for (std::size_t a = 0; a < kArms && ok; ++a) {
      std::optional<std::vector<TargetSpec>> sequence =
          draw_sequence(rng, robot.arms[a], a, sc.q_start[a], count[a], g);
      ok = sequence.has_value();
      if (ok) sc.targets.push_back(std::move(*sequence));
    }
    if (!ok) continue;
    std::array<std::vector<VecX>, kArms> configs;
    for (std::size_t a = 0; a < kArms; ++a) {
      configs[a].push_back(sc.q_start[a]);
      for (const TargetSpec& t : sc.targets[a]) configs[a].push_back(t.q_goal);
    }
    if (!arms_apart(geo, configs, g, clear)) continue;
    for (int o = 0; o < n_obstacles; ++o) {
      std::optional<Obstacle> obstacle =
          draw_obstacle(rng, robot, geo, configs, g, clear, sc.obstacles.size() + 1);
      if (obstacle) sc.obstacles.push_back(std::move(*obstacle));
    }
    return sc;
  }
  ::vpc::detail::raise("generate_scenario",
                       "no valid scenario in " + std::to_string(g.max_attempts) + " draws (seed " +
                           std::to_string(seed) + ", index " + std::to_string(index) + ")");
}

}  // namespace vpc::campaign
