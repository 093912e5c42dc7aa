// vpc_run: runs one scenario file (docs/scenarios.md) in closed loop against the ground-truth
// simulator, prints its progress, and writes log.csv, scenario.json, summary.json and the figures
// into the output folder. Section 5.1 scenarios also write model_errors.csv.
//
// Usage: vpc_run SCENARIO.yaml [--out DIR] [--set key.path=value ...] [--quiet] [--no-plots]
// Exit codes: 0 converged with every constraint held in the ground truth; 1 every constraint held
// but the features did not converge (e.g. a goal the constraints make unreachable); 2 bad command
// line or scenario; 3 a constraint was violated in the ground truth; 4 the figures failed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <vpc/vpc.hpp>

#include "report_format.hpp"
#include "scenario.hpp"

namespace {

namespace fs = std::filesystem;
using vpc::app::json_num;
using vpc::app::num;
using vpc::app::percentile;

struct Args {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool quiet = false;
  bool plots = true;
};

constexpr const char* kUsage =
    "usage: vpc_run SCENARIO.yaml [--out DIR] [--set key.path=value ...] [--quiet] [--no-plots]";

bool parse_args(int argc, char** argv, Args* args, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" || a == "--set") {
      if (i + 1 >= argc) {
        *error = "vpc_run: " + a + " needs a value; " + kUsage;
        return false;
      }
      (a == "--out" ? args->out : (args->sets.emplace_back(), args->sets.back())) = argv[++i];
    } else if (a == "--quiet") {
      args->quiet = true;
    } else if (a == "--no-plots") {
      args->plots = false;
    } else if (a == "-h" || a == "--help") {
      *error = kUsage;
      return false;
    } else if (!a.empty() && a[0] == '-') {
      *error = "vpc_run: unknown option '" + a + "'; " + kUsage;
      return false;
    } else if (args->scenario.empty()) {
      args->scenario = a;
    } else {
      *error =
          "vpc_run: more than one scenario file ('" + args->scenario + "', '" + a + "'); " + kUsage;
      return false;
    }
  }
  if (args->scenario.empty()) {
    *error = std::string("vpc_run: no scenario file; ") + kUsage;
    return false;
  }
  return true;
}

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
    const vpc::VecX dq = rec.plan.head(n * o_.horizon);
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

int run(const Args& args) {
  const vpc::app::Scenario sc = vpc::app::load_scenario(args.scenario, args.sets);
  for (const std::string& w : sc.warnings) std::cerr << "vpc_run: warning: " << w << "\n";
  const fs::path out = args.out.empty() ? fs::path("results") / slug(sc.name) : fs::path(args.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "vpc_run: " << out.string()
              << ": cannot create the output folder: " << ec.message() << "\n";
    return 2;
  }
  {
    std::ofstream f(out / "scenario.json");
    f << vpc::app::to_json(sc) << "\n";
  }

  std::vector<vpc::ArmTask> tasks;
  std::vector<vpc::ArmModel<double>> models;
  std::vector<vpc::SimulatedTarget> targets;
  std::vector<vpc::VecX> q0;
  for (const vpc::app::ScenarioArm& arm : sc.arms) {
    tasks.push_back({*arm.model, arm.target.s_star, arm.target.z_star});
    models.push_back(*arm.model);
    targets.push_back({arm.target.points, {}});
    q0.push_back(arm.q_init);
  }
  const vpc::VpcOptions& o = sc.controller;
  vpc::VpcController controller(tasks, sc.obstacles, o, sc.solver);
  vpc::SimulatorOptions so;
  so.feature_noise_std = sc.simulation.feature_noise_std;
  so.seed = static_cast<unsigned>(sc.simulation.seed);  // 0 ... 2^32 - 1, checked by the reader
  vpc::Simulator sim(models, targets, so);
  sim.reset(q0);

  std::ofstream log(out / "log.csv");
  const vpc::Index narms = static_cast<vpc::Index>(sc.arms.size());
  vpc::Index nq = 0, ns = 0;
  for (const auto& a : sc.arms) {
    nq += a.model->dof();
    ns += a.target.s_star.size();
  }
  log << "t";
  for (vpc::Index i = 0; i < nq; ++i) log << ",q" << i;
  for (vpc::Index i = 0; i < nq; ++i) log << ",dq" << i;
  for (vpc::Index i = 0; i < ns; ++i) log << ",s" << i;
  log << ",cost,d_arms,d_obstacle,solve_ms,status,source,evaluations,feature_error";
  for (vpc::Index a = 0; a < narms; ++a) {
    for (vpc::Index k = 0; k <= models[static_cast<std::size_t>(a)].dof(); ++k) {
      for (const char* c : {"x", "y", "z"}) log << ",arm" << a << "_p" << k << "_" << c;
    }
  }
  log << "\n";
  std::vector<vpc::ArmData<double>> fk;
  for (const auto& m : models) fk.emplace_back(m);
  std::unique_ptr<ModelComparison> comparison;
  if (sc.model_comparison) {
    comparison = std::make_unique<ModelComparison>(models[0], sc.arms[0], o,
                                                   (out / "model_errors.csv").string());
  }

  if (!args.quiet) {
    std::printf("vpc_run: %s (%s), %zu arm(s), %zu obstacle(s), %s/%s, Np = %d, T_s = %g s\n",
                sc.name.c_str(), args.scenario.c_str(), sc.arms.size(), sc.obstacles.size(),
                vpc::to_string(o.model), vpc::to_string(o.depth), o.horizon, o.dt);
  }
  std::vector<double> solve_ms;
  long evaluations = 0;
  std::map<std::string, int> status_counts;
  double max_abs_dq = 0, min_d_arms = INFINITY, min_d_obstacle = INFINITY, min_margin = INFINITY;
  int violations = 0;
  std::string first_violation;
  const auto on_step = [&](const vpc::LoopRecord& r) {
    const bool last = r.plan.size() == 0;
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
        << (last ? "" : num(1e3 * r.solve_time_s)) << ","
        << (last ? "end" : vpc::to_string(r.status)) << ","
        << (last ? "" : vpc::to_string(r.source)) << "," << r.evaluations << ","
        << num(r.feature_error);
    for (vpc::Index a = 0; a < narms; ++a) {
      auto& d = fk[static_cast<std::size_t>(a)];
      vpc::forward_kinematics(models[static_cast<std::size_t>(a)], r.q[static_cast<std::size_t>(a)],
                              d);
      for (vpc::Index k = 0; k < d.origins.cols(); ++k) {
        log << "," << num(d.origins(0, k)) << "," << num(d.origins(1, k)) << ","
            << num(d.origins(2, k));
      }
      const vpc::Vec3 tip = d.base_T_tip.translation();
      log << "," << num(tip.x()) << "," << num(tip.y()) << "," << num(tip.z());
    }
    log << "\n";
    min_d_arms = std::min(min_d_arms, r.min_d_arms);
    min_d_obstacle = std::min(min_d_obstacle, r.min_d_obstacle);
    min_margin = std::min(min_margin, r.min_joint_margin);
    auto violate = [&](const std::string& what) {
      if (violations++ == 0) first_violation = what + " at t = " + num(r.t) + " s";
    };
    if (o.arm_distances && r.min_d_arms < o.d_min - 1e-6) violate("d_arms < d_min");
    if (o.obstacle_distances && r.min_d_obstacle < o.d_min - 1e-6) violate("d_obstacle < d_min");
    if (o.joint_limits && r.min_joint_margin < -1e-9) violate("joint limit");
    if (last) return;
    for (const auto& dq : r.dq) {
      const double m = dq.cwiseAbs().maxCoeff();
      max_abs_dq = std::max(max_abs_dq, m);
      if (m > o.velocity_bound_first + 1e-9) violate("|dq| > velocity_bound_first");
    }
    solve_ms.push_back(1e3 * r.solve_time_s);
    evaluations += r.evaluations;
    ++status_counts[vpc::to_string(r.status)];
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
  const vpc::ClosedLoopResult result =
      vpc::run_closed_loop(controller, sim, sc.simulation.loop, on_step);
  log.close();
  comparison.reset();  // closes model_errors.csv before the figures read it

  std::vector<double> camera_error;
  const vpc::LoopRecord& last = result.records.back();
  for (vpc::Index a = 0; a < narms; ++a) {
    const auto& sa = last.s[static_cast<std::size_t>(a)];
    camera_error.push_back((sa - tasks[static_cast<std::size_t>(a)].s_star).cwiseAbs().maxCoeff());
  }
  // Where each camera ended, against the literal goal pose of its q* (when the scenario gives
  // one): a small image residual can hide centimetres of pose (a small, distant target).
  std::vector<double> goal_offset_m, goal_angle_deg;
  for (vpc::Index a = 0; a < narms; ++a) {
    const auto& arm = sc.arms[static_cast<std::size_t>(a)];
    if (!arm.q_star) {
      goal_offset_m.push_back(NAN);
      goal_angle_deg.push_back(NAN);
      continue;
    }
    vpc::ArmData<double> goal(*arm.model), now(*arm.model);
    vpc::forward_kinematics(*arm.model, *arm.q_star, goal);
    vpc::forward_kinematics(*arm.model, last.q[static_cast<std::size_t>(a)], now);
    goal_offset_m.push_back((now.base_T_tip.translation() - goal.base_T_tip.translation()).norm());
    goal_angle_deg.push_back(
        Eigen::AngleAxisd(goal.base_T_tip.linear().transpose() * now.base_T_tip.linear()).angle() *
        180.0 / 3.14159265358979323846);
  }
  auto json_list = [](const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_num(v[i]);
    return s + "]";
  };
  {
    std::ofstream f(out / "summary.json");
    f << "{\n  \"scenario\": \"" << sc.name << "\",\n";
    f << "  \"converged\": " << (result.converged ? "true" : "false") << ",\n";
    f << "  \"time_to_converge_s\": " << json_num(result.time_to_converge) << ",\n";
    f << "  \"final_feature_error\": [";
    for (std::size_t a = 0; a < camera_error.size(); ++a) {
      f << (a ? ", " : "") << json_num(camera_error[a]);
    }
    f << "],\n  \"camera_goal_offset_m\": " << json_list(goal_offset_m) << ",\n";
    f << "  \"camera_goal_angle_deg\": " << json_list(goal_angle_deg) << ",\n";
    f << "  \"min_d_arms\": " << json_num(min_d_arms) << ",\n";
    f << "  \"min_d_obstacle\": " << json_num(min_d_obstacle) << ",\n";
    f << "  \"max_abs_dq\": " << json_num(max_abs_dq) << ",\n";
    f << "  \"min_joint_limit_margin\": " << json_num(min_margin) << ",\n";
    f << "  \"ground_truth_violations\": " << violations << ",\n";
    f << "  \"steps\": " << solve_ms.size() << ",\n";
    f << "  \"solve_ms\": {\"median\": " << json_num(percentile(solve_ms, 0.5))
      << ", \"p95\": " << json_num(percentile(solve_ms, 0.95))
      << ", \"max\": " << json_num(percentile(solve_ms, 1.0)) << "},\n";
    f << "  \"solver_counters\": {\"evaluations\": " << evaluations
      << ", \"unshifted_starts\": " << controller.unshifted_starts()
      << ", \"box_screened_solves\": " << controller.box_screened_solves()
      << ", \"screening_resolves\": " << controller.screening_resolves()
      << ", \"separated_solves\": " << controller.separated_solves()
      << ", \"separated_fallbacks\": " << controller.separated_fallbacks()
      << ", \"coupled_holds\": " << controller.coupled_holds() << "},\n";
    f << "  \"status_counts\": {";
    bool first = true;
    for (const auto& [k, v] : status_counts) {
      f << (first ? "" : ", ") << "\"" << k << "\": " << v;
      first = false;
    }
    f << "}\n}\n";
  }
  if (!args.quiet) {
    std::printf(
        "vpc_run: %s: converged %s (t = %s s), final feature error %s, smallest distances "
        "arms %s m, obstacle %s m, max |dq| %s rad/s, solve median %s ms, max %s ms -> %s\n",
        sc.name.c_str(), result.converged ? "yes" : "no", json_num(result.time_to_converge).c_str(),
        json_num(*std::max_element(camera_error.begin(), camera_error.end())).c_str(),
        json_num(min_d_arms).c_str(), json_num(min_d_obstacle).c_str(), num(max_abs_dq).c_str(),
        num(percentile(solve_ms, 0.5)).c_str(), num(percentile(solve_ms, 1.0)).c_str(),
        out.string().c_str());
  }
  int rc = 0;
  if (!result.converged) {
    std::cerr << "vpc_run: " << sc.name << ": did not converge within "
              << num(sc.simulation.loop.duration) << " s (final feature error "
              << num(result.final_feature_error) << ")\n";
    rc = 1;
  }
  if (violations > 0) {
    std::cerr << "vpc_run: " << sc.name << ": " << violations
              << " ground-truth constraint violation(s), first: " << first_violation << "\n";
    rc = 3;
  }
  if (args.plots) {
    const std::string cmd = "python3 \"" VPC_SCRIPTS_DIR "/plot_run.py\" \"" + out.string() + "\"" +
                            (args.quiet ? " > /dev/null" : "");
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "vpc_run: " << out.string() << ": the figures were not written (" << cmd
                << " failed)\n";
      rc = 4;
    }
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::string error;
  if (!parse_args(argc, argv, &args, &error)) {
    std::cerr << error << "\n";
    return 2;
  }
  try {
    return run(args);
  } catch (const vpc::app::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const vpc::Error& e) {
    std::cerr << args.scenario << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vpc_run: " << args.scenario << ": " << e.what() << "\n";
    return 1;
  }
}
