// run_scenario() (scenario_run.hpp): one scenario in closed loop against the ground-truth
// simulator, its log, its summary and its figures.
#include "scenario_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <vpc/simulation.hpp>
#include <vpc/vpc.hpp>

#include "ground_truth.hpp"
#include "json_writer.hpp"
#include "report_format.hpp"
#include "scenario.hpp"

namespace vpc::app {
namespace {

namespace fs = std::filesystem;

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '-';
  return s;
}

// Section 5.1: the optimal sequence of this period fed to all six model/depth combinations,
// each prediction at the end of the horizon compared with the ground truth (Fig. 2): the
// quadratic error of the first feature point of arm 1.
class ModelComparison {
 public:
  ModelComparison(const vpc::ArmModel<double>& model,
                  const vpc::app::ScenarioArm& arm,
                  const vpc::VpcOptions& o,
                  const std::string& path)
      : model_(model),
        target_(arm.target),
        predictor_(model, static_cast<vpc::Index>(arm.target.points.size()), o.horizon),
        data_(model),
        o_(o),
        file_(path) {
    file_ << "t,global_z,global_zstar,euler_z,euler_zstar,rk4_z,rk4_zstar\n";
  }
  bool ok() const { return static_cast<bool>(file_); }

  void record(const vpc::LoopRecord& rec) {
    if (rec.plan.size() == 0) return;
    const vpc::Index n = model_.dof();
    // The applied inputs of arm 1's free ones (move blocking: the last free one is held).
    const vpc::MoveBlocking blocking(o_.horizon, vpc::detail::free_inputs(o_));
    vpc::VecX dq(n * o_.horizon);
    blocking.expand(rec.plan.head(n * blocking.control_horizon()), n, dq);
    vpc::VecX q = rec.q[0];
    for (int j = 0; j < o_.horizon; ++j) q += o_.dt * dq.segment(j * n, n);
    vpc::forward_kinematics(model_, q, data_);
    const vpc::Vec3 cam_p = data_.base_T_tip.inverse() * target_.points[0];
    vpc::Vec2 truth;
    if (vpc::project(cam_p, &truth) != vpc::ProjectionStatus::Ok) return;
    file_ << num(rec.t);
    for (auto model : {vpc::PredictionModel::Global, vpc::PredictionModel::LocalEuler,
                       vpc::PredictionModel::LocalRK4}) {
      for (auto depth : {vpc::DepthPolicy::Real, vpc::DepthPolicy::Desired}) {
        const auto st = predictor_.predict(model, depth, rec.s[0], rec.z[0], target_.z_star,
                                           rec.q[0], dq, o_.dt, false);
        const vpc::Index m = 2 * static_cast<vpc::Index>(target_.points.size());
        const vpc::Vec2 s = predictor_.features().segment<2>((o_.horizon - 1) * m);
        file_ << "," << (st == vpc::PredictionStatus::Ok ? num((s - truth).squaredNorm()) : "");
      }
    }
    file_ << "\n";
  }

 private:
  const vpc::ArmModel<double>& model_;
  const vpc::app::ScenarioTarget& target_;
  vpc::FeaturePredictor<double> predictor_;
  vpc::ArmData<double> data_;
  vpc::VpcOptions o_;
  std::ofstream file_;
};

/// The header of log.csv: time, joints, commands, features, the step's figures, and the origins
/// of every arm's joints and its camera.
std::string log_header(const std::vector<vpc::ArmModel<double>>& models, vpc::Index ns) {
  vpc::Index nq = 0;
  for (const auto& m : models) nq += m.dof();
  std::ostringstream h;
  h << "t";
  for (vpc::Index i = 0; i < nq; ++i) h << ",q" << i;
  for (vpc::Index i = 0; i < nq; ++i) h << ",dq" << i;
  for (vpc::Index i = 0; i < ns; ++i) h << ",s" << i;
  h << ",cost,d_arms,d_obstacle,solve_ms,status,source,evaluations,feature_error";
  for (std::size_t a = 0; a < models.size(); ++a) h << ",target" << a;
  for (std::size_t a = 0; a < models.size(); ++a) {
    for (vpc::Index k = 0; k <= models[a].dof(); ++k) {
      for (const char* c : {"x", "y", "z"}) h << ",arm" << a << "_p" << k << "_" << c;
    }
  }
  h << "\n";
  return h.str();
}

/// One line of log.csv.
std::string log_line(const vpc::LoopRecord& r, const std::vector<vpc::ArmModel<double>>& models) {
  const bool last = r.plan.size() == 0;
  std::ostringstream log;
  log << num(r.t);
  for (const auto& q : r.q) {
    for (vpc::Index i = 0; i < q.size(); ++i) log << "," << num(q(i));
  }
  for (const auto& dq : r.dq) {
    for (vpc::Index i = 0; i < dq.size(); ++i) log << "," << num(dq(i));
  }
  for (const auto& s : r.s) {
    for (vpc::Index i = 0; i < s.size(); ++i) log << "," << num(s(i));
  }
  log << "," << num(r.cost) << "," << num(r.min_d_arms) << "," << num(r.min_d_obstacle) << ","
      << (last ? "" : num(1e3 * r.solve_time_s)) << "," << (last ? "end" : vpc::to_string(r.status))
      << "," << (last ? "" : vpc::to_string(r.source)) << "," << r.evaluations << ","
      << num(r.feature_error);
  for (const int target : r.target) log << "," << target;
  for (std::size_t a = 0; a < models.size(); ++a) {
    vpc::ArmData<double> d(models[a]);
    vpc::forward_kinematics(models[a], r.q[a], d);
    for (vpc::Index k = 0; k < d.origins.cols(); ++k) {
      log << "," << num(d.origins(0, k)) << "," << num(d.origins(1, k)) << ","
          << num(d.origins(2, k));
    }
    const vpc::Vec3 tip = d.base_T_tip.translation();
    log << "," << num(tip.x()) << "," << num(tip.y()) << "," << num(tip.z());
  }
  log << "\n";
  return log.str();
}

/// What vpc_run adds up along a run, besides the records.
struct Totals {
  vpc::app::GroundTruthRecord truth;  ///< the ground truth's violations and extremes.
  std::vector<double> solve_ms;       ///< per controller step.
  long evaluations = 0;
  std::map<std::string, int> status_counts;
  long stuck_steps = 0;           ///< steps after which the loop was stuck (StepResult::stuck).
  double max_image_excess = 0.0;  ///< largest measured feature beyond the image bounds.
};

/// vpc_run's words for the first ground-truth violation.
std::string first_violation(const vpc::app::Violation& v) {
  using K = vpc::app::ViolationKind;
  const char* what = v.kind == K::ArmDistance        ? "d_arms < d_min"
                     : v.kind == K::ObstacleDistance ? "d_obstacle < d_min"
                     : v.kind == K::SelfDistance     ? "d_self < self_d_min"
                     : v.kind == K::JointLimit       ? "joint limit"
                                                     : "|dq| > velocity_bound_first";
  return std::string(what) + " at t = " + num(v.t) + " s";
}

/// Per arm, where the camera ended against the literal goal pose of its q* (NaN without one): a
/// small image residual can hide centimetres of pose (a small, distant target).
struct GoalOffsets {
  std::vector<double> offset_m, angle_deg;
};

GoalOffsets goal_offsets(const vpc::app::Scenario& sc, const vpc::LoopRecord& last) {
  GoalOffsets g;
  for (std::size_t a = 0; a < sc.arms.size(); ++a) {
    const auto& arm = sc.arms[a];
    if (!arm.q_star) {
      g.offset_m.push_back(NAN);
      g.angle_deg.push_back(NAN);
      continue;
    }
    vpc::ArmData<double> goal(*arm.model), now(*arm.model);
    vpc::forward_kinematics(*arm.model, *arm.q_star, goal);
    vpc::forward_kinematics(*arm.model, last.q[a], now);
    g.offset_m.push_back((now.base_T_tip.translation() - goal.base_T_tip.translation()).norm());
    g.angle_deg.push_back(
        Eigen::AngleAxisd(goal.base_T_tip.linear().transpose() * now.base_T_tip.linear()).angle() *
        180.0 / kPi);
  }
  return g;
}

/// summary.json.
std::string summary_json(const vpc::app::Scenario& sc,
                         const vpc::ClosedLoopResult& result,
                         const std::vector<double>& camera_error,
                         const Totals& totals,
                         const std::optional<vpc::StrategyCounters>& counters) {
  const GoalOffsets goal = goal_offsets(sc, result.records.back());
  vpc::app::JsonWriter w(vpc::app::JsonWriter::Numbers::TenDigits);
  w.begin_object();
  w.member("scenario", sc.name);
  w.member("controller", sc.kind == vpc::app::ControllerKind::Ibvs ? "ibvs" : "vpc");
  w.member("converged", result.converged);
  w.member("time_to_converge_s", result.time_to_converge);
  w.key("final_feature_error");
  w.numbers(camera_error);
  w.key("camera_goal_offset_m");
  w.numbers(goal.offset_m);
  w.key("camera_goal_angle_deg");
  w.numbers(goal.angle_deg);
  w.member("min_d_arms", totals.truth.min_d_arms);
  w.member("min_d_obstacle", totals.truth.min_d_obstacle);
  w.member("min_d_self", totals.truth.min_d_self);
  w.member("clearance_of", sc.controller.collision_model == vpc::CollisionModel::PaperSegments
                               ? "paper_segments"
                               : "urdf_shapes");
  // The true clearance between the URDF's own shapes (where the arms have any), and the
  // controller's own representation's (capsules or segments), per kind of pair.
  for (const auto& [key, d] : {std::pair<const char*, const vpc::app::TrueDistances*>{
                                   "true_clearance_m", &totals.truth.shapes},
                               {"controller_clearance_m", &totals.truth.model}}) {
    w.key(key);
    w.begin_object(JsonWriter::Layout::Inline);
    w.member("arms", d->arms);
    w.member("obstacle", d->min_obstacle());
    w.member("self", d->min_self());
    w.end_object();
  }
  w.member("max_abs_dq", totals.truth.max_abs_dq);
  w.member("min_joint_limit_margin", totals.truth.min_joint_margin);
  w.member("max_image_excess", totals.max_image_excess);
  w.member("ground_truth_violations", totals.truth.violations.total_per_arm());
  w.member("steps", totals.solve_ms.size());
  w.key("solve_ms");
  w.begin_object(JsonWriter::Layout::Inline);
  w.member("median", percentile(totals.solve_ms, 0.5));
  w.member("p95", percentile(totals.solve_ms, 0.95));
  w.member("max", percentile(totals.solve_ms, 1.0));
  w.end_object();
  // Steps that ended after the deadline solver.max_time_s, and after it plus 1 ms.
  const double deadline_ms = 1e3 * sc.solver.max_time_s;
  long overruns = 0, beyond_1ms = 0;
  for (const double ms : totals.solve_ms) {
    overruns += ms > deadline_ms ? 1 : 0;
    beyond_1ms += ms > deadline_ms + 1.0 ? 1 : 0;
  }
  w.member("deadline_ms", deadline_ms);
  w.member("deadline_overruns", overruns);
  w.member("deadline_overruns_beyond_1ms", beyond_1ms);
  w.key("solver_counters");
  w.begin_object(JsonWriter::Layout::Inline);
  w.member("evaluations", totals.evaluations);
  if (counters) {
    w.member("resolved_rate_starts", counters->resolved_rate_starts);
    w.member("unshifted_starts", counters->unshifted_starts);
    w.member("box_screened_solves", counters->box_screened_solves);
    w.member("screening_resolves", counters->screening_resolves);
    w.member("separated_solves", counters->separated_solves);
    w.member("separated_fallbacks", counters->separated_fallbacks);
    w.member("in_turn_solves", counters->in_turn_solves);
    w.member("coupled_holds", counters->coupled_holds);
    w.member("stalls", counters->stalls);
    w.member("escape_steps", counters->escape_steps);
  }
  w.end_object();
  // Steps after which the loop was stuck pressed against a constraint (StepResult::stuck).
  w.member("stuck_steps", totals.stuck_steps);
  w.key("status_counts");
  w.begin_object(JsonWriter::Layout::Inline);
  for (const auto& [k, v] : totals.status_counts) w.member(k, v);
  w.end_object();
  // Pick after pick: when each arm first held each of its targets, and the pace.
  long reached = 0, targets = 0;
  double last_reach = 0.0;
  w.key("reach_times_s");
  w.begin_array();
  for (const std::vector<double>& arm : result.reach_times) {
    w.numbers(arm);
    for (const double t : arm) {
      ++targets;
      if (std::isnan(t)) continue;
      ++reached;
      last_reach = std::max(last_reach, t);
    }
  }
  w.end_array();
  w.member("targets_reached", reached);
  w.member("targets", targets);
  w.member("targets_per_minute", last_reach > 0.0 ? 60.0 * static_cast<double>(reached) / last_reach
                                                  : std::numeric_limits<double>::quiet_NaN());
  w.end_object();
  return w.str();
}

/// Writes each arm's pairs left out of self-collision, as the problem uses them, to
/// `<out>/self_collision_<arm>.srdf`: a file to edit and give back with the arm's `srdf` key.
/// Nothing is written when the problem has no self-collision rows.
void write_self_collision_lists(const vpc::app::Scenario& sc,
                                const vpc::VpcProblem& problem,
                                const fs::path& out,
                                std::vector<std::string>& warnings) {
  const vpc::VpcOptions& o = sc.controller;
  if (!o.self_collision || o.collision_model == vpc::CollisionModel::PaperSegments) return;
  for (std::size_t a = 0; a < sc.arms.size(); ++a) {
    const fs::path file = out / ("self_collision_" + slug(sc.arms[a].name) + ".srdf");
    try {
      std::ofstream(file) << vpc::write_srdf(sc.arms[a].robot,
                                             problem.self_disabled(static_cast<vpc::Index>(a)));
    } catch (const vpc::Error& e) {  // a name XML cannot carry
      warnings.push_back(file.string() + " not written: " + e.what());
    }
  }
}

}  // namespace

RunOutcome run_scenario(const RunRequest& args) {
  RunOutcome outcome;
  const vpc::app::Scenario sc = vpc::app::load_scenario(args.scenario, args.sets);
  outcome.warnings = sc.warnings;
  const fs::path out = args.out.empty() ? fs::path("results") / slug(sc.name) : fs::path(args.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  outcome.out = out.string();
  if (ec) {
    outcome.failures.push_back(out.string() + ": cannot create the output folder: " + ec.message());
    outcome.code = 2;
    return outcome;
  }
  {
    std::ofstream f(out / "scenario.json");
    f << vpc::app::to_json(sc) << "\n";
  }

  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::ArmModel<double>> models;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::VecX> q0;
  vpc::Index ns = 0;
  std::vector<std::optional<std::vector<vpc::DisabledPair>>> self_disabled;
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    tasks.push_back({*arm.model, arm.target.s_star, arm.target.z_star, arm.self_disabled});
    self_disabled.push_back(arm.self_disabled);
    models.push_back(*arm.model);
    targets.push_back({arm.target.points, {}});
    q0.push_back(arm.q_init);
    ns += arm.target.s_star.size();
  }
  const vpc::VpcOptions& o = sc.controller;
  vpc::SimulatorOptions so;
  so.feature_noise_std = sc.simulation.feature_noise_std;
  so.seed = static_cast<unsigned>(sc.simulation.seed);  // 0 ... 2^32 - 1, checked by the reader
  vpc::Simulator sim(models, targets, so);
  sim.reset(q0);
  const vpc::app::GroundTruth ground_truth(models, sc.obstacles, o, self_disabled);

  std::ofstream log(out / "log.csv");
  log << log_header(models, ns);
  std::unique_ptr<ModelComparison> comparison;
  // The comparison predicts along VPC's plan: IBVS has none (its record holds one input).
  if (sc.model_comparison && sc.kind == vpc::app::ControllerKind::Vpc) {
    comparison = std::make_unique<ModelComparison>(models[0], sc.arms[0], o,
                                                   (out / "model_errors.csv").string());
  }

  if (!args.quiet) {
    std::printf("vpc_run: %s (%s), %zu arm(s), %zu obstacle(s), %s/%s, Np = %d, T_s = %g s\n",
                sc.name.c_str(), args.scenario.c_str(), sc.arms.size(), sc.obstacles.size(),
                vpc::to_string(o.model), vpc::to_string(o.depth), o.horizon, o.dt);
  }
  Totals totals;
  // Called before the command is applied: the simulator is in the state of the record.
  const auto on_step = [&](const vpc::LoopRecord& r) {
    const bool last = r.plan.size() == 0;
    log << log_line(r, models);
    const vpc::app::TrueState truth = ground_truth.measure(sim);
    totals.truth.add(truth, ground_truth.check_state(truth));
    for (const vpc::VecX& s : r.s) {
      for (vpc::Index i = 0; i < s.size(); ++i) {
        totals.max_image_excess = std::max(
            {totals.max_image_excess, s(i) - o.image_max(i % 2), o.image_min(i % 2) - s(i)});
      }
    }
    if (last) return;
    totals.truth.add(ground_truth.check_command(r.dq, r.t));
    totals.solve_ms.push_back(1e3 * r.solve_time_s);
    totals.evaluations += r.evaluations;
    ++totals.status_counts[vpc::to_string(r.status)];
    totals.stuck_steps += r.stuck ? 1 : 0;
    if (comparison) comparison->record(r);
    const int k = static_cast<int>(std::lround(r.t / o.dt));
    if (!args.quiet && k % static_cast<int>(std::lround(1.0 / o.dt)) == 0) {
      const double d = std::min(r.min_d_arms, r.min_d_obstacle);
      std::printf(
          "t = %6.2f s  cost %.3e  feature error %.3e  smallest distance %s m  solve %.1f ms"
          "  %s\n",
          r.t, r.cost, r.feature_error, std::isfinite(d) ? num(d).c_str() : "-",
          1e3 * r.solve_time_s, vpc::to_string(r.status));
      std::fflush(stdout);
    }
  };
  std::vector<std::vector<vpc::SequenceTarget>> sequences;
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    sequences.emplace_back();
    for (const vpc::app::ScenarioTarget& t : arm.next_targets) {
      sequences.back().push_back({{t.points, {}}, t.s_star, t.z_star});
    }
  }
  vpc::ClosedLoopResult result;
  std::optional<vpc::StrategyCounters> counters;
  if (sc.kind == vpc::app::ControllerKind::Ibvs) {
    vpc::IbvsController controller(tasks, o, sc.ibvs);
    // IBVS has no distance rows: the records' distances are those VPC would bound (its capsules
    // or segments, the pairs and clearances of the options).
    result = vpc::run_closed_loop(controller, sim, ground_truth.distance_set(), sc.simulation.loop,
                                  on_step, sequences);
  } else {
    vpc::VpcController controller(tasks, sc.obstacles, o, sc.solver);
    write_self_collision_lists(sc, controller.problem(), out, outcome.warnings);
    result = vpc::run_closed_loop(controller, sim, sc.simulation.loop, on_step, sequences);
    counters = controller.counters();
  }
  log.close();
  comparison.reset();  // closes model_errors.csv before the figures read it

  std::vector<double> camera_error;
  const vpc::LoopRecord& last = result.records.back();
  for (std::size_t a = 0; a < sc.arms.size(); ++a) {
    const int j = last.target.empty() ? 0 : last.target[a];  // the arm's target at the end
    const vpc::VecX& s_star =
        j == 0 ? tasks[a].s_star : sc.arms[a].next_targets[std::size_t(j - 1)].s_star;
    camera_error.push_back((last.s[a] - s_star).cwiseAbs().maxCoeff());
  }
  outcome.summary_json = summary_json(sc, result, camera_error, totals, counters);
  std::ofstream(out / "summary.json") << outcome.summary_json;
  const vpc::app::GroundTruthRecord& truth = totals.truth;
  if (!args.quiet) {
    std::printf(
        "vpc_run: %s: converged %s (t = %s s), final feature error %s, smallest distances "
        "arms %s m, obstacle %s m, max |dq| %s rad/s, solve median %s ms, max %s ms -> %s\n",
        sc.name.c_str(), result.converged ? "yes" : "no", json_num(result.time_to_converge).c_str(),
        json_num(*std::max_element(camera_error.begin(), camera_error.end())).c_str(),
        json_num(truth.min_d_arms).c_str(), json_num(truth.min_d_obstacle).c_str(),
        num(truth.max_abs_dq).c_str(), num(percentile(totals.solve_ms, 0.5)).c_str(),
        num(percentile(totals.solve_ms, 1.0)).c_str(), out.string().c_str());
  }
  int rc = 0;
  if (!result.converged) {
    outcome.failures.push_back(sc.name + ": did not converge within " +
                               num(sc.simulation.loop.duration) + " s (final feature error " +
                               num(result.final_feature_error) + ")");
    rc = 1;
  }
  const long violations = truth.violations.total_per_arm();
  if (violations > 0) {
    outcome.failures.push_back(sc.name + ": " + std::to_string(violations) +
                               " ground-truth constraint violation(s), first: " +
                               first_violation(*truth.violations.first));
    rc = 3;
  }
  if (args.plots) {
    const std::string cmd = "python3 \"" + args.scripts_dir + "/plot_run.py\" \"" + out.string() +
                            "\"" + (args.quiet ? " > /dev/null" : "");
    if (std::system(cmd.c_str()) != 0) {
      outcome.failures.push_back(out.string() + ": the figures were not written (" + cmd +
                                 " failed)");
      rc = 4;
    }
  }
  outcome.code = rc;
  return outcome;
}

}  // namespace vpc::app
