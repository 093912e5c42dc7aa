#include "campaign_run.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/simulation/fault_injection.hpp>
#include <vpc/simulation/simulator.hpp>

namespace vpc::campaign {

namespace {

/// CPU time of the calling thread, seconds (the wall time less the time it was not running).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The random streams of a scenario's fault injectors: stream kFaultStream + segment of
/// Random(seed, index, .), apart from the simulators' noise streams 1 + segment.
constexpr std::uint64_t kFaultStream = std::uint64_t{1} << 32;

/// Whether arm a (0-based) holds at this step.
bool arm_held(const StepResult& step, std::size_t a) {
  return a < step.held.size() && step.held[a];
}

/// Largest |s - s*| of a camera (noise-free), +inf if a point has no image.
double feature_error(const Pose& base_T_camera,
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

/// Where one arm is in its sequence of targets.
struct ArmState {
  std::size_t current = 0;  // the target it works on
  bool done = false;        // through its sequence
  double started = 0.0;     // when the current target was set
  double start_error = 0.0;
  long below = 0;  // consecutive steps within the tracking tolerance
  std::vector<double> errors;
  StatusCounts status;
  std::vector<bool> invalid;  // per step: the measurement was rejected
  std::vector<bool> zero;     // per step: no feasible command, zero applied
  std::vector<bool> held;     // per step: the arm held, its target lost
};

/// One run of run_scenario(): the controller and simulator of the current targets, each arm's
/// place in its sequence, and the result so far.
class Run {
 public:
  Run(const Robot& robot, const Scenario& sc, const RunOptions& ro)
      : wall0_(std::chrono::steady_clock::now()),
        sc_(sc),
        ro_(ro),
        arms_(robot.arms),
        gt_(arms_, sc.obstacles, ro.vpc),
        dt_(ro.vpc.dt),
        tol_(ro.tolerance + ro.noise_factor * sc.noise_std),
        track_tol_(ro.tracking_tolerance + ro.noise_factor * sc.noise_std),
        hold_steps_(std::max(1L, std::lround(ro.tracking_hold / dt_))),
        window_(std::max(1L, std::lround(ro.stall_window / dt_))),
        q_(sc.q_start) {
    r_.index = sc.index;
    r_.obstacles = static_cast<int>(sc.obstacles.size());
    r_.moving = sc.moving_count();
    r_.noise_std = sc.noise_std;
    r_.attempts = sc.attempts;
  }

  /// Runs until every arm is through its sequence.
  RunResult result(const std::function<void(const StepLog&)>& on_step) {
    build_controller();
    build_world();
    std::vector<ArmMeasurement> m(kArms);
    for (;;) {
      t_ = sim_->time();
      const app::TrueState truth = gt_.measure(*sim_);
      r_.truth.add(truth, gt_.check_state(truth));
      for (std::size_t a = 0; a < kArms; ++a) cm_[a] = sim_->measure(static_cast<Index>(a));
      std::array<bool, kArms> changed{};
      std::array<double, kArms> err{};
      for (std::size_t a = 0; a < kArms; ++a) {
        err[a] = error_of(a);
        changed[a] = track(a, err[a], truth);
      }
      if (std::all_of(st_.begin(), st_.end(), [](const ArmState& s) { return s.done; })) break;
      if (std::find(changed.begin(), changed.end(), true) != changed.end()) err = restart(changed);
      for (std::size_t a = 0; a < kArms; ++a) {
        const Index ai = static_cast<Index>(a);
        if (faults_) {
          m[a] = faults_->apply(ai, cm_[a], sim_->q(ai), t_);
        } else {
          m[a].q = sim_->q(ai);
          m[a].s = cm_[a].s;
          m[a].z = cm_[a].z;
        }
      }
      const double cpu0 = thread_cpu_s();
      const auto wall_start = std::chrono::steady_clock::now();
      const StepResult step = controller_->step(m, t_);
      step_wall_s_ =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      count(step, thread_cpu_s() - cpu0);
      const app::CommandCheck command = gt_.check_command(step.command, t_);
      r_.truth.add(command);
      if (on_step) on_step(step_log(err, truth, step, command));
      sim_->step(step.command, dt_);
    }
    if (faults_) r_.faults.injected += faults_->counts();
    r_.sim_time = sim_->time();
    r_.ok = true;
    r_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    return r_;
  }

 private:
  /// A controller for the current targets.
  void build_controller() {
    std::vector<ArmTask> tasks;
    for (std::size_t a = 0; a < kArms; ++a) {
      const TargetSpec& tg = target(a);
      tasks.push_back({arms_[a], tg.s_star, tg.z_star()});
    }
    controller_ = std::make_unique<VpcController>(tasks, sc_.obstacles, ro_.vpc, ro_.controller);
    // The deadline on the thread's CPU time: time the machine gives to other work (other
    // processes, the other --jobs) does not count, so a step is cut only where its own work
    // passes the deadline, and the step budget ends the others at the same point under any load.
    if (!ro_.wall_clock) controller_->set_clock(thread_cpu_seconds);
  }

  /// A simulator of the current targets from the current joints and time, and a fault injector;
  /// their seeds are those of the segment. The injector starts afresh, so a late frame is never
  /// older than the segment (the controller keeps the commands since, CommandHistory).
  void build_world() {
    std::vector<SimulatedTarget> targets;
    for (std::size_t a = 0; a < kArms; ++a) targets.push_back(target(a).simulated());
    SimulatorOptions so;
    so.feature_noise_std = sc_.noise_std;
    Random seeds(sc_.seed, static_cast<std::uint64_t>(sc_.index),
                 1 + static_cast<std::uint64_t>(segment_));
    so.seed = static_cast<unsigned>(seeds.bits() & 0xffffffffu);
    sim_ = std::make_unique<Simulator>(arms_, targets, so);
    sim_->reset(q_, t_);
    if (!ro_.faults.any()) return;
    std::vector<Index> points;
    for (std::size_t a = 0; a < kArms; ++a) points.push_back(target(a).s_star.size() / 2);
    Random fault_seeds(sc_.seed, static_cast<std::uint64_t>(sc_.index),
                       kFaultStream + static_cast<std::uint64_t>(segment_));
    faults_ = std::make_unique<FaultInjector>(ro_.faults, points, fault_seeds.bits());
  }

  /// The current target of arm a.
  const TargetSpec& target(std::size_t a) const { return sc_.targets[a][st_[a].current]; }

  /// The true feature error of arm a on its current target, now.
  double error_of(std::size_t a) const {
    const Index ai = static_cast<Index>(a);
    return feature_error(sim_->data(ai).base_T_tip, sim_->target_points(ai, t_), target(a).s_star);
  }

  /// Follows arm a on its target (true error err): when the target is reached or its time is up,
  /// records its outcome and sets the next one. Returns whether the arm has a new target.
  bool track(std::size_t a, double err, const app::TrueState& truth) {
    ArmState& s = st_[a];
    if (s.done) return false;
    const TargetSpec& tg = target(a);
    if (s.errors.empty()) s.start_error = err;
    s.errors.push_back(err);
    bool reached = false;
    if (tg.moving) {
      s.below = err <= track_tol_ ? s.below + 1 : 0;
      reached = s.below >= hold_steps_;
    } else {
      reached = err <= tol_;
    }
    const bool timeout = t_ - s.started >= ro_.duration - 1e-9;
    if (!reached && !timeout) return false;
    r_.targets.push_back(outcome(a, reached, err, truth));
    if (s.current + 1 >= sc_.targets[a].size()) {
      s.done = true;
      return false;
    }
    ++s.current;
    s.started = t_;
    s.errors.clear();
    s.invalid.clear();
    s.zero.clear();
    s.held.clear();
    s.status.clear();
    s.below = 0;
    return true;
  }

  /// The outcome of arm a's current target, reached or abandoned now with true error err.
  TargetOutcome outcome(std::size_t a,
                        bool reached,
                        double err,
                        const app::TrueState& truth) const {
    const ArmState& s = st_[a];
    const TargetSpec& tg = target(a);
    TargetOutcome out;
    out.arm = static_cast<int>(a);
    out.index = static_cast<int>(s.current);
    out.moving = tg.moving;
    out.reached = reached;
    out.start_error = s.start_error;
    out.final_error = err;
    const std::size_t n = s.errors.size();
    // A swaying target: the last tracking_hold (the window it was held in, once reached).
    const std::size_t w = static_cast<std::size_t>(tg.moving ? hold_steps_ : window_);
    const std::size_t from = n > w ? n - w : 0;
    for (std::size_t i = from; i < n; ++i) out.rms_error += s.errors[i] * s.errors[i];
    out.rms_error = n > from ? std::sqrt(out.rms_error / static_cast<double>(n - from)) : err;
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
          t_ - s.started - (tg.moving ? static_cast<double>(hold_steps_ - 1) * dt_ : 0.0);
    } else {
      out.cause = failure_cause(a, err, truth);
    }
    return out;
  }

  /// Why arm a's target was not reached, from the last window of the target's time.
  std::string failure_cause(std::size_t a, double err, const app::TrueState& truth) const {
    const ArmState& s = st_[a];
    const std::size_t window = static_cast<std::size_t>(window_);
    const std::size_t n = s.errors.size();
    const double before = n > window ? s.errors[n - 1 - window] : s.start_error;
    long invalid = 0, zero = 0, held = 0;
    for (std::size_t i = s.invalid.size() > window ? s.invalid.size() - window : 0;
         i < s.invalid.size(); ++i) {
      invalid += s.invalid[i] ? 1 : 0;
      zero += s.zero[i] ? 1 : 0;
      held += s.held[i] ? 1 : 0;
    }
    double image = 0.0;
    if (cm_[a].s.allFinite()) image = cm_[a].s.cwiseAbs().maxCoeff();
    const VpcOptions& o = ro_.vpc;
    const double img_lim =
        std::min({o.image_max.x(), o.image_max.y(), -o.image_min.x(), -o.image_min.y()});
    const double active = o.d_min + ro_.active_margin;
    if (!std::isfinite(err) || 2 * invalid > window_) return "target out of view";
    if (held > 0) return "target lost: the arm was held (TargetLost) in the last second";
    if (2 * zero > window_) return "no feasible command (zero input applied)";
    if (!target(a).moving && err < ro_.stall_progress * before) {
      return "still converging at the time limit";
    }
    if (truth.d.arms < active) return "stalled at d_min between the arms";
    if (truth.d.obstacle[a] < active) return "stalled at d_min from an obstacle";
    if (truth.joint_margin[a] < ro_.active_margin) return "stalled at a joint limit";
    if (image > img_lim - 0.1) return "stalled at the image bound";
    if (target(a).moving) return "swaying target: tracking error above the tolerance";
    return "stalled away from the constraints (local minimum)";
  }

  /// After the arms with `changed` set moved on to a new target: the new targets given to the
  /// controller between two steps (VpcController::set_target; the other arms keep their warm
  /// start), a new simulator and fault injector, what the cameras see now, and the true feature
  /// errors on the current targets. A target with another number of points gets a new controller.
  std::array<double, kArms> restart(const std::array<bool, kArms>& changed) {
    for (std::size_t a = 0; a < kArms; ++a) q_[a] = sim_->q(static_cast<Index>(a));
    if (faults_) r_.faults.injected += faults_->counts();
    ++segment_;
    bool same_points = true;
    for (std::size_t a = 0; a < kArms; ++a) {
      same_points = same_points && target(a).s_star.size() ==
                                       controller_->task(static_cast<Index>(a)).s_star.size();
    }
    for (std::size_t a = 0; a < kArms && same_points; ++a) {
      if (changed[a]) {
        controller_->set_target(static_cast<Index>(a), target(a).s_star, target(a).z_star());
      }
    }
    if (!same_points) build_controller();
    build_world();
    std::array<double, kArms> err{};
    for (std::size_t a = 0; a < kArms; ++a) {
      cm_[a] = sim_->measure(static_cast<Index>(a));
      err[a] = error_of(a);
      if (!st_[a].done && st_[a].errors.empty()) {
        st_[a].start_error = err[a];
        st_[a].errors.push_back(err[a]);
      }
    }
    return err;
  }

  /// Counts a controller step (its wall time step_wall_s_, its thread CPU time cpu_s), in the
  /// run and for each arm still working.
  void count(const StepResult& step, double cpu_s) {
    ++r_.steps;
    ++r_.status_counts[step.status];
    ++r_.source_counts[step.source];
    if (step.source == CommandSource::Zero) ++r_.zero_reasons[message_kind(step.message)];
    r_.step_times.add(step_wall_s_);
    const double late = ro_.controller.max_time_s + ro_.overrun_margin;
    if (step_wall_s_ > late) {
      ++r_.deadline_overruns;
      if (cpu_s > late) ++r_.deadline_overruns_cpu;
    }
    r_.faults.add(step);
    for (std::size_t a = 0; a < kArms; ++a) {
      ArmState& s = st_[a];
      if (s.done) continue;
      ++s.status[step.status];
      s.invalid.push_back(step.status == StepStatus::InvalidInput);
      s.zero.push_back(step.source == CommandSource::Zero);
      s.held.push_back(arm_held(step, a));
    }
  }

  /// The log line of a step.
  StepLog step_log(const std::array<double, kArms>& err,
                   const app::TrueState& truth,
                   const StepResult& step,
                   const app::CommandCheck& command) const {
    StepLog l;
    l.t = t_;
    for (std::size_t a = 0; a < kArms; ++a) {
      l.target[a] = static_cast<int>(st_[a].current);
      l.q[a] = sim_->q(static_cast<Index>(a));  // the truth (m holds the measured joints)
    }
    l.error = err;
    l.d = truth.d;
    l.joint_margin = truth.min_joint_margin();
    l.status = step.status;
    l.source = step.source;
    l.step_ms = 1e3 * step_wall_s_;
    l.max_abs_dq = command.max_abs_dq;
    l.evaluations = step.evaluations;
    l.predicted_points = step.predicted_points;
    l.outliers = step.outliers;
    l.held_arms = step.held_arms;
    l.message = step.message;
    std::replace(l.message.begin(), l.message.end(), '"', '\'');
    return l;
  }

  const std::chrono::steady_clock::time_point wall0_;
  double step_wall_s_ = 0.0;  // the last controller step's wall time, s
  const Scenario& sc_;
  const RunOptions& ro_;
  const std::vector<ArmModel<double>> arms_;  // this run's own copies
  const app::GroundTruth gt_;
  const double dt_, tol_, track_tol_;
  const long hold_steps_, window_;
  std::array<ArmState, kArms> st_;
  std::vector<VecX> q_;  // the joints the simulator is (re)built at
  double t_ = 0.0;       // the time now, and the time it is (re)built at
  int segment_ = 0;      // simulators built before the current one
  std::unique_ptr<VpcController> controller_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<FaultInjector> faults_;    // the segment's, with faults on
  std::array<CameraMeasurement, kArms> cm_;  // what the cameras see now
  RunResult r_;
};

}  // namespace

int RunResult::reached() const {
  int n = 0;
  for (const auto& t : targets) n += t.reached ? 1 : 0;
  return n;
}

std::string message_kind(const std::string& message) {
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

RunResult run_scenario(const Robot& robot,
                       const Scenario& sc,
                       const RunOptions& ro,
                       const std::function<void(const StepLog&)>& on_step) {
  return Run(robot, sc, ro).result(on_step);
}

RunResult run_one(const Robot& robot, const CampaignConfig& c, int i) {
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

std::vector<RunResult> run_campaign(const Robot& robot,
                                    const CampaignConfig& c,
                                    const std::function<void(const RunResult&, int)>& progress) {
  std::vector<RunResult> results(static_cast<std::size_t>(std::max(c.n, 0)));
  std::atomic<int> next{0};
  std::mutex mutex;
  int finished = 0;
  const auto worker = [&]() {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= c.n) return;
      RunResult r = run_one(robot, c, c.first + k);
      const std::lock_guard<std::mutex> lock(mutex);
      results[static_cast<std::size_t>(k)] = std::move(r);
      ++finished;
      if (progress) progress(results[static_cast<std::size_t>(k)], finished);
    }
  };
  const int jobs = std::max(1, std::min(c.jobs, c.n));
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (std::thread& th : threads) th.join();
  return results;
}

}  // namespace vpc::campaign
