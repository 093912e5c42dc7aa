// Example 06: your own robot, from its URDF and its collision meshes, checked on its own shapes.
//
// Two copies of your arm stand on one cell, `--separation` apart and facing each other, each with
// a camera at the end of its chain. For each goal pair, each camera must bring a 5 cm square to
// where it sees it at its goal, 0.25 m in front of it; the goals are drawn in the zone the arms
// share: in even pairs each on its own side, in odd pairs both past the middle, so that the
// forearms cross. Each pair runs the README's loop with the library's default options, and the
// true clearance is measured at every applied step on the URDF's own collision shapes (meshes
// and primitives, mesh to mesh with FCL: vpc::ShapeTruth), independently of the capsules the
// controller keeps apart. Prints one line per pair and the step-time median; exits 1 if a true
// clearance fell below its d_min (arm to arm, 0.1 m; link to link of one arm, self_d_min) by more
// than 1e-6 m, 2 if a pair could not start or was stopped, 3 if fewer pairs converged than
// --min-converged (7 in 8 by default).
//
// Usage: 06_your_own_robot [URDF BASE_LINK CAMERA_LINK] [--package NAME=FOLDER]...
//          [--camera-axes auto|optical|x-forward] [--separation M] [--pairs N] [--seed S]
//          [--deadline S] [--min-converged N] [--depth desired|real] [--control-horizon N]
//          [--collision-model capsules|mixed|paper-segments]
// Without arguments: the project's models/ur5.urdf, base_link to camera_optical_frame.
// Example, the public ROS description (its meshes named package://ur_description/...):
//   06_your_own_robot ur5_robot.urdf base_link ee_link --package ur_description=/opt/ur_description
//     --camera-axes x-forward
// --deadline replaces the step's 20 ms deadline (ControllerOptions::max_time_s) and reads it on the
// thread's CPU time (vpc::thread_cpu_seconds): a long one (1 s) makes every solve end on its
// evaluation cap, so that the results do not depend on the machine or its load.
// --depth desired gives the controller the target's desired depth z* (VpcOptions::depth =
// DepthPolicy::Desired) instead of each point's measured depth (the default; the simulator
// measures it exactly). --control-horizon sets the free inputs (VpcOptions::control_horizon, 0 ..
// 5, 0: every input; 3 by default).
// --collision-model replaces the distance rows' shapes (VpcOptions::collision_model); the ground
// truth stays the URDF's shapes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

namespace {

struct Arguments {
  std::string urdf = std::string(VPC_MODELS_DIR) + "/ur5.urdf";
  std::string base = "base_link", camera = "camera_optical_frame";
  vpc::UrdfOptions urdf_options;
  double separation = 0.8;
  int pairs = 8, min_converged = -1;
  unsigned seed = 1;
  double deadline = 0.0;  // 0: the default
  // The library's defaults unless the command line says otherwise.
  vpc::CollisionModel collision_model = vpc::VpcOptions{}.collision_model;
  vpc::DepthPolicy depth = vpc::VpcOptions{}.depth;
  int control_horizon = vpc::VpcOptions{}.control_horizon;
  bool verbose = false;
};

[[noreturn]] void usage(const std::string& error) {
  std::fprintf(stderr,
               "%s\nusage: 06_your_own_robot [URDF BASE_LINK CAMERA_LINK] [--package NAME=FOLDER]"
               "... [--camera-axes auto|optical|x-forward] [--separation M] [--pairs N] "
               "[--seed S] [--deadline S] [--min-converged N] [--depth desired|real] "
               "[--control-horizon N] [--collision-model capsules|mixed|paper-segments]\n",
               error.c_str());
  std::exit(64);
}

double number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) usage(flag + ": not a number: " + text);
  return v;
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag.rfind("--", 0) != 0) {
      positional.push_back(flag);
      continue;
    }
    if (i + 1 >= argc) usage(flag + ": missing its value");
    const char* value = argv[++i];
    if (flag == "--package") {
      const std::string entry = value;
      const std::size_t eq = entry.find('=');
      if (eq == std::string::npos || eq == 0)
        usage("--package: expected NAME=FOLDER, got " + entry);
      a.urdf_options.packages[entry.substr(0, eq)] = entry.substr(eq + 1);
    } else if (flag == "--camera-axes") {
      const std::string axes = value;
      if (axes == "auto")
        a.urdf_options.camera_axes = vpc::CameraAxes::Auto;
      else if (axes == "optical")
        a.urdf_options.camera_axes = vpc::CameraAxes::Optical;
      else if (axes == "x-forward")
        a.urdf_options.camera_axes = vpc::CameraAxes::XForward;
      else
        usage("--camera-axes: expected auto, optical or x-forward, got " + axes);
    } else if (flag == "--separation") {
      a.separation = number(flag, value);
      if (a.separation <= 0) usage("--separation: expected a distance > 0 m");
    } else if (flag == "--pairs") {
      a.pairs = static_cast<int>(number(flag, value));
      if (a.pairs < 1) usage("--pairs: expected at least 1");
    } else if (flag == "--seed") {
      a.seed = static_cast<unsigned>(number(flag, value));
    } else if (flag == "--deadline") {
      a.deadline = number(flag, value);
      if (a.deadline <= 0) usage("--deadline: expected a time > 0 s");
    } else if (flag == "--collision-model") {
      const std::string model = value;
      if (model == "capsules") {
        a.collision_model = vpc::CollisionModel::Capsules;
      } else if (model == "mixed") {
        a.collision_model = vpc::CollisionModel::Mixed;
      } else if (model == "paper-segments") {
        a.collision_model = vpc::CollisionModel::PaperSegments;
      } else {
        usage("--collision-model: expected capsules, mixed or paper-segments, got " + model);
      }
    } else if (flag == "--depth") {
      const std::string depth = value;
      if (depth != "desired" && depth != "real") {
        usage("--depth: expected desired or real, got " + depth);
      }
      a.depth = depth == "real" ? vpc::DepthPolicy::Real : vpc::DepthPolicy::Desired;
    } else if (flag == "--control-horizon") {
      const double nc = number(flag, value);
      const int horizon = vpc::VpcOptions{}.horizon;
      if (!(nc >= 0 && nc <= horizon) || nc != std::floor(nc)) {
        usage("--control-horizon: expected an integer in [0, " + std::to_string(horizon) +
              "], got " + value);
      }
      a.control_horizon = static_cast<int>(nc);
    } else if (flag == "--verbose") {
      a.verbose = std::string(value) == "1";
    } else if (flag == "--min-converged") {
      a.min_converged = static_cast<int>(number(flag, value));
    } else {
      usage("unknown option " + flag);
    }
  }
  if (!positional.empty() && positional.size() != 3) {
    usage("expected URDF BASE_LINK CAMERA_LINK, or none of them");
  }
  if (positional.size() == 3)
    a.urdf = positional[0], a.base = positional[1], a.camera = positional[2];
  if (a.min_converged < 0) a.min_converged = (7 * a.pairs + 7) / 8;  // 7 in 8, rounded up
  return a;
}

// The cell: the arms, the controller's distance rows (to draw feasible starts and goals), and
// the random draws.
class Cell {
 public:
  Cell(const Arguments& args,
       std::vector<vpc::ArmModel<double>> arms,
       const vpc::VpcOptions& options)
      : args_(args), arms_(std::move(arms)), rng_(args.seed) {
    for (int a = 0; a < 2; ++a) {
      vpc::ArmData<double> d(arms_[a]);
      vpc::forward_kinematics(arms_[a], vpc::VecX::Zero(arms_[a].dof()), d);
      tasks_.push_back({arms_[a], vpc::VecX::Zero(8), vpc::VecX::Ones(4)});
    }
    // A controller of the cell, for its distance rows only: the rows every pair's controller has.
    rows_ = std::make_unique<vpc::VpcController>(tasks_, std::vector<vpc::Obstacle>{}, options);
    // The reach of the camera from its base, over random configurations.
    for (int k = 0; k < 2000; ++k) {
      const vpc::Vec3 p = camera(0, random_q(0)).translation();
      reach_ = std::max(reach_, std::hypot(p.x(), p.y()));
    }
  }

  const std::vector<vpc::ArmModel<double>>& arms() const { return arms_; }
  const vpc::DistanceSet& rows() const { return rows_->problem().distance_set(); }
  double reach() const { return reach_; }

  vpc::Pose camera(int arm, const vpc::VecX& q) const {
    vpc::ArmData<double> d(arms_[arm]);
    vpc::forward_kinematics(arms_[arm], q, d);
    return d.base_T_tip;
  }

  // The slack d - d_min of each of the controller's rows at (qa, qb).
  vpc::VecX slacks(const vpc::VecX& qa, const vpc::VecX& qb) const {
    vpc::ArmData<double> da(arms_[0]), db(arms_[1]);
    vpc::forward_kinematics(arms_[0], qa, da);
    vpc::forward_kinematics(arms_[1], qb, db);
    const vpc::DistanceSet& set = rows();
    vpc::VecX d(set.size()), d_min(set.size());
    vpc::MatX J(set.size(), set.total_dof());
    set.compute({&da, &db}, 0.0, d, &d_min, J);
    return d - d_min;
  }

  // The least slack of the controller's rows at (qa, qb); arms_only: arm-arm rows.
  double slack(const vpc::VecX& qa, const vpc::VecX& qb, bool arms_only = false) const {
    const vpc::VecX s = slacks(qa, qb);
    double least = 1e9;
    for (vpc::Index i = 0; i < s.size(); ++i) {
      if (!arms_only || rows().pair(i).kind == vpc::DistancePairKind::ArmArm) {
        least = std::min(least, s(i));
      }
    }
    return least;
  }

  // The controller's row with the least slack at (qa, qb), as "label slack".
  std::string tightest(const vpc::VecX& qa, const vpc::VecX& qb) const {
    const vpc::VecX s = slacks(qa, qb);
    if (s.size() == 0) return "no rows";
    vpc::Index worst = 0;
    s.minCoeff(&worst);
    char text[32];
    std::snprintf(text, sizeof text, " %+.4f m", s(worst));
    return rows().label(worst) + text;
  }

  vpc::VecX random_q(int arm) {
    const vpc::ArmModel<double>& m = arms_[arm];
    vpc::VecX q(m.dof());
    for (vpc::Index i = 0; i < m.dof(); ++i) {
      const double lo = m.is_continuous(i) ? -M_PI : std::max(m.lower_limits()(i), -M_PI);
      const double hi = m.is_continuous(i) ? M_PI : std::min(m.upper_limits()(i), M_PI);
      q(i) = std::uniform_real_distribution<double>(lo, hi)(rng_);
    }
    return q;
  }

  // The camera's reach forward from its own base (towards the other arm), sideways, height.
  vpc::Vec3 zone_coordinates(int arm, const vpc::Vec3& p) const {
    return arm == 0 ? p : vpc::Vec3(args_.separation - p.x(), -p.y(), p.z());
  }

  // Whether the camera at q looks down (within 60 degrees) from a point of the zone: forward in
  // [lo, hi] times the separation, sideways within 0.3 of it, height in [0.15, 0.6] times the
  // reach; and every joint origin is 5 cm above the table the bases stand on.
  bool in_zone(int arm, const vpc::VecX& q, double lo, double hi) const {
    vpc::ArmData<double> d(arms_[arm]);
    vpc::forward_kinematics(arms_[arm], q, d);
    const vpc::Vec3 z = zone_coordinates(arm, d.base_T_tip.translation());
    return z.x() >= lo * args_.separation && z.x() <= hi * args_.separation &&
           std::abs(z.y()) <= 0.3 * args_.separation && z.z() >= 0.15 * reach_ &&
           z.z() <= 0.6 * reach_ && d.base_T_tip.linear().col(2).z() <= -0.5 &&
           d.origins.row(2).minCoeff() >= 0.05;
  }

  // The smallest singular value of the camera Jacobian at q: how far from a singularity.
  double conditioning(int arm, const vpc::VecX& q) const {
    vpc::ArmData<double> d(arms_[arm]);
    vpc::forward_kinematics(arms_[arm], q, d);
    vpc::Matrix6X<double> J;
    vpc::camera_jacobian(arms_[arm], d, J);
    return Eigen::JacobiSVD<vpc::MatX>(J).singularValues().minCoeff();
  }

  // The start: one configuration for both arms (mirrored by the cell), the camera looking down
  // on its own side, every row with 2 mm of slack; the best conditioned of 100 candidates.
  vpc::VecX draw_start() {
    vpc::VecX best;
    double best_conditioning = 0.0;
    for (int k = 0, found = 0; k < 400000 && found < 100; ++k) {
      const vpc::VecX q = random_q(0);
      if (!in_zone(0, q, 0.15, 0.45) || slack(q, q) < 0.002) continue;
      ++found;
      const double c = conditioning(0, q);
      if (c > best_conditioning) best_conditioning = c, best = q;
    }
    return best;
  }

  // A goal of `arm` within 1.2 rad per joint of the start (on the start's branch of the inverse
  // kinematics), in [lo, hi] of the zone, at least half as well conditioned as the start, every
  // row with 2 mm of slack with the other arm at the start.
  vpc::VecX draw_goal(int arm, const vpc::VecX& start, double lo, double hi) {
    const vpc::ArmModel<double>& m = arms_[arm];
    const double start_conditioning = conditioning(arm, start);
    for (int k = 0; k < 200000; ++k) {
      vpc::VecX q = start;
      for (vpc::Index i = 0; i < m.dof(); ++i) {
        q(i) += std::uniform_real_distribution<double>(-1.2, 1.2)(rng_);
        if (!m.is_continuous(i)) {
          q(i) = std::clamp(q(i), m.lower_limits()(i), m.upper_limits()(i));
        }
      }
      if (!in_zone(arm, q, lo, hi)) continue;
      if (slack(arm == 0 ? q : start, arm == 0 ? start : q) < 0.002) continue;
      if (conditioning(arm, q) < 0.5 * start_conditioning) continue;
      return q;
    }
    return vpc::VecX();
  }

 private:
  const Arguments& args_;
  std::vector<vpc::ArmModel<double>> arms_;
  std::vector<vpc::ArmTask> tasks_;
  std::unique_ptr<vpc::VpcController> rows_;
  std::mt19937 rng_;
  double reach_ = 0.0;
};

// Whether every point of `target` is in front of the camera at q and inside the image bounds.
bool visible(const vpc::Pose& world_T_camera, const std::vector<vpc::Vec3>& points) {
  for (const vpc::Vec3& p : points) {
    const vpc::Vec3 c = world_T_camera.inverse() * p;
    if (c.z() < 0.05 || std::abs(c.x() / c.z()) > 3.5 || std::abs(c.y() / c.z()) > 3.5)
      return false;
  }
  return true;
}

struct PairResult {
  bool crossing = false, converged = false, stopped = false;
  double time = 0.0, min_arms = 1e9, min_self = 1e9, min_slack = 1e9;
  std::string worst_pair, tightest_row;
  int steps = 0, deadline_hits = 0, fallbacks = 0;
  double median_ms = 0.0, median_cpu_ms = 0.0;
};

double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = parse(argc, argv);
  // Your robot: its chain from the base to the camera, with the collision shapes of every link.
  const auto arm =
      vpc::ArmModel<double>::from_urdf_file(args.urdf, args.base, args.camera, args.urdf_options);
  // The cell: arm 1 at the origin, arm 2 `separation` along x, turned to face it.
  const vpc::Pose world_T_a = vpc::Pose::Identity();
  const vpc::Pose world_T_b = vpc::Pose(Eigen::Translation3d(args.separation, 0, 0)) *
                              Eigen::AngleAxisd(M_PI, vpc::Vec3::UnitZ());
  Cell cell(args, {arm.placed(world_T_a), arm.placed(world_T_b)}, vpc::VpcOptions{});
  vpc::VpcOptions options;  // the defaults: fitted capsules, d_min 0.1 m, self-collision
  options.collision_model = args.collision_model;
  options.depth = args.depth;
  options.control_horizon = args.control_horizon;
  vpc::ControllerOptions controller_options;
  if (args.deadline > 0) controller_options.max_time_s = args.deadline;

  // The ground truth: the URDF's shapes, the controller's pairs and clearances.
  vpc::ShapeTruthOptions truth_options;
  truth_options.d_min = options.d_min;
  truth_options.self_d_min = options.self_d_min;
  truth_options.rules = options.clearances;
  truth_options.self_disabled = cell.rows().options().self_disabled;
  const vpc::ShapeTruth truth({&cell.arms()[0], &cell.arms()[1]}, {}, truth_options);
  std::printf(
      "%s, %s to %s: %ld joints, %ld capsules; %ld distance rows per state, %ld pairs "
      "in the ground truth; camera reach %.2f m\n",
      args.urdf.c_str(), args.base.c_str(), args.camera.c_str(), static_cast<long>(arm.dof()),
      static_cast<long>(cell.rows().links(0).size()), static_cast<long>(cell.rows().size()),
      static_cast<long>(truth.pairs()), cell.reach());

  const vpc::VecX home = cell.draw_start();
  if (home.size() == 0) {
    std::printf(
        "no start: no configuration with the camera looking down over the zone keeps "
        "every distance row (d_min %.3f m, self_d_min %.3f m)\n",
        options.d_min, options.self_d_min);
    return 2;
  }
  std::printf("start q =");
  for (vpc::Index i = 0; i < home.size(); ++i) std::printf(" %.4f", home(i));
  std::printf(" rad, least slack of the rows %.4f m\n", cell.slack(home, home));

  std::printf(
      "pair  goals     converged  time_s  steps  arms_m   self_m   slack_m  med_ms  cpu_ms  "
      "late  fallb  least slack at\n");
  std::vector<PairResult> results;
  std::vector<double> all_ms, all_cpu_ms;
  for (int pair = 0; pair < args.pairs; ++pair) {
    PairResult res;
    res.crossing = pair % 2 == 1;
    const double lo = res.crossing ? 0.56 : 0.25, hi = res.crossing ? 0.81 : 0.475;
    vpc::VecX goal[2];
    std::vector<vpc::SquareTarget> targets;
    // A goal of arm a whose target the camera sees from the start.
    const auto visible_goal = [&](int a) {
      for (int k = 0; k < 100; ++k) {
        const vpc::VecX q = cell.draw_goal(a, home, lo, hi);
        if (q.size() == 0) break;
        if (visible(cell.camera(a, home),
                    vpc::square_target(cell.camera(a, q), 0.25, 0.05).base_points)) {
          return q;
        }
      }
      return vpc::VecX();
    };
    bool found = false;
    for (int attempt = 0; attempt < 100 && !found; ++attempt) {
      goal[0] = visible_goal(0);
      for (int k = 0; k < 50 && goal[0].size() > 0 && !found; ++k) {
        goal[1] = visible_goal(1);
        // Both goals together keep 2 mm on every row and 3 cm between the arms.
        found = goal[1].size() > 0 && cell.slack(goal[0], goal[1]) >= 0.002 &&
                cell.slack(goal[0], goal[1], true) >= 0.03;
      }
    }
    if (!found) {
      std::printf("pair %d: no goal pair found\n", pair);
      return 2;
    }
    for (int a = 0; a < 2; ++a) {
      targets.push_back(vpc::square_target(cell.camera(a, goal[a]), 0.25, 0.05));
      if (args.verbose) {
        std::printf("pair %d goal %d:", pair, a + 1);
        for (vpc::Index i = 0; i < goal[a].size(); ++i) std::printf(" %.6f", goal[a](i));
        std::printf("\n");
      }
    }
    // The README's loop, with the default options.
    std::vector<vpc::ArmTask> tasks;
    std::vector<vpc::SimulatedTarget> simulated;
    for (int a = 0; a < 2; ++a) {
      // The link pairs left out of self-collision, computed once for the cell (an SRDF's list
      // would do as well): every controller of the same arm gets the same.
      tasks.push_back({cell.arms()[a], targets[a].s_star, targets[a].z_star,
                       cell.rows().options().self_disabled[static_cast<std::size_t>(a)]});
      simulated.push_back({targets[a].base_points, {}});
    }
    vpc::VpcController controller(tasks, {}, options, controller_options);
    if (args.deadline > 0) controller.set_clock(vpc::thread_cpu_seconds);
    vpc::Simulator robot(cell.arms(), simulated);  // your robot and your cameras
    robot.reset({home, home});
    std::vector<vpc::ArmMeasurement> m(2);
    vpc::StepResult r;
    std::vector<double> ms, cpu_ms;
    const double dt = controller.dt();
    for (int k = 0; k <= 600; ++k) {  // 30 s at most
      const double t = k * dt;
      // The ground truth at the state reached (the start, then every applied step).
      const vpc::ShapeClearances c = truth.measure({&robot.data(0), &robot.data(1)}, t);
      res.min_arms = std::min(res.min_arms, c.arms);
      res.min_self = std::min(res.min_self, c.min_self());
      if (c.slack < res.min_slack) res.min_slack = c.slack, res.worst_pair = c.slack_pair;
      double error = 0.0;
      for (int a = 0; a < 2; ++a) {
        const vpc::CameraMeasurement cm = robot.measure(a);
        m[a] = {robot.q(a), cm.s, cm.z};
        error = std::max(error, (cm.s - tasks[a].s_star).cwiseAbs().maxCoeff());
      }
      if (error <= 1e-4) {
        res.converged = true;
        res.time = t;
        break;
      }
      if (k == 600) break;
      const double cpu0 = thread_seconds();
      controller.step(m, t, r);
      cpu_ms.push_back(1e3 * (thread_seconds() - cpu0));
      ms.push_back(1e3 * r.solve_time_s);
      ++res.steps;
      if (r.status == vpc::StepStatus::TimeBudgetHit) ++res.deadline_hits;
      if (r.status == vpc::StepStatus::Infeasible || r.status == vpc::StepStatus::SolverFailure) {
        ++res.fallbacks;
      }
      if (r.status == vpc::StepStatus::InvalidInput ||
          r.status == vpc::StepStatus::StateInfeasible) {
        std::printf("pair %d stopped at t = %.2f s: %s\n", pair, t, r.message.c_str());
        res.stopped = true;
        break;
      }
      robot.step(r.command, dt);
      res.time = t + dt;
    }
    res.median_ms = median(ms);
    res.median_cpu_ms = median(cpu_ms);
    all_ms.insert(all_ms.end(), ms.begin(), ms.end());
    all_cpu_ms.insert(all_cpu_ms.end(), cpu_ms.begin(), cpu_ms.end());
    if (!res.converged) res.tightest_row = cell.tightest(robot.q(0), robot.q(1));
    results.push_back(res);
    std::printf("%4d  %-8s  %-9s  %6.2f  %5d  %7.4f  %7.4f  %+8.4f  %6.2f  %6.2f  %5d  %5d  %s\n",
                pair, res.crossing ? "crossing" : "apart", res.converged ? "yes" : "no", res.time,
                res.steps, res.min_arms, res.min_self, res.min_slack, res.median_ms,
                res.median_cpu_ms, res.deadline_hits, res.fallbacks, res.worst_pair.c_str());
    if (!res.converged) std::printf("      stalled; tightest row: %s\n", res.tightest_row.c_str());
    std::fflush(stdout);
  }
  int converged = 0, stopped = 0;
  double least = 1e9;
  for (const PairResult& p : results) {
    converged += p.converged ? 1 : 0;
    stopped += p.stopped ? 1 : 0;
    least = std::min(least, p.min_slack);
  }
  const bool safe = least >= -1e-6;
  std::printf(
      "%d of %d pairs converged; least true slack %+.2e m (%s); step median %.2f ms wall, "
      "%.2f ms CPU, over %zu steps\n",
      converged, args.pairs, least, safe ? "every clearance kept" : "CLEARANCE BROKEN",
      median(all_ms), median(all_cpu_ms), all_ms.size());
  if (!safe) return 1;
  if (stopped > 0) return 2;
  return converged >= args.min_converged ? 0 : 3;
}
