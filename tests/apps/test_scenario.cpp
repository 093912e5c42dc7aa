// Tests of the scenario reader (apps/scenario/scenario.hpp): the paper's scenario files, the
// expression evaluator, the controller-size bound, the JSON dump and the JSON writer every output
// of the apps shares (apps/common/json_writer.hpp). The errors of malformed files:
// test_scenario_errors.cpp.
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
#include <vpc/control/vpc_controller.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/problem/vpc_problem.hpp>
#include <vpc/simulation/closed_loop.hpp>

#include "json_writer.hpp"
#include "scenario.hpp"
#include "scenario_files.hpp"

namespace {

using namespace vpc_scenario_test;  // NOLINT: the shared helpers and fixture

// --- The paper's scenario files -----------------------------------------------------------------

// Every file loads and carries the values of the paper's section 5.
TEST(Scenario, PaperFilesHaveThePapersValues) {
  const double durations[5] = {10, 15, 15, 15, 30};
  for (std::size_t f = 0; f < paper_files().size(); ++f) {
    SCOPED_TRACE(paper_files()[f]);
    const Scenario sc = load_scenario(scenario_path(paper_files()[f]));
    EXPECT_EQ(sc.joint_convention, vpc::app::JointConvention::Pr2Paper);
    ASSERT_EQ(sc.arms.size(), 2u);
    EXPECT_EQ(sc.arms[0].name, "right");
    EXPECT_EQ(sc.arms[1].name, "left");
    EXPECT_EQ(sc.arms[0].base_link, "torso_lift_link");
    EXPECT_EQ(sc.arms[0].camera_link, "r_camera_optical_frame");
    EXPECT_EQ(sc.arms[1].camera_link, "l_camera_optical_frame");
    EXPECT_TRUE(std::filesystem::exists(sc.model_file));
    EXPECT_TRUE(std::filesystem::path(sc.model_file).is_absolute());
    EXPECT_EQ(sc.arms[0].model_file, sc.model_file);
    EXPECT_EQ(sc.arms[1].model_file, sc.model_file);
    EXPECT_TRUE(sc.arms[0].model->at_origin() && sc.arms[1].model->at_origin());
    const vpc::VpcOptions& c = sc.controller;
    EXPECT_EQ(c.horizon, 5);
    EXPECT_DOUBLE_EQ(c.dt, 0.05);
    EXPECT_DOUBLE_EQ(c.velocity_bound_first, 0.2);
    EXPECT_DOUBLE_EQ(c.velocity_bound_later, 5.0);
    EXPECT_EQ(c.image_min, Vec2(-4, -4));
    EXPECT_EQ(c.image_max, Vec2(4, 4));
    EXPECT_DOUBLE_EQ(c.d_min, 0.1);
    // The paper's segments (Fig. 1): the figures' distances, not the PR2's shapes.
    EXPECT_EQ(c.collision_model, vpc::CollisionModel::PaperSegments);
    EXPECT_TRUE(c.joint_limits && c.image_bounds && c.arm_distances && c.obstacle_distances &&
                c.terminal);
    // Sections 5.2-5.5 take the library's defaults (with their two small cost terms, row
    // screening and a 20 ms deadline) but the paper's z* and every input free; 5.1 the paper's
    // literal problem, with a 1 s deadline so that the evaluation cap ends its solves.
    const vpc::VpcOptions lib;
    EXPECT_EQ(sc.preset, f == 0 ? "paper_exact" : "");
    EXPECT_DOUBLE_EQ(c.input_weight, f == 0 ? 0.0 : lib.input_weight);
    EXPECT_DOUBLE_EQ(c.input_rate_weight, f == 0 ? 0.0 : lib.input_rate_weight);
    EXPECT_EQ(c.control_horizon, 0);
    EXPECT_EQ(sc.solver.strategy.screening.has_value(), f != 0);
    EXPECT_DOUBLE_EQ(sc.simulation.loop.duration, durations[f]);
    EXPECT_EQ(sc.solver.solver.algorithm, vpc::SolverAlgorithm::Slsqp);
    EXPECT_DOUBLE_EQ(sc.solver.max_time_s, f == 0 ? 1.0 : vpc::ControllerOptions().max_time_s);
    EXPECT_EQ(sc.solver.solver.max_evaluations, 60);
    if (f == 0) {
      EXPECT_EQ(c.model, vpc::PredictionModel::Global);
      EXPECT_EQ(c.depth, vpc::DepthPolicy::Real);
      EXPECT_TRUE(sc.model_comparison);
    } else {
      EXPECT_EQ(c.model, vpc::PredictionModel::LocalRK4);
      EXPECT_EQ(c.depth, vpc::DepthPolicy::Desired);
      EXPECT_FALSE(sc.model_comparison);
    }
    if (f >= 3) {
      ASSERT_EQ(sc.obstacles.size(), 1u);
      EXPECT_EQ(sc.obstacles[0].shape, vpc::ObstacleShape::Sphere);
      EXPECT_DOUBLE_EQ(sc.obstacles[0].radius, 0.0);
      EXPECT_TRUE(sc.obstacles[0].base_T_obstacle.translation().isApprox(Vec3(0.79, -0.27, -0.08)));
    } else {
      EXPECT_TRUE(sc.obstacles.empty());
    }
    EXPECT_TRUE(sc.warnings.empty()) << sc.warnings.front();
  }
}

// Joint vectors are read in the paper's convention and converted by paper_to_urdf().
TEST(Scenario, PaperJointVectorsAreConvertedToUrdf) {
  for (int f = 0; f < 4; ++f) {
    const Scenario sc = load_scenario(scenario_path(paper_files()[static_cast<std::size_t>(f)]));
    EXPECT_TRUE(sc.arms[0].q_init.isZero(1e-15)) << paper_files()[static_cast<std::size_t>(f)];
    EXPECT_TRUE(sc.arms[1].q_init.isZero(1e-15)) << paper_files()[static_cast<std::size_t>(f)];
  }
  const Scenario s5 = load_scenario(scenario_path("5.5-auto-external-collision.yaml"));
  VecX right(7), left(7);
  right << -kPi / 8, kPi / 8, 0, -kPi / 4, 0, -kPi / 8, 0;
  left << kPi / 16, 0, kPi / 4, -kPi / 8, 0, 0, 0;
  EXPECT_TRUE(s5.arms[0].q_init.isApprox(right, 1e-14));
  EXPECT_TRUE(s5.arms[1].q_init.isApprox(left, 1e-14));

  const VecX stars[5] = {vpc::pr2_paper_q_star_5_1(), vpc::pr2_paper_q_star_5_2(),
                         vpc::pr2_paper_q_star_5_3(), vpc::pr2_paper_q_star_5_4(),
                         vpc::pr2_paper_q_star_5_5()};
  for (std::size_t f = 0; f < 5; ++f) {
    const Scenario sc = load_scenario(scenario_path(paper_files()[f]));
    const VecX urdf = vpc::paper_to_urdf(stars[f]);
    ASSERT_TRUE(sc.arms[0].q_star.has_value());
    EXPECT_TRUE(sc.arms[0].q_star->isApprox(urdf.head(7), 1e-14)) << paper_files()[f];
    EXPECT_TRUE(sc.arms[1].q_star->isApprox(urdf.tail(7), 1e-14)) << paper_files()[f];
    EXPECT_TRUE(sc.stacked_q_init().isApprox(f == 4
                                                 ? vpc::paper_to_urdf(vpc::pr2_paper_q_init_5_5())
                                                 : vpc::paper_to_urdf(vpc::pr2_paper_q_init()),
                                             1e-14));
  }
}

// Targets: a 0.1 m square at 1 m on the optical axis at q*; in front of the camera and well inside
// the image bounds at q_init.
TEST(Scenario, TargetsAreVisibleAtQInitWithMargin) {
  for (const std::string& file : paper_files()) {
    const Scenario sc = load_scenario(scenario_path(file));
    for (const vpc::app::ScenarioArm& arm : sc.arms) {
      SCOPED_TRACE(file + " " + arm.name);
      ASSERT_EQ(arm.target.kind, vpc::app::TargetKind::Square);
      EXPECT_DOUBLE_EQ(arm.target.side, 0.1);
      EXPECT_DOUBLE_EQ(arm.target.depth, 1.0);
      ASSERT_EQ(arm.target.points.size(), 4u);
      ASSERT_EQ(arm.target.s_star.size(), 8);
      EXPECT_TRUE(arm.target.z_star.isApprox(VecX::Constant(4, 1.0)));
      // Seen from q*: the square's corners at (+-0.05, +-0.05) / 1.
      double depth = 0.0;
      EXPECT_NEAR(max_image_coordinate(arm, *arm.q_star, &depth), 0.05, 1e-12);
      EXPECT_NEAR(depth, 1.0, 1e-12);
      for (Index k = 0; k < 8; ++k) EXPECT_NEAR(std::abs(arm.target.s_star(k)), 0.05, 1e-12);
      // Seen from q_init: in front of the camera, inside +-4 with a margin of 1.
      const double worst = max_image_coordinate(arm, arm.q_init, &depth);
      EXPECT_GT(depth, 0.3);
      EXPECT_LT(worst, sc.controller.image_max.x() - 1.0);
      EXPECT_EQ(arm.s_init.size(), 8);
      EXPECT_NEAR(arm.s_init.cwiseAbs().maxCoeff(), worst, 1e-12);
    }
  }
}

// --- Expressions and suggestions ----------------------------------------------------------------

// The evaluator accepts the paper's forms and nothing else.
TEST(Scenario, EvaluatesPiExpressions) {
  using vpc::app::evaluate_expression;
  EXPECT_DOUBLE_EQ(evaluate_expression("3*pi/8"), 3 * kPi / 8);
  EXPECT_DOUBLE_EQ(evaluate_expression("-pi/16"), -kPi / 16);
  EXPECT_DOUBLE_EQ(evaluate_expression("0.5"), 0.5);
  EXPECT_DOUBLE_EQ(evaluate_expression("1e-4"), 1e-4);
  EXPECT_DOUBLE_EQ(evaluate_expression(" 2 * (pi - 1) / -4 "), 2 * (kPi - 1) / -4);
  EXPECT_DOUBLE_EQ(evaluate_expression("--1"), 1.0);
  EXPECT_DOUBLE_EQ(evaluate_expression("1 - 2 - 3"), -4.0);
  EXPECT_DOUBLE_EQ(evaluate_expression("8 / 4 / 2"), 1.0);
  EXPECT_DOUBLE_EQ(evaluate_expression(".5+2.E1"), 20.5);
  for (const char* bad : {"", "3*pi/", "pi/0", "(1", "1)", "2pi", "tau", "1e", "abs(1)", "1 2",
                          "sin(pi)", "1e400", "."}) {
    try {
      evaluate_expression(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const vpc::app::ExpressionError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(evaluate_expression(std::string(1000, '(') + "1" + std::string(1000, ')')),
               vpc::app::ExpressionError);
}

// Levenshtein distance and the nearest candidate.
TEST(Scenario, EditDistanceSuggestsTheNearestKey) {
  EXPECT_EQ(vpc::app::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(vpc::app::edit_distance("", "abc"), 3u);
  EXPECT_EQ(vpc::app::edit_distance("horizon", "horizon"), 0u);
  EXPECT_EQ(vpc::app::nearest_word("horizn", {"dt", "horizon", "model"}), "horizon");
}

TEST(Scenario, ControllerSizeBoundsTheController) {
  for (const std::string& file : paper_files()) {
    SCOPED_TRACE(file);
    const Scenario sc = load_scenario(scenario_path(file));
    std::vector<vpc::ArmTask> tasks;
    for (const auto& a : sc.arms) tasks.push_back({*a.model, a.target.s_star, a.target.z_star});
    const vpc::VpcProblem problem(tasks, sc.obstacles, sc.controller);
    const vpc::app::ControllerSize size = vpc::app::controller_size(sc);
    EXPECT_EQ(size.variables, problem.variables());
    EXPECT_GE(size.rows, problem.rows());
    EXPECT_EQ(size.distances, problem.distance_set().size());
    EXPECT_GT(size.bytes, 8.0 * static_cast<double>(problem.rows() * problem.variables()));
    EXPECT_LT(size.bytes, vpc::app::kMaxControllerBytes);
  }
}

// Unanticipated failures are flagged, and only they.
TEST(Scenario, InternalErrorsAreFlagged) {
  const ScenarioError e = ScenarioError::internal("f.yaml", "boom");
  EXPECT_TRUE(e.is_internal());
  EXPECT_STREQ(e.what(), "f.yaml: internal error of the scenario reader: boom");
  EXPECT_FALSE(ScenarioError("f.yaml", "a", "b").is_internal());
  EXPECT_FALSE(ScenarioError::syntax("f.yaml", 1, 2, "x").is_internal());
}

// --- JSON ---------------------------------------------------------------------------------------

/// Minimal JSON validator (RFC 8259 grammar, no semantic checks).
class JsonChecker {
 public:
  explicit JsonChecker(const std::string& s) : s_(s) {}
  bool valid() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == s_.size();
  }

 private:
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r'))
      ++i_;
  }
  bool lit(const char* w) {
    const std::string word(w);
    if (s_.compare(i_, word.size(), word) != 0) return false;
    i_ += word.size();
    return true;
  }
  bool string() {
    if (s_[i_] != '"') return false;
    for (++i_; i_ < s_.size(); ++i_) {
      const char c = s_[i_];
      if (c == '"') {
        ++i_;
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c == '\\') ++i_;
    }
    return false;
  }
  bool number() {
    const std::size_t start = i_;
    if (s_[i_] == '-') ++i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                              s_[i_] == 'e' || s_[i_] == 'E' || s_[i_] == '+' || s_[i_] == '-'))
      ++i_;
    char* end = nullptr;
    const std::string span = s_.substr(start, i_ - start);
    std::strtod(span.c_str(), &end);
    return !span.empty() && end == span.c_str() + span.size();
  }
  bool value() {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++i_;
      ws();
      if (s_[i_] == close) {
        ++i_;
        return true;
      }
      for (;;) {
        ws();
        if (c == '{') {
          if (!string()) return false;
          ws();
          if (s_[i_++] != ':') return false;
          ws();
        }
        if (!value()) return false;
        ws();
        if (s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (s_[i_] == close) {
          ++i_;
          return true;
        }
        return false;
      }
    }
    if (c == '"') return string();
    if (lit("true") || lit("false") || lit("null")) return true;
    return number();
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

// to_json() writes valid JSON with every resolved field.
TEST(Scenario, JsonIsValidAndComplete) {
  const Scenario sc = load_scenario(scenario_path("5.4-external-collision.yaml"));
  const std::string json = vpc::app::to_json(sc);
  EXPECT_TRUE(JsonChecker(json).valid()) << json;
  for (const char* key : {"\"name\"",
                          "\"model_file\"",
                          "\"arms\"",
                          "\"camera_link\"",
                          "\"lower_limits\"",
                          "\"upper_limits\"",
                          "\"velocity_limits\"",
                          "\"joint_names\"",
                          "\"q_init\"",
                          "\"q_star\"",
                          "\"q_init_paper\"",
                          "\"points\"",
                          "\"s_star\"",
                          "\"z_star\"",
                          "\"s_init\"",
                          "\"obstacles\"",
                          "\"center\"",
                          "\"controller\"",
                          "\"horizon\": 5",
                          "\"dt\": 0.05",
                          "\"d_min\": 0.1",
                          "\"velocity_bound_first\": 0.2",
                          "\"image_min\": [-4, -4]",
                          "\"solver\"",
                          "\"algorithm\": \"slsqp\"",
                          "\"max_time_s\": 0.02",
                          "\"max_evaluations\": 60",
                          "\"precondition\": true",
                          "\"input_weight\": 1e-07",
                          "\"simulation\"",
                          "\"duration\": 15",
                          "\"r_camera_optical_frame\"",
                          "\"center\": [0.79, -0.27, -0.08]",
                          "\"dof\": 7",
                          "\"model\": \"local_rk4\"",
                          "\"depth\": \"desired\"",
                          "\"packages\": {}",
                          "\"robot\": \"pr2_arms\"",
                          "\"camera_axes\": \"auto\"",
                          "\"base_pose\": {\"xyz\": [0, 0, 0], \"rpy\": [0, 0, 0]}",
                          "\"srdf\": null",
                          "\"self_disabled\": null",
                          "\"clearances\": []",
                          "\"collision_model\": \"paper_segments\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  // Continuous joints have no limits: null, never inf.
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_NE(json.find("null"), std::string::npos);
  // Strings are escaped.
  Scenario odd = sc;
  odd.name = "a \"quoted\"\\ name\twith\ncontrol \x01";
  const std::string j2 = vpc::app::to_json(odd);
  EXPECT_TRUE(JsonChecker(j2).valid()) << j2;
  EXPECT_NE(j2.find(R"("a \"quoted\"\\ name\twith\ncontrol \u0001")"), std::string::npos);
  // Every paper file dumps valid JSON.
  for (const std::string& f : paper_files()) {
    EXPECT_TRUE(JsonChecker(vpc::app::to_json(load_scenario(scenario_path(f)))).valid()) << f;
  }
}

// One writer and one escaper for every JSON output of the apps: block and inline containers, a
// block list inside an inline object (a replayed run's targets), and the two number styles.
TEST(ScenarioJson, OneWriterForEveryOutput) {
  using vpc::app::JsonWriter;
  constexpr JsonWriter::Layout kInline = JsonWriter::Layout::Inline;
  JsonWriter w(JsonWriter::Numbers::TenDigits);
  w.begin_object();
  w.member("n", 1);
  w.key("b");
  w.begin_object(kInline);
  w.member("x", 0.1 + 0.2);
  w.key("v");
  w.numbers(std::vector<double>{1.0, std::numeric_limits<double>::infinity()});
  w.key("list");
  w.begin_array();
  w.value("s");
  w.value(true);
  w.end_array();
  w.end_object();
  w.key("empty");
  w.begin_object(kInline);
  w.end_object();
  w.key("none");
  w.null();
  w.end_object();
  EXPECT_EQ(w.str(),
            "{\n  \"n\": 1,\n  \"b\": {\"x\": 0.3, \"v\": [1, null], \"list\": [\n    \"s\",\n    "
            "true\n  ]},\n  \"empty\": {},\n  \"none\": null\n}\n");
  EXPECT_TRUE(JsonChecker(w.str()).valid());
  // scenario.json: every double reads back exactly.
  const JsonWriter exact;
  EXPECT_EQ(exact.number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(exact.number(1e-7), "1e-07");
  EXPECT_EQ(exact.number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(vpc::app::json_quote("a\"b\\c\n\t\x01\x7f"), "\"a\\\"b\\\\c\\n\\t\\u0001\x7f\"");
}

}  // namespace
