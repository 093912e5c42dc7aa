/// @file
/// @brief Scenario files of the vpc_run program: a YAML description of a simulation of the
/// paper's section 5 (robot model, arms, targets, initial configuration, obstacles, controller,
/// solver and simulation options), its fully resolved form `Scenario`, and its JSON dump.
///
/// App code, not part of the installed library: it includes yaml-cpp. The format is documented in
/// docs/scenarios.md. Every problem in a file (YAML syntax, unknown or missing key, wrong type,
/// out-of-range value, missing or malformed model file, bad expression, wrong vector size, a
/// file too large or nested too deeply) throws one ScenarioError whose what() is a single line
/// `<file>: <key.path>: <problem>`. Reading only parses and checks: it never runs a simulation,
/// and the size limits below keep the controller that vpc_run builds from it of a modest size.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <vpc/camera/pinhole_camera.hpp>
#include <vpc/constraints/collision.hpp>
#include <vpc/control/nlopt_solver.hpp>
#include <vpc/control/vpc_controller.hpp>
#include <vpc/control/vpc_problem.hpp>
#include <vpc/core/error.hpp>
#include <vpc/core/types.hpp>
#include <vpc/geometry/obstacle.hpp>
#include <vpc/kinematics/arm_kinematics.hpp>
#include <vpc/kinematics/pr2_convention.hpp>
#include <vpc/kinematics/urdf_chain.hpp>
#include <vpc/prediction/feature_predictor.hpp>
#include <vpc/simulation/closed_loop.hpp>
#include <vpc/simulation/square_target.hpp>

namespace vpc::app {

// ------------------------------------------------------------------------------------------------
// Errors
// ------------------------------------------------------------------------------------------------

/// @brief A malformed scenario. what() is one line: `<file>: <key.path>: <problem>`, or
/// `<file>:<line>:<col>: YAML syntax error: <msg>` for a file that is not valid YAML.
class ScenarioError : public vpc::Error {
 public:
  /// @param[in] file      the scenario file, as given to load_scenario().
  /// @param[in] key_path  dotted path of the offending key (`controller.horizon`,
  ///                      `arms[0].q_init[3]`); empty for problems of the whole file.
  /// @param[in] problem   what is wrong; newlines are replaced by spaces.
  ScenarioError(const std::string& file, const std::string& key_path, const std::string& problem)
      : vpc::Error(compose(file, key_path, problem)),
        file_(file),
        key_path_(key_path),
        problem_(one_line(problem)) {}

  /// @brief A failure that no check of the reader anticipated (an exception of a library the
  /// reader did not catch where it happened). Still one line naming the file, but without a key
  /// path: is_internal() is true, and the parser's fuzz target reports it as a finding.
  static ScenarioError internal(const std::string& file, const std::string& what) {
    ScenarioError e(file, "", "internal error of the scenario reader: " + what);
    e.internal_ = true;
    return e;
  }

  /// A YAML syntax error at 1-based line and column.
  static ScenarioError syntax(const std::string& file,
                              int line,
                              int column,
                              const std::string& message) {
    return ScenarioError(file, line, column, message);
  }

  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }
  /// True for an unanticipated failure (see internal()); false for every diagnosed problem.
  bool is_internal() const { return internal_; }

  /// Replaces every line break, tab and other control character by a space, so that the message
  /// is one line and a hostile file cannot send terminal escape sequences.
  static std::string one_line(std::string s) {
    for (char& c : s) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f) c = ' ';
    }
    return s;
  }

 private:
  ScenarioError(const std::string& file, int line, int column, const std::string& message)
      : vpc::Error(one_line(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                            ": YAML syntax error: " + message)),
        file_(file),
        problem_(one_line("YAML syntax error: " + message)) {}

  static std::string compose(const std::string& file,
                             const std::string& key_path,
                             const std::string& problem) {
    return one_line(file + ": " + (key_path.empty() ? std::string() : key_path + ": ") + problem);
  }

  std::string file_, key_path_, problem_;
  bool internal_ = false;
};

/// An arithmetic expression that cannot be evaluated; the message names the text.
class ExpressionError : public vpc::Error {
 public:
  explicit ExpressionError(const std::string& what) : vpc::Error(what) {}
};

// ------------------------------------------------------------------------------------------------
// Expressions and edit distance
// ------------------------------------------------------------------------------------------------

namespace detail {

/// Recursive-descent evaluator of  expr := term (('+'|'-') term)*,  term := unary (('*'|'/')
/// unary)*,  unary := ('+'|'-') unary | primary,  primary := number | 'pi' | '(' expr ')'.
class ExpressionParser {
 public:
  explicit ExpressionParser(const std::string& text) : text_(text) {}

  double parse() {
    skip_space();
    if (pos_ == text_.size()) fail("empty expression");
    const double v = expr();
    skip_space();
    if (pos_ != text_.size()) fail(std::string("unexpected '") + text_[pos_] + "'");
    if (!std::isfinite(v)) fail("the result is not finite");
    return v;
  }

 private:
  // Nesting bound, so that a hostile string cannot overflow the stack.
  static constexpr int kMaxDepth = 64;

  [[noreturn]] void fail(const std::string& why) const {
    throw ExpressionError("cannot evaluate '" + text_ + "': " + why + " at position " +
                          std::to_string(pos_ + 1) +
                          " (expected numbers, pi, + - * / and parentheses, e.g. 3*pi/8)");
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  double expr() {
    if (++depth_ > kMaxDepth) fail("expression nested too deeply");
    double v = term();
    for (;;) {
      if (accept('+')) {
        v += term();
      } else if (accept('-')) {
        v -= term();
      } else {
        break;
      }
    }
    --depth_;
    return v;
  }
  double term() {
    double v = unary();
    for (;;) {
      if (accept('*')) {
        v *= unary();
      } else if (accept('/')) {
        const std::size_t at = pos_;
        const double d = unary();
        if (d == 0.0) {
          pos_ = at;
          fail("division by zero");
        }
        v /= d;
      } else {
        break;
      }
    }
    return v;
  }
  double unary() {
    if (++depth_ > kMaxDepth) fail("expression nested too deeply");
    double v = 0.0;
    if (accept('-')) {
      v = -unary();
    } else if (accept('+')) {
      v = unary();
    } else {
      v = primary();
    }
    --depth_;
    return v;
  }
  double primary() {
    skip_space();
    if (pos_ == text_.size()) fail("unexpected end; expected a number, 'pi' or '('");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      const double v = expr();
      if (!accept(')')) fail("missing ')'");
      return v;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t start = pos_;
      while (pos_ < text_.size() &&
             (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) {
        ++pos_;
      }
      const std::string name = text_.substr(start, pos_ - start);
      if (name == "pi" || name == "PI") return 3.14159265358979323846;
      pos_ = start;
      fail("unknown name '" + name + "' (only 'pi' is known)");
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    fail(std::string("unexpected '") + c + "'; expected a number, 'pi' or '('");
  }
  // digits [. digits] [(e|E) [+|-] digits], then strtod on exactly that span.
  double number() {
    const std::size_t start = pos_;
    auto digits = [this] {
      std::size_t n = 0;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        ++pos_;
        ++n;
      }
      return n;
    };
    std::size_t n = digits();
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      n += digits();
    }
    if (n == 0) fail("malformed number");
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) fail("malformed exponent");
    }
    const std::string span = text_.substr(start, pos_ - start);
    return std::strtod(span.c_str(), nullptr);
  }

  const std::string& text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace detail

/// @brief Evaluates a scalar arithmetic expression: numbers (`0.5`, `1e-4`), `pi`, `+ - * /`,
/// unary minus and parentheses, e.g. `3*pi/8` or `-pi/16`. Nothing else is evaluated.
/// @param[in] text  the expression.
/// @return its finite value.
/// @throws ExpressionError naming the text and the position of the problem (unknown name, division
///         by zero, unbalanced parenthesis, trailing characters, non-finite result).
inline double evaluate_expression(const std::string& text) {
  return detail::ExpressionParser(text).parse();
}

/// @brief Levenshtein edit distance between two strings (insertions, deletions, substitutions).
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// @brief The candidate nearest to `word` by edit distance (the first one on ties); empty when
/// there is no candidate.
inline std::string nearest_word(const std::string& word,
                                const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

/// @brief A plausible intended candidate for a misspelt `word`: the shortest candidate containing
/// it (or contained in it, `rk4` -> `local_rk4`), else the nearest one by edit distance if at most
/// max(2, half the longer length) edits away; empty when nothing is close.
inline std::string suggest_word(const std::string& word,
                                const std::vector<std::string>& candidates) {
  std::string best;
  for (const std::string& c : candidates) {
    const bool related = word.size() >= 2 && (c.find(word) != std::string::npos ||
                                              (c.size() >= 2 && word.find(c) != std::string::npos));
    if (related && (best.empty() || c.size() < best.size())) best = c;
  }
  if (!best.empty()) return best;
  best = nearest_word(word, candidates);
  if (best.empty()) return best;
  const std::size_t limit = std::max<std::size_t>(2, std::max(word.size(), best.size()) / 2);
  return edit_distance(word, best) <= limit ? best : std::string();
}

// ------------------------------------------------------------------------------------------------
// The resolved scenario
// ------------------------------------------------------------------------------------------------

/// How joint vectors are written in the file.
enum class JointConvention {
  Urdf,      ///< the URDF convention of the model file, used as written.
  Pr2Paper,  ///< the paper's convention, converted by vpc::paper_to_urdf() (PR2 arms, 7 each).
};

/// Name of a JointConvention as written in the file ("urdf", "pr2_paper").
inline const char* to_string(JointConvention c) {
  return c == JointConvention::Pr2Paper ? "pr2_paper" : "urdf";
}

/// Name of the NLopt algorithm as written in the file ("slsqp", "mma", "ccsaq"), or its NLopt name.
inline std::string algorithm_name(nlopt_algorithm a) {
  switch (a) {
    case NLOPT_LD_SLSQP:
      return "slsqp";
    case NLOPT_LD_MMA:
      return "mma";
    case NLOPT_LD_CCSAQ:
      return "ccsaq";
    default:
      return nlopt_algorithm_name(a);
  }
}

/// @brief The `simulation` section: the closed-loop options and the measurement noise.
struct SimulationConfig {
  ClosedLoopOptions loop;          ///< duration (> 0), convergence_tolerance (>= 0),
                                   ///< stop_when_converged.
  double feature_noise_std = 0.0;  ///< std of Gaussian noise added to measured features, >= 0.
  std::uint64_t seed = 1;          ///< seed of the noise generator.
};

/// How a target was given.
enum class TargetKind {
  Square,  ///< `square: {side, depth}`, built at q_star by vpc::square_target().
  Points,  ///< explicit `points`, with `s_star`/`z_star` given or computed at q_star.
};

/// A resolved target: points in F_b and what the camera must see of them.
struct ScenarioTarget {
  TargetKind kind = TargetKind::Square;  ///< how it was given.
  double side = 0.0;                     ///< square side, metres (Square only).
  double depth = 0.0;                    ///< square distance z* along the optical axis (Square).
  std::vector<Vec3> points;              ///< the N points in F_b, metres.
  VecX s_star;                           ///< desired features (2N, normalised).
  VecX z_star;                           ///< desired depths (N, metres, > 0).
};

/// One resolved arm.
struct ScenarioArm {
  std::string name;                               ///< label (`right`, `left`, ...).
  std::string base_link;                          ///< F_b, the same for every arm.
  std::string camera_link;                        ///< the camera (tip) frame, z_c = optical axis.
  std::shared_ptr<const ArmModel<double>> model;  ///< chain base_link -> camera_link; never null.
  VecX q_init;                                    ///< initial joints, URDF convention.
  std::optional<VecX> q_star;                     ///< desired joints, URDF convention, if given.
  ScenarioTarget target;                          ///< target and desired features.
  VecX s_init;  ///< features of the target at q_init (2N, normalised).
  VecX z_init;  ///< depths of the target points at q_init (N, metres, > 0).
};

/// @brief A fully resolved scenario: every default filled in, every joint vector in the URDF
/// convention, every target in F_b with its desired features, every value range-checked.
struct Scenario {
  std::string name;         ///< `name`, default: the file's stem.
  std::string description;  ///< `description`, free text.
  std::string source_file;  ///< the scenario file, as given to load_scenario().
  std::string model_file;   ///< absolute path of the URDF (checked to exist).
  JointConvention joint_convention = JointConvention::Urdf;  ///< how joint vectors were written.
  std::vector<ScenarioArm> arms;                             ///< at least one.
  std::vector<Obstacle> obstacles;                           ///< static obstacles in F_b.
  VpcOptions controller;               ///< `controller`: the options of the VPC problem.
  ControllerOptions solver;            ///< `solver`: NLopt and controller options.
  SimulationConfig simulation;         ///< `simulation`: closed-loop options, noise.
  bool model_comparison = false;       ///< §5.1: also compare the prediction models along the run.
  std::vector<std::string> overrides;  ///< the `key.path=value` overrides that were applied.
  std::vector<std::string> warnings;   ///< non-fatal remarks (e.g. a feature outside the image).

  /// Number of arms.
  std::size_t arm_count() const { return arms.size(); }
  /// Sum of the arms' dof.
  Index total_dof() const {
    Index n = 0;
    for (const ScenarioArm& a : arms) n += a.model->dof();
    return n;
  }
  /// The initial joints of every arm stacked arm after arm (URDF convention).
  VecX stacked_q_init() const {
    VecX q(total_dof());
    Index off = 0;
    for (const ScenarioArm& a : arms) {
      q.segment(off, a.q_init.size()) = a.q_init;
      off += a.q_init.size();
    }
    return q;
  }
};

// ------------------------------------------------------------------------------------------------
// Size limits
// ------------------------------------------------------------------------------------------------

/// @name Size limits of a scenario
/// Checked by the reader, each with a message naming the key. They keep the reading itself
/// bounded, and the controller vpc_run builds from a scenario of a modest size: its dense
/// matrices grow as horizon² (§5.4's two arms, by controller_size(): about 220 MB at horizon
/// 100, 22 GB at horizon 1000).
/// @{
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;  ///< scenario file, 1 MiB.
inline constexpr std::size_t kMaxModelBytes = std::size_t{16} << 20;    ///< URDF file, 16 MiB.
inline constexpr long long kMaxHorizon = 100;         ///< controller.horizon: 1 .. 100.
inline constexpr double kMaxPeriods = 100000;         ///< periods of a run, duration / dt.
inline constexpr std::size_t kMaxArms = 8;            ///< entries of `arms`.
inline constexpr std::size_t kMaxTargetPoints = 100;  ///< points of one target.
inline constexpr std::size_t kMaxObstacles = 100;     ///< entries of `obstacles`.
/// Dense matrices of the controller, estimated by controller_size(): 1 GiB.
inline constexpr double kMaxControllerBytes = 1024.0 * 1024.0 * 1024.0;
/// @}

/// @brief The size of the controller vpc_run builds for a scenario (VpcProblem, VpcController
/// and NLopt), estimated without building it.
struct ControllerSize {
  Index rows = 0;       ///< constraint rows, an upper bound of VpcProblem::rows() (continuous
                        ///< joints have no limit rows).
  Index variables = 0;  ///< VpcProblem::variables(): horizon times the total dof.
  Index distances = 0;  ///< distance pairs per step (vpc::DistanceSet::size()).
  double bytes = 0.0;   ///< dense matrices: the constraint Jacobian and the solver's copy
                        ///< (rows x variables each), the Gauss-Newton Hessian and its factor
                        ///< (variables² each) and each arm's prediction Jacobian.
};

/// @brief Estimates the controller of `sc` (see ControllerSize).
/// @throws vpc::Error if the distance pairs cannot be built from the arms and obstacles.
inline ControllerSize controller_size(const Scenario& sc) {
  const VpcOptions& c = sc.controller;
  const double np = c.horizon;
  std::vector<const ArmModel<double>*> models;
  double rows_per_step = 0.0, dof = 0.0, predictors = 0.0;
  for (const ScenarioArm& a : sc.arms) {
    models.push_back(a.model.get());
    const double n = static_cast<double>(a.model->dof());
    const double f = static_cast<double>(a.target.s_star.size());
    if (c.joint_limits) rows_per_step += 2.0 * n;
    if (c.image_bounds) rows_per_step += 2.0 * f;
    dof += n;
    predictors += (f * np) * (n * np);
  }
  DistanceSetOptions dopt;
  dopt.inter_arm = c.arm_distances;
  dopt.obstacles = c.obstacle_distances;
  dopt.link_radius = c.link_radius;
  ControllerSize size;
  size.distances = DistanceSet(models, sc.obstacles, dopt).size();
  const double rows = np * (rows_per_step + static_cast<double>(size.distances)) +
                      (c.terminal ? static_cast<double>(sc.arms.size()) : 0.0);
  const double vars = np * dof;
  size.rows = static_cast<Index>(rows);
  size.variables = static_cast<Index>(vars);
  size.bytes = 8.0 * (2.0 * rows * vars + 2.0 * vars * vars + predictors);
  return size;
}

// ------------------------------------------------------------------------------------------------
// Loading
// ------------------------------------------------------------------------------------------------

namespace detail {

/// The keys of every mapping of the format, by section (`arms[]` is any entry of `arms`).
inline const std::vector<std::pair<std::string, std::vector<std::string>>>& section_keys() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> sections = {
      {"",
       {"name", "description", "model_file", "joint_convention", "arms", "q_init", "q_star",
        "obstacles", "controller", "solver", "simulation", "model_comparison"}},
      {"controller",
       {"model", "depth", "horizon", "dt", "velocity_bound_first", "velocity_bound_later",
        "image_min", "image_max", "d_min", "terminal_tolerance", "link_radius", "input_weight",
        "input_rate_weight", "constraints"}},
      {"controller.constraints",
       {"joint_limits", "image_bounds", "arm_distances", "obstacle_distances", "terminal"}},
      {"solver",
       {"algorithm", "max_time_s", "max_evaluations", "ftol_rel", "ftol_abs", "xtol_rel",
        "xtol_abs", "constraint_tolerance", "feasibility_tolerance", "warm_start",
        "warm_start_unshifted", "precondition", "precondition_regularization",
        "precondition_damping", "screening", "screening_margin", "screening_box", "separate_arms"}},
      {"simulation",
       {"duration", "convergence_tolerance", "stop_when_converged", "feature_noise_std", "seed"}},
      {"arms[]", {"name", "base_link", "camera_link", "q_init", "q_star", "target"}},
      {"arms[].target", {"square", "points", "s_star", "z_star"}},
      {"arms[].target.square", {"side", "depth"}},
      {"obstacles[]", {"name", "sphere", "box", "cylinder", "capsule"}},
      {"obstacles[].sphere", {"center", "radius"}},
      {"obstacles[].box", {"center", "rpy", "half_extents"}},
      {"obstacles[].cylinder", {"center", "rpy", "radius", "length"}},
      {"obstacles[].capsule", {"center", "rpy", "radius", "length"}},
  };
  return sections;
}

/// The keys of one section of section_keys().
inline const std::vector<std::string>& keys_of(const std::string& section) {
  for (const auto& s : section_keys()) {
    if (s.first == section) return s.second;
  }
  throw std::logic_error("scenario reader: no section '" + section + "'");
}

/// The sections other than `allowed` where `key` is valid, as `controller` or `arms[]`
/// (at most two, comma separated); empty when there is none.
inline std::string sections_with(const std::string& key, const std::vector<std::string>& allowed) {
  std::string found;
  int n = 0;
  for (const auto& s : section_keys()) {
    if (&s.second == &allowed || n == 2) continue;
    if (std::find(s.second.begin(), s.second.end(), key) != s.second.end()) {
      found += (n++ ? ", " : "") + (s.first.empty() ? std::string("the top level") : s.first);
    }
  }
  return found;
}

/// Strips the "[vpc] where: " prefix of a library message.
inline std::string strip_vpc_prefix(const std::string& m) {
  if (m.rfind("[vpc] ", 0) != 0) return m;
  const std::size_t colon = m.find(": ", 6);
  return colon == std::string::npos ? m : m.substr(colon + 2);
}

inline std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
inline std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

inline const char* node_kind(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined node";
  }
}

/// `text` quoted, shortened to about 60 characters for a message.
inline std::string quote_text(const std::string& text) {
  constexpr std::size_t kMax = 60;
  return "'" + (text.size() <= kMax ? text : text.substr(0, kMax - 3) + "...") + "'";
}

inline std::string scalar_text(const YAML::Node& n) {
  return n.IsScalar() ? quote_text(n.Scalar()) : std::string(node_kind(n));
}

/// A YAML spelling of infinity or NaN (`.inf`, `-.Inf`, `.nan`, `nan`, `infinity`, ...).
inline bool is_non_finite_literal(std::string s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s == ".inf" || s == ".nan" || s == "inf" || s == "nan" || s == "infinity";
}

/// A bare word (`five`, `true`, `fast`) that is not the expression `pi`.
inline bool is_word(const std::string& s) {
  if (s.empty() || s == "pi" || s == "PI") return false;
  if (!std::isalpha(static_cast<unsigned char>(s[0])) && s[0] != '_') return false;
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

/// map[key], or an undefined node when `map` is not a mapping or has no such key. Never throws,
/// unlike the type tests of a missing key's node (yaml-cpp throws InvalidNode for those).
inline YAML::Node lookup(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node v = map[key];
  return v.IsDefined() ? v : YAML::Node(YAML::NodeType::Undefined);
}

/// Range predicates of the readers.
inline bool is_positive(double v) { return v > 0.0; }
inline bool is_non_negative(double v) { return v >= 0.0; }

/// What the readers share: the file name, for the messages, and the overridden key paths.
class Reader {
 public:
  /// @param[in] file      the scenario's name in messages (its path, for a file).
  /// @param[in] base_dir  the folder a relative model_file is resolved against.
  Reader(std::string file, std::string base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  const std::string& file() const { return file_; }
  const std::string& base_dir() const { return base_dir_; }
  void mark_overridden(const std::string& path) { overridden_.insert(path); }

  /// Throws ScenarioError for `path`, with the node's line when it has one.
  [[noreturn]] void fail(const std::string& path,
                         const YAML::Node& where,
                         const std::string& problem) const {
    std::string p = problem;
    bool from_override = false;
    for (const std::string& o : overridden_) {
      if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0) {
        from_override = true;
      }
    }
    if (from_override) {
      p += " (set by --set)";
    } else if (where.IsDefined() && where.Mark().line >= 0) {
      p += " (line " + std::to_string(where.Mark().line + 1) + ")";
    }
    throw ScenarioError(file_, path.empty() ? "(root)" : path, p);
  }

  /// Requires a mapping and rejects every key not in `allowed` (with a suggestion) and duplicates.
  void check_map(const YAML::Node& n,
                 const std::string& path,
                 const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(path, n, std::string("expected a mapping, got ") + node_kind(n));
    std::set<std::string> seen;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar()) {
        fail(path, it->first,
             std::string("keys must be plain names, got a key that is ") + node_kind(it->first));
      }
      const std::string key = it->first.Scalar();
      const std::string kp = child_path(path, key.empty() ? "''" : key);
      if (!seen.insert(key).second) fail(kp, it->first, "duplicate key");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        const std::string best = suggest_word(key, allowed);
        const std::string elsewhere = sections_with(key, allowed);
        std::string msg = "unknown key";
        if (!best.empty()) {
          msg += "; did you mean '" + best + "'?";
          if (!elsewhere.empty()) msg += " ('" + key + "' is a key of " + elsewhere + ")";
        } else if (!elsewhere.empty()) {
          msg += " here; it is a key of " + elsewhere;
        } else {
          msg += "; valid keys here:";
          for (std::size_t i = 0; i < allowed.size(); ++i) {
            msg += (i ? ", " : " ") + allowed[i];
          }
        }
        fail(kp, it->first, msg);
      }
    }
  }

  /// The value of a required key.
  YAML::Node required(const YAML::Node& map,
                      const std::string& path,
                      const std::string& key) const {
    const YAML::Node v = map[key];
    if (!v.IsDefined()) fail(child_path(path, key), map, "missing required key");
    return v;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, n, std::string("expected a number, got ") + node_kind(n));
    const std::string& text = n.Scalar();
    if (is_non_finite_literal(text)) {
      fail(path, n, "expected a finite number, got " + quote_text(text));
    }
    if (is_word(text)) {
      fail(path, n,
           "expected a number (or an expression such as 3*pi/8), got the string " +
               quote_text(text));
    }
    try {
      return evaluate_expression(text);
    } catch (const ExpressionError& e) {
      fail(path, n, e.what());
    }
  }
  /// A number that must satisfy `ok`; `range` describes the valid range ("> 0").
  template <typename Predicate>
  double number_in(const YAML::Node& n,
                   const std::string& path,
                   Predicate ok,
                   const std::string& range) const {
    const double v = number(n, path);
    if (!ok(v)) fail(path, n, "value " + format(v) + " is out of range; expected " + range);
    return v;
  }
  /// Reads map[key] into *out if present (a number satisfying `ok`).
  template <typename Predicate>
  void optional_number(const YAML::Node& map,
                       const std::string& path,
                       const std::string& key,
                       Predicate ok,
                       const std::string& range,
                       double* out) const {
    if (map[key].IsDefined()) *out = number_in(map[key], child_path(path, key), ok, range);
  }
  /// Reads map[key] into *out if present (a boolean).
  void optional_bool(const YAML::Node& map,
                     const std::string& path,
                     const std::string& key,
                     bool* out) const {
    if (map[key].IsDefined()) *out = boolean(map[key], child_path(path, key));
  }
  /// An integer in lo .. hi; `why_max`, if given, explains the upper bound in the message.
  long long integer(const YAML::Node& n,
                    const std::string& path,
                    long long lo,
                    long long hi,
                    const std::string& why_max = "") const {
    const double v = number(n, path);
    if (v != std::floor(v)) fail(path, n, "expected an integer, got " + scalar_text(n));
    if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
      fail(path, n,
           "value " + format(v) + " is out of range; expected " + std::to_string(lo) + " .. " +
               std::to_string(hi) +
               (v > static_cast<double>(hi) && !why_max.empty() ? " (" + why_max + ")" : ""));
    }
    return static_cast<long long>(v);
  }
  bool boolean(const YAML::Node& n, const std::string& path) const {
    if (n.IsScalar()) {
      std::string s = n.Scalar();
      std::transform(s.begin(), s.end(), s.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (s == "true" || s == "yes" || s == "on") return true;
      if (s == "false" || s == "no" || s == "off") return false;
    }
    fail(path, n, "expected true or false, got " + scalar_text(n));
  }
  std::string string(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, n, std::string("expected a string, got ") + node_kind(n));
    return n.Scalar();
  }
  /// One of `choices`, with a suggestion when it is not.
  std::string choice(const YAML::Node& n,
                     const std::string& path,
                     const std::vector<std::string>& choices) const {
    const std::string s = string(n, path);
    if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
    std::string msg = "unknown value " + quote_text(s) + "; expected one of";
    for (std::size_t i = 0; i < choices.size(); ++i) msg += (i ? ", " : " ") + choices[i];
    const std::string best = suggest_word(s, choices);
    if (!best.empty()) msg += "; did you mean '" + best + "'?";
    fail(path, n, msg);
  }
  /// A list of numbers; `size` < 0 accepts any non-empty size.
  VecX vector(const YAML::Node& n, const std::string& path, Index size = -1) const {
    if (!n.IsSequence()) {
      fail(path, n, std::string("expected a list of numbers, got ") + node_kind(n));
    }
    const Index got = static_cast<Index>(n.size());
    if (size >= 0 && got != size) {
      fail(path, n, "expected " + std::to_string(size) + " values, got " + std::to_string(got));
    }
    if (got == 0) fail(path, n, "expected a non-empty list of numbers");
    VecX v(got);
    for (std::size_t i = 0; i < n.size(); ++i) {
      v(static_cast<Index>(i)) = number(n[i], index_path(path, i));
    }
    return v;
  }
  Vec3 vec3(const YAML::Node& n, const std::string& path) const { return vector(n, path, 3); }

  /// Shortest decimal form that reads back to the same double.
  static std::string format(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.15g", v);
    if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }

 private:
  std::string file_, base_dir_;
  std::set<std::string> overridden_;
};

/// Splits `a.b[2].c` or `a.b.2.c` into {"a", "b", "2", "c"}; empty on a malformed path.
inline std::vector<std::string> split_key_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '.') {
      if (cur.empty() && (i == 0 || path[i - 1] != ']')) return {};
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      cur.clear();
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return {};
      const std::string idx = path.substr(i + 1, close - i - 1);
      if (!std::all_of(idx.begin(), idx.end(), [](unsigned char d) { return std::isdigit(d); })) {
        return {};
      }
      parts.push_back(idx);
      i = close;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  if (!path.empty() && path.back() == '.') return {};
  return parts;
}

inline bool is_index(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char d) { return std::isdigit(d); });
}

/// Applies one `key.path=value` override to the YAML tree; returns the display path.
inline std::string apply_override(Reader& reader, YAML::Node& root, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(reader.file(), "--set '" + text + "'", "expected key.path=value");
  }
  std::string key = text.substr(0, eq);
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
  const std::string value_text = text.substr(eq + 1);
  const std::vector<std::string> parts = split_key_path(key);
  if (parts.empty()) {
    throw ScenarioError(reader.file(), "--set '" + text + "'",
                        "malformed key path '" + key +
                            "'; expected e.g. controller.horizon or "
                            "arms[0].q_init");
  }
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(reader.file(), key,
                        "--set value '" + value_text + "' is not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  std::string display;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      // At most 9 digits: no overflow, and far beyond any list a scenario holds.
      if (!is_index(p) || p.size() > 9 || std::stoul(p) >= cur.size()) {
        throw ScenarioError(reader.file(), display,
                            "--set: " + quote_text(p) + " is not an index of this list of " +
                                std::to_string(cur.size()) + " entries");
      }
      const std::size_t idx = std::stoul(p);
      display = index_path(display, idx);
      if (last) {
        cur[idx] = value;
      } else {
        YAML::Node next = cur[idx];
        cur.reset(next);
      }
    } else {
      if (!cur.IsMap() && !cur.IsNull()) {
        throw ScenarioError(reader.file(), display.empty() ? "(root)" : display,
                            "--set: cannot set " + quote_text(p) + " inside " + node_kind(cur));
      }
      display = child_path(display, p);
      if (last) {
        cur[p] = value;
      } else {
        if (!cur[p].IsDefined() || cur[p].IsNull()) cur[p] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = cur[p];
        cur.reset(next);
      }
    }
  }
  reader.mark_overridden(display);
  return display;
}

/// Projects base-frame points into the camera at configuration q. Returns Ok, or the status of
/// the first point without an image (behind the camera, or coordinates too large), in *bad.
inline ProjectionStatus project_points(const ArmModel<double>& model,
                                       const VecX& q,
                                       const std::vector<Vec3>& points,
                                       VecX* s,
                                       VecX* z,
                                       Index* bad) {
  ArmData<double> data(model);
  forward_kinematics(model, q, data);
  const Pose cam_T_base = data.base_T_tip.inverse();
  s->resize(2 * static_cast<Index>(points.size()));
  z->resize(static_cast<Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 cam_p = cam_T_base * points[i];
    const Index k = static_cast<Index>(i);
    (*z)(k) = cam_p.z();
    Vec2 si;
    const ProjectionStatus st = project(cam_p, &si);
    if (st != ProjectionStatus::Ok) {
      *bad = k;
      return st;
    }
    s->segment<2>(2 * k) = si;
  }
  return ProjectionStatus::Ok;
}

/// Why a target point has no image, for a message: `at` names the configuration.
inline std::string no_image(ProjectionStatus st, double depth, const std::string& at) {
  if (st == ProjectionStatus::BehindCamera) {
    return "is not in front of the camera at " + at + " (depth " + Reader::format(depth) + " m)";
  }
  return std::string("has no image at ") + at + ": " + to_string(st) +
         " (are the coordinates too large?)";
}

/// Rotation of URDF roll-pitch-yaw angles: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Mat3 rpy_rotation(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

/// Reads one entry of `obstacles`.
inline Obstacle read_obstacle(const Reader& r,
                              const YAML::Node& n,
                              const std::string& path,
                              std::size_t index) {
  r.check_map(n, path, keys_of("obstacles[]"));
  std::string shape;
  for (const char* s : {"sphere", "box", "cylinder", "capsule"}) {
    if (n[s].IsDefined()) {
      if (!shape.empty()) {
        r.fail(child_path(path, s), n[s], "an obstacle has one shape; '" + shape + "' is set too");
      }
      shape = s;
    }
  }
  if (shape.empty()) {
    r.fail(path, n, "missing shape; expected one of the keys sphere, box, cylinder, capsule");
  }
  const std::string name = n["name"].IsDefined() ? r.string(n["name"], child_path(path, "name"))
                                                 : "obstacle_" + std::to_string(index);
  const std::string sp = child_path(path, shape);
  const YAML::Node s = n[shape];
  try {
    if (shape == "sphere") {
      r.check_map(s, sp, keys_of("obstacles[].sphere"));
      const Vec3 c = r.vec3(r.required(s, sp, "center"), child_path(sp, "center"));
      const double radius =
          s["radius"].IsDefined()
              ? r.number_in(s["radius"], child_path(sp, "radius"), is_non_negative,
                            ">= 0 m (0: the paper's point obstacle)")
              : 0.0;
      return Obstacle::sphere(c, radius, name);
    }
    r.check_map(s, sp, keys_of("obstacles[]." + shape));
    Pose pose = Pose::Identity();
    pose.translation() = r.vec3(r.required(s, sp, "center"), child_path(sp, "center"));
    if (s["rpy"].IsDefined()) pose.linear() = rpy_rotation(r.vec3(s["rpy"], child_path(sp, "rpy")));
    if (shape == "box") {
      const std::string hp = child_path(sp, "half_extents");
      const YAML::Node hn = r.required(s, sp, "half_extents");
      const Vec3 h = r.vec3(hn, hp);
      for (Index i = 0; i < 3; ++i) {
        if (!(h(i) > 0.0)) {
          r.fail(index_path(hp, static_cast<std::size_t>(i)), hn,
                 "value " + Reader::format(h(i)) + " is out of range; expected > 0 m");
        }
      }
      return Obstacle::box(pose, h, name);
    }
    const double radius =
        r.number_in(r.required(s, sp, "radius"), child_path(sp, "radius"), is_positive, "> 0 m");
    if (shape == "cylinder") {
      const double length =
          r.number_in(r.required(s, sp, "length"), child_path(sp, "length"), is_positive, "> 0 m");
      return Obstacle::cylinder(pose, radius, length, name);
    }
    const double length = r.number_in(r.required(s, sp, "length"), child_path(sp, "length"),
                                      is_non_negative, ">= 0 m");
    return Obstacle::capsule(pose, radius, length, name);
  } catch (const vpc::InvalidArgument& e) {
    r.fail(sp, s, strip_vpc_prefix(e.what()));
  }
}

/// Reads a joint vector written in `convention` for a model of `dof` joints; returns URDF values.
inline VecX read_joints(const Reader& r,
                        const YAML::Node& n,
                        const std::string& path,
                        Index dof,
                        JointConvention convention) {
  const VecX q = r.vector(n, path, dof);
  return convention == JointConvention::Pr2Paper ? VecX(paper_to_urdf(q)) : q;
}

/// Checks one arm's URDF joint vector against the model's limits.
inline void check_limits(const Reader& r,
                         const YAML::Node& n,
                         const std::string& path,
                         Index offset,
                         const ArmModel<double>& model,
                         const VecX& q_urdf,
                         JointConvention convention) {
  constexpr double kSlack = 1e-9;  // values printed as pi fractions land exactly on a limit.
  for (Index i = 0; i < model.dof(); ++i) {
    const double v = q_urdf(i);
    const double lo = model.lower_limits()(i), hi = model.upper_limits()(i);
    if (v < lo - kSlack || v > hi + kSlack) {
      std::string msg = "joint " + model.joint_name(i) + " = " + Reader::format(v) + " rad";
      if (convention == JointConvention::Pr2Paper) msg += " (URDF convention, after paper_to_urdf)";
      msg +=
          " is outside the model's limits [" + Reader::format(lo) + ", " + Reader::format(hi) + "]";
      r.fail(index_path(path, static_cast<std::size_t>(offset + i)), n, msg);
    }
  }
}

/// Reads the `controller` section into `c`.
inline void read_controller(const Reader& r, const YAML::Node& n, VpcOptions* c) {
  const std::string p = "controller";
  r.check_map(n, p, keys_of("controller"));
  if (n["model"].IsDefined()) {
    const std::string m =
        r.choice(n["model"], child_path(p, "model"), {"global", "local_euler", "local_rk4"});
    c->model = m == "global"        ? PredictionModel::Global
               : m == "local_euler" ? PredictionModel::LocalEuler
                                    : PredictionModel::LocalRK4;
  }
  if (n["depth"].IsDefined()) {
    c->depth = r.choice(n["depth"], child_path(p, "depth"), {"real", "desired"}) == "real"
                   ? DepthPolicy::Real
                   : DepthPolicy::Desired;
  }
  if (n["horizon"].IsDefined()) {
    c->horizon = static_cast<int>(
        r.integer(n["horizon"], child_path(p, "horizon"), 1, kMaxHorizon,
                  "the controller's matrices grow as horizon squared; the paper uses 5"));
  }
  r.optional_number(n, p, "dt", is_positive, "> 0 s", &c->dt);
  r.optional_number(n, p, "velocity_bound_first", is_positive, "> 0 rad/s",
                    &c->velocity_bound_first);
  r.optional_number(n, p, "velocity_bound_later", is_positive, "> 0 rad/s",
                    &c->velocity_bound_later);
  if (n["image_min"].IsDefined()) {
    c->image_min = r.vector(n["image_min"], child_path(p, "image_min"), 2);
  }
  if (n["image_max"].IsDefined()) {
    c->image_max = r.vector(n["image_max"], child_path(p, "image_max"), 2);
  }
  for (Index i = 0; i < 2; ++i) {
    if (!(c->image_min(i) < c->image_max(i))) {
      const std::string k = n["image_min"].IsDefined() ? "image_min" : "image_max";
      const std::string at = std::to_string(i);
      r.fail(index_path(child_path(p, k), static_cast<std::size_t>(i)), n[k],
             "image_min[" + at + "] = " + Reader::format(c->image_min(i)) +
                 " must be < image_max[" + at + "] = " + Reader::format(c->image_max(i)));
    }
  }
  r.optional_number(n, p, "d_min", is_non_negative, ">= 0 m", &c->d_min);
  r.optional_number(n, p, "terminal_tolerance", is_non_negative, ">= 0", &c->terminal_tolerance);
  r.optional_number(n, p, "link_radius", is_non_negative, ">= 0 m", &c->link_radius);
  r.optional_number(n, p, "input_weight", is_non_negative, ">= 0", &c->input_weight);
  r.optional_number(n, p, "input_rate_weight", is_non_negative, ">= 0", &c->input_rate_weight);
  if (n["constraints"].IsDefined()) {
    const YAML::Node k = n["constraints"];
    const std::string kp = child_path(p, "constraints");
    r.check_map(k, kp, keys_of("controller.constraints"));
    r.optional_bool(k, kp, "joint_limits", &c->joint_limits);
    r.optional_bool(k, kp, "image_bounds", &c->image_bounds);
    r.optional_bool(k, kp, "arm_distances", &c->arm_distances);
    r.optional_bool(k, kp, "obstacle_distances", &c->obstacle_distances);
    r.optional_bool(k, kp, "terminal", &c->terminal);
  }
}

/// Reads the `solver` section into `s` (vpc::SolverOptions in `s->solver`, and the controller's
/// own options).
inline void read_solver(const Reader& r, const YAML::Node& n, ControllerOptions* s) {
  const std::string p = "solver";
  r.check_map(n, p, keys_of("solver"));
  SolverOptions& o = s->solver;
  if (n["algorithm"].IsDefined()) {
    const std::string a =
        r.choice(n["algorithm"], child_path(p, "algorithm"), {"slsqp", "mma", "ccsaq"});
    o.algorithm = a == "slsqp" ? NLOPT_LD_SLSQP : a == "mma" ? NLOPT_LD_MMA : NLOPT_LD_CCSAQ;
  }
  r.optional_number(n, p, "max_time_s", is_positive, "> 0 s", &o.max_time_s);
  if (n["max_evaluations"].IsDefined()) {
    o.max_evaluations = static_cast<int>(
        r.integer(n["max_evaluations"], child_path(p, "max_evaluations"), 1, 100000000));
  }
  r.optional_number(n, p, "ftol_rel", is_non_negative, ">= 0", &o.ftol_rel);
  r.optional_number(n, p, "ftol_abs", is_non_negative, ">= 0", &o.ftol_abs);
  r.optional_number(n, p, "xtol_rel", is_non_negative, ">= 0", &o.xtol_rel);
  r.optional_number(n, p, "xtol_abs", is_non_negative, ">= 0", &o.xtol_abs);
  r.optional_number(n, p, "constraint_tolerance", is_non_negative, ">= 0", &o.constraint_tolerance);
  r.optional_number(n, p, "feasibility_tolerance", is_non_negative, ">= 0",
                    &s->feasibility_tolerance);
  r.optional_bool(n, p, "warm_start", &s->warm_start);
  r.optional_bool(n, p, "warm_start_unshifted", &s->warm_start_unshifted);
  r.optional_bool(n, p, "precondition", &s->precondition);
  r.optional_number(n, p, "precondition_regularization", is_positive, "> 0",
                    &s->precondition_regularization);
  r.optional_number(n, p, "precondition_damping", is_non_negative, ">= 0",
                    &s->precondition_damping);
  r.optional_bool(n, p, "screening", &s->screening);
  r.optional_number(n, p, "screening_margin", is_positive, "> 0", &s->screening_margin);
  r.optional_bool(n, p, "screening_box", &s->screening_box);
  r.optional_bool(n, p, "separate_arms", &s->separate_arms);
}

/// Reads the `simulation` section into `s`.
inline void read_simulation(const Reader& r, const YAML::Node& n, SimulationConfig* s) {
  const std::string p = "simulation";
  r.check_map(n, p, keys_of("simulation"));
  r.optional_number(n, p, "duration", is_positive, "> 0 s", &s->loop.duration);
  r.optional_number(n, p, "convergence_tolerance", is_non_negative, ">= 0",
                    &s->loop.convergence_tolerance);
  r.optional_bool(n, p, "stop_when_converged", &s->loop.stop_when_converged);
  r.optional_number(n, p, "feature_noise_std", is_non_negative, ">= 0", &s->feature_noise_std);
  if (n["seed"].IsDefined()) {
    // The simulator's std::mt19937 takes a 32-bit seed: a larger one would be truncated.
    s->seed =
        static_cast<std::uint64_t>(r.integer(n["seed"], child_path(p, "seed"), 0, 4294967295LL));
  }
}

/// @brief Collects what urdfdom reports through console_bridge while a UrdfLog is alive, instead
/// of letting it print several lines to the standard error: the reader puts the first error in
/// its one-line message and turns warnings into scenario warnings. One UrdfLog at a time (a
/// mutex serialises them); the handler it installs lives as long as the program.
class UrdfLog {
 public:
  UrdfLog() : lock_(mutex()) {
    sink().clear();
    previous_ = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&sink());
  }
  ~UrdfLog() { console_bridge::useOutputHandler(previous_); }
  UrdfLog(const UrdfLog&) = delete;
  UrdfLog& operator=(const UrdfLog&) = delete;

  /// The first error reported, on one line; empty if none.
  const std::string& first_error() const { return sink().error; }
  /// The warnings reported, one line each, without repeats.
  const std::vector<std::string>& warnings() const { return sink().warnings; }

 private:
  struct Sink : console_bridge::OutputHandler {
    std::string error;
    std::vector<std::string> warnings;
    void clear() {
      error.clear();
      warnings.clear();
    }
    void log(const std::string& text,
             console_bridge::LogLevel level,
             const char* /*filename*/,
             int /*line*/) override {
      std::string t = ScenarioError::one_line(text);
      const std::size_t b = t.find_first_not_of(' '), e = t.find_last_not_of(' ');
      t = b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
      if (t.empty()) return;
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
        if (error.empty()) error = t;
      } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN &&
                 std::find(warnings.begin(), warnings.end(), t) == warnings.end()) {
        warnings.push_back(t);
      }
    }
  };
  static Sink& sink() {
    static Sink s;
    return s;
  }
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }

  std::lock_guard<std::mutex> lock_;
  console_bridge::OutputHandler* previous_ = nullptr;
};

/// @brief Reads a whole file, at most `max_bytes` of it, into *text.
/// @param[in] regular_only  reject anything but a regular file (a pipe could block forever).
/// @return empty on success, else why the file cannot be read ("does not exist", ...).
inline std::string read_bounded_file(const std::string& path,
                                     std::size_t max_bytes,
                                     bool regular_only,
                                     std::string* text) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) {
    return ec && ec != std::errc::no_such_file_or_directory ? "cannot be read: " + ec.message()
                                                            : "does not exist";
  }
  if (fs::is_directory(st)) return "is a folder, not a file";
  if (regular_only && !fs::is_regular_file(st)) return "is not a regular file";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be opened (permissions?)";
  text->clear();
  std::vector<char> buf(std::size_t{1} << 16);
  for (;;) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    text->append(buf.data(), static_cast<std::size_t>(got));
    if (text->size() > max_bytes) {
      return "is larger than " + std::to_string(max_bytes >> 20) + " MiB, the limit";
    }
  }
  if (in.bad()) return "cannot be read (I/O error)";
  return std::string();
}

/// The model file: its absolute path and its text, checked to parse as a URDF robot.
struct ModelText {
  std::string path;
  std::string xml;
};

/// Resolves `model_file` relative to the reader's base folder (the scenario file's folder), reads
/// it and checks that urdfdom parses it; urdfdom's warnings go to *warnings.
inline ModelText read_model_file(const Reader& r,
                                 const YAML::Node& top,
                                 std::vector<std::string>* warnings) {
  namespace fs = std::filesystem;
  const YAML::Node n = r.required(top, "", "model_file");
  const std::string text = r.string(n, "model_file");
  if (text.empty()) r.fail("model_file", n, "empty path; expected the URDF file of the robot");
  const fs::path given = text;
  const fs::path resolved = given.is_absolute() ? given : fs::path(r.base_dir()) / given;
  ModelText model;
  const std::string why = read_bounded_file(resolved.string(), kMaxModelBytes, true, &model.xml);
  if (!why.empty()) {
    r.fail("model_file", n,
           "model file '" + resolved.string() + "' " + why +
               (given.is_absolute() ? std::string()
                                    : " (resolved relative to the scenario's directory)"));
  }
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(resolved, ec);
  model.path = (ec ? fs::absolute(resolved, ec) : canonical).string();
  if (model.path.empty()) model.path = resolved.string();
  UrdfLog log;
  if (!urdf::parseURDF(model.xml)) {
    r.fail("model_file", n,
           "model file '" + model.path + "' is not a valid URDF robot" +
               (log.first_error().empty() ? std::string() : ": " + log.first_error()));
  }
  for (const std::string& w : log.warnings()) warnings->push_back("model_file: " + w);
  return model;
}

/// Reads the links of arms[i] and builds its model (joint vectors and target come later).
inline ScenarioArm read_arm_links(const Reader& r,
                                  const YAML::Node& a,
                                  std::size_t i,
                                  const ModelText& model,
                                  const Scenario& sc) {
  const std::string p = index_path("arms", i);
  r.check_map(a, p, keys_of("arms[]"));
  ScenarioArm arm;
  arm.name = a["name"].IsDefined() ? r.string(a["name"], child_path(p, "name"))
                                   : "arm" + std::to_string(i);
  for (const ScenarioArm& other : sc.arms) {
    if (other.name == arm.name) {
      r.fail(child_path(p, "name"), a["name"], "duplicate arm name '" + arm.name + "'");
    }
  }
  arm.base_link = r.string(r.required(a, p, "base_link"), child_path(p, "base_link"));
  arm.camera_link = r.string(r.required(a, p, "camera_link"), child_path(p, "camera_link"));
  if (!sc.arms.empty() && arm.base_link != sc.arms.front().base_link) {
    r.fail(child_path(p, "base_link"), a["base_link"],
           "every arm must share the base frame F_b; arms[0].base_link is '" +
               sc.arms.front().base_link + "'");
  }
  try {
    UrdfLog log;  // the file parsed once already: nothing new to report.
    arm.model = std::make_shared<const ArmModel<double>>(
        parse_urdf_chain_string(model.xml, arm.base_link, arm.camera_link, model.path));
  } catch (const vpc::Error& e) {
    // Name the link the model rejects when the message says which one it is.
    const std::string why = strip_vpc_prefix(e.what());
    const char* key = why.find("base link") != std::string::npos  ? "base_link"
                      : why.find("tip link") != std::string::npos ? "camera_link"
                                                                  : nullptr;
    r.fail(key ? child_path(p, key) : p, key ? a[key] : a,
           "cannot build the chain " + arm.base_link + " -> " + arm.camera_link + ": " + why);
  }
  if (arm.model->dof() == 0) {
    r.fail(child_path(p, "camera_link"), a["camera_link"],
           "the chain " + arm.base_link + " -> " + arm.camera_link +
               " has no moving joint; an arm needs at least one");
  }
  if (sc.joint_convention == JointConvention::Pr2Paper && arm.model->dof() != kPr2ArmDof) {
    r.fail(child_path(p, "camera_link"), a["camera_link"],
           "joint_convention pr2_paper needs 7-joint PR2 arms; the chain " + arm.base_link +
               " -> " + arm.camera_link + " has " + std::to_string(arm.model->dof()));
  }
  return arm;
}

/// Reads `key` (q_init or q_star) of every arm: per arm, or stacked at the top level.
inline void read_joint_vectors(const Reader& r,
                               const YAML::Node& top,
                               const YAML::Node& arms,
                               const std::string& key,
                               Scenario* sc) {
  const bool is_init = key == "q_init";
  const YAML::Node stacked = top[key];
  VecX q_all;
  if (stacked.IsDefined()) {
    q_all = read_joints(r, stacked, key, sc->total_dof(), sc->joint_convention);
  }
  Index off = 0;
  for (std::size_t i = 0; i < sc->arms.size(); ++i) {
    ScenarioArm& arm = sc->arms[i];
    const Index n = arm.model->dof();
    const YAML::Node own = arms[i][key];
    const std::string p = child_path(index_path("arms", i), key);
    std::optional<VecX> q;
    if (own.IsDefined()) {
      if (stacked.IsDefined()) {
        r.fail(p, own, "given both here and at the top level '" + key + "'; keep one");
      }
      q = read_joints(r, own, p, n, sc->joint_convention);
      check_limits(r, own, p, 0, *arm.model, *q, sc->joint_convention);
    } else if (stacked.IsDefined()) {
      q = VecX(q_all.segment(off, n));
      check_limits(r, stacked, key, off, *arm.model, *q, sc->joint_convention);
    } else if (is_init) {
      r.fail(p, arms[i], "missing required key (give q_init here or at the top level)");
    }
    if (is_init) {
      arm.q_init = *q;
    } else {
      arm.q_star = q;
    }
    off += n;
  }
}

/// Reads the target of arms[i] (`a`), computes what its camera sees at q_init and adds warnings
/// for points outside the image bounds.
inline void read_target(const Reader& r,
                        const YAML::Node& a,
                        std::size_t i,
                        const VpcOptions& c,
                        ScenarioArm* arm,
                        std::vector<std::string>* warnings) {
  const std::string ap = index_path("arms", i);
  const std::string p = child_path(ap, "target");
  const YAML::Node t = r.required(a, ap, "target");
  r.check_map(t, p, keys_of("arms[].target"));
  ScenarioTarget& target = arm->target;
  const bool has_square = t["square"].IsDefined(), has_points = t["points"].IsDefined();
  if (has_square == has_points) {
    r.fail(p, t,
           has_square ? "give either 'square' or 'points', not both"
                      : "missing key; expected 'square' or 'points'");
  }
  if (has_square) {
    for (const char* k : {"s_star", "z_star"}) {
      if (t[k].IsDefined()) {
        r.fail(child_path(p, k), t[k], "not allowed with 'square' (computed from the square)");
      }
    }
    const std::string sp = child_path(p, "square");
    const YAML::Node s = t["square"];
    r.check_map(s, sp, keys_of("arms[].target.square"));
    target.kind = TargetKind::Square;
    target.side =
        r.number_in(r.required(s, sp, "side"), child_path(sp, "side"), is_positive, "> 0 m");
    target.depth =
        r.number_in(r.required(s, sp, "depth"), child_path(sp, "depth"), is_positive, "> 0 m");
    if (!arm->q_star) {
      r.fail(child_path(ap, "q_star"), a,
             "missing required key: a square target is built at q_star (give it here or at the "
             "top level)");
    }
    ArmData<double> data(*arm->model);
    forward_kinematics(*arm->model, *arm->q_star, data);
    // A tiny depth or a huge side leaves the corners without a finite image.
    const std::string no_finite_image = "the square of side " + Reader::format(target.side) +
                                        " m at depth " + Reader::format(target.depth) +
                                        " m has no finite image (depth too small for the side)";
    try {
      const SquareTarget sq = square_target(data.base_T_tip, target.depth, target.side);
      target.points = sq.base_points;
      target.s_star = sq.s_star;
      target.z_star = sq.z_star;
    } catch (const vpc::Error&) {
      r.fail(sp, s, no_finite_image);
    }
    if (!target.s_star.allFinite() || !target.z_star.allFinite()) r.fail(sp, s, no_finite_image);
  } else {
    target.kind = TargetKind::Points;
    const std::string pp = child_path(p, "points");
    const YAML::Node pts = t["points"];
    if (!pts.IsSequence() || pts.size() == 0) {
      r.fail(pp, pts,
             std::string("expected a non-empty list of [x, y, z] points, got ") +
                 (pts.IsSequence() ? "an empty list" : node_kind(pts)));
    }
    if (pts.size() > kMaxTargetPoints) {
      r.fail(pp, pts,
             std::to_string(pts.size()) + " points; a target has at most " +
                 std::to_string(kMaxTargetPoints));
    }
    for (std::size_t k = 0; k < pts.size(); ++k) {
      target.points.push_back(r.vec3(pts[k], index_path(pp, k)));
    }
    const Index np = static_cast<Index>(target.points.size());
    VecX s_q, z_q;
    if (arm->q_star) {
      Index bad = -1;
      const ProjectionStatus st =
          project_points(*arm->model, *arm->q_star, target.points, &s_q, &z_q, &bad);
      if (st != ProjectionStatus::Ok) {
        r.fail(index_path(pp, static_cast<std::size_t>(bad)), pts,
               "point " + no_image(st, z_q(bad), "q_star"));
      }
    }
    if (t["s_star"].IsDefined()) {
      target.s_star = r.vector(t["s_star"], child_path(p, "s_star"), 2 * np);
    } else if (arm->q_star) {
      target.s_star = s_q;
    } else {
      r.fail(child_path(p, "s_star"), t, "missing required key (or give q_star to compute it)");
    }
    if (t["z_star"].IsDefined()) {
      target.z_star = r.vector(t["z_star"], child_path(p, "z_star"), np);
      for (Index k = 0; k < np; ++k) {
        if (!(target.z_star(k) > 0.0)) {
          r.fail(index_path(child_path(p, "z_star"), static_cast<std::size_t>(k)), t["z_star"],
                 "value " + Reader::format(target.z_star(k)) +
                     " is out of range; expected a depth > 0 m");
        }
      }
    } else if (arm->q_star) {
      target.z_star = z_q;
    } else {
      r.fail(child_path(p, "z_star"), t, "missing required key (or give q_star to compute it)");
    }
  }
  // What the camera sees at q_init: every point must be in front of it.
  Index bad = -1;
  const ProjectionStatus st =
      project_points(*arm->model, arm->q_init, target.points, &arm->s_init, &arm->z_init, &bad);
  if (st != ProjectionStatus::Ok) {
    r.fail(p, t,
           "target point " + std::to_string(bad) + " " + no_image(st, arm->z_init(bad), "q_init"));
  }
  for (Index k = 0; k < arm->s_init.size(); ++k) {
    const double v = arm->s_init(k), d = target.s_star(k);
    if (v < c.image_min(k % 2) || v > c.image_max(k % 2)) {
      warnings->push_back(arm->name + ": target point " + std::to_string(k / 2) +
                          " is outside the image bounds at q_init (" + (k % 2 ? "Y" : "X") + " = " +
                          Reader::format(v) + ")");
    }
    if (d < c.image_min(k % 2) || d > c.image_max(k % 2)) {
      warnings->push_back(arm->name + ": desired feature " + std::to_string(k) +
                          " is outside the image bounds (" + Reader::format(d) + ")");
    }
  }
}

/// Rejects a scenario whose controller would exceed kMaxControllerBytes.
inline void check_controller_size(const Reader& r, const YAML::Node& top, const Scenario& sc) {
  ControllerSize size;
  try {
    size = controller_size(sc);
  } catch (const vpc::Error& e) {
    r.fail(
        "obstacles", lookup(top, "obstacles"),
        "cannot build the distance pairs of the arms and obstacles: " + strip_vpc_prefix(e.what()));
  }
  if (size.bytes > kMaxControllerBytes) {
    const auto mb = [](double b) { return std::to_string(static_cast<long long>(b / 1048576.0)); };
    r.fail("controller.horizon", lookup(lookup(top, "controller"), "horizon"),
           "the controller would need about " + mb(size.bytes) + " MB of dense matrices (" +
               std::to_string(size.rows) + " constraint rows x " + std::to_string(size.variables) +
               " variables at horizon " + std::to_string(sc.controller.horizon) +
               "); the limit is " + mb(kMaxControllerBytes) +
               " MB: lower the horizon, or use fewer target points, obstacles or arms");
  }
}

/// Resolves a parsed (and overridden) tree.
inline Scenario resolve(const Reader& r, const YAML::Node& top, Scenario sc) {
  if (!top.IsDefined() || top.IsNull()) {
    r.fail("", top,
           "the file holds no YAML mapping (empty, or only comments); expected a mapping with at "
           "least the keys model_file, arms and q_init");
  }
  if (!top.IsMap()) {
    r.fail("", top,
           std::string("expected a mapping of the scenario's keys (model_file, arms, ...), got ") +
               (top.IsScalar() ? "the scalar " + scalar_text(top) : node_kind(top)));
  }
  r.check_map(top, "", keys_of(""));
  sc.name = top["name"].IsDefined() ? r.string(top["name"], "name")
                                    : std::filesystem::path(r.file()).stem().string();
  if (top["description"].IsDefined()) sc.description = r.string(top["description"], "description");
  r.optional_bool(top, "", "model_comparison", &sc.model_comparison);
  const ModelText model = read_model_file(r, top, &sc.warnings);
  sc.model_file = model.path;
  if (top["joint_convention"].IsDefined()) {
    sc.joint_convention =
        r.choice(top["joint_convention"], "joint_convention", {"urdf", "pr2_paper"}) == "pr2_paper"
            ? JointConvention::Pr2Paper
            : JointConvention::Urdf;
  }
  if (top["controller"].IsDefined()) read_controller(r, top["controller"], &sc.controller);
  if (top["solver"].IsDefined()) read_solver(r, top["solver"], &sc.solver);
  if (top["simulation"].IsDefined()) read_simulation(r, top["simulation"], &sc.simulation);
  // Blame the key that is set (simulation.duration, else controller.dt), never a missing section.
  const YAML::Node duration_node = lookup(lookup(top, "simulation"), "duration");
  const YAML::Node dt_node = lookup(lookup(top, "controller"), "dt");
  const bool blame_dt = !duration_node.IsDefined() && dt_node.IsDefined();
  const std::string duration_text =
      "duration " + Reader::format(sc.simulation.loop.duration) + " s" +
      (duration_node.IsDefined() ? std::string() : std::string(" (the default)"));
  if (sc.simulation.loop.duration < sc.controller.dt) {
    r.fail(blame_dt ? "controller.dt" : "simulation.duration", blame_dt ? dt_node : duration_node,
           duration_text + " is shorter than one period controller.dt = " +
               Reader::format(sc.controller.dt) + " s");
  }
  // Counted as run_closed_loop() counts them.
  const double periods = std::ceil(sc.simulation.loop.duration / sc.controller.dt - 1e-9);
  if (!(periods <= kMaxPeriods)) {
    r.fail(blame_dt ? "controller.dt" : "simulation.duration", blame_dt ? dt_node : duration_node,
           duration_text + " is " + Reader::format(periods) +
               " periods of controller.dt = " + Reader::format(sc.controller.dt) +
               " s; a run has at most " + Reader::format(kMaxPeriods));
  }

  // Arms: links and models first, so that the joint vectors can be sized and checked.
  const YAML::Node arms = r.required(top, "", "arms");
  if (!arms.IsSequence() || arms.size() == 0) {
    r.fail("arms", arms,
           std::string("expected a non-empty list of arms, got ") +
               (arms.IsSequence() ? "an empty list" : node_kind(arms)));
  }
  if (arms.size() > kMaxArms) {
    r.fail(
        "arms", arms,
        std::to_string(arms.size()) + " arms; a scenario has at most " + std::to_string(kMaxArms));
  }
  for (std::size_t i = 0; i < arms.size(); ++i) {
    sc.arms.push_back(read_arm_links(r, arms[i], i, model, sc));
  }
  read_joint_vectors(r, top, arms, "q_init", &sc);
  read_joint_vectors(r, top, arms, "q_star", &sc);
  for (std::size_t i = 0; i < arms.size(); ++i) {
    read_target(r, arms[i], i, sc.controller, &sc.arms[i], &sc.warnings);
  }

  if (top["obstacles"].IsDefined()) {
    const YAML::Node n = top["obstacles"];
    if (!n.IsSequence() && !n.IsNull()) {
      r.fail("obstacles", n, std::string("expected a list of obstacles, got ") + node_kind(n));
    }
    if (n.IsSequence() && n.size() > kMaxObstacles) {
      r.fail("obstacles", n,
             std::to_string(n.size()) + " obstacles; a scenario has at most " +
                 std::to_string(kMaxObstacles));
    }
    for (std::size_t i = 0; n.IsSequence() && i < n.size(); ++i) {
      sc.obstacles.push_back(read_obstacle(r, n[i], index_path("obstacles", i), i));
    }
  }
  check_controller_size(r, top, sc);
  return sc;
}

}  // namespace detail

namespace detail {

/// Records where each YAML document starts, and nothing else.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> marks;

  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&,
                const std::string&,
                YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&,
                       const std::string&,
                       YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&,
                  const std::string&,
                  YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// @brief Parses the one YAML document of `text`.
/// Not YAML::LoadAll(): on a document that starts with a token it cannot use (a lone ',')
/// yaml-cpp 0.7 makes no progress and LoadAll() loops for ever, adding empty documents. So the
/// first two documents are scanned with a parser, a second start at the same place is a syntax
/// error, and only then is the text loaded.
/// @throws ScenarioError for more than one document or a stuck parser; YAML::ParserException.
inline YAML::Node load_one_document(const std::string& text, const std::string& name) {
  {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    while (starts.marks.size() < 2 && parser.HandleNextDocument(starts)) {
    }
    if (starts.marks.size() == 2) {
      const YAML::Mark& m = starts.marks[1];
      if (m.pos == starts.marks[0].pos) {
        const std::size_t at = static_cast<std::size_t>(std::max(m.pos, 0));
        throw ScenarioError::syntax(name, m.line + 1, m.column + 1,
                                    at < text.size()
                                        ? "unexpected " + quote_text(text.substr(at, 1))
                                        : std::string("unexpected token"));
      }
      throw ScenarioError(name, "",
                          "the file holds several YAML documents (a second one starts at line " +
                              std::to_string(m.line + 1) + "); a scenario is one");
    }
  }
  return YAML::Load(text);
}

}  // namespace detail

/// @brief Reads, checks and resolves a scenario held in memory: what load_scenario() does after
/// reading the file. Entry point of the parser's fuzz target too.
/// @param[in] text       the YAML text, at most kMaxScenarioBytes.
/// @param[in] name       the scenario's name in messages (load_scenario() passes the file's path);
///                       its stem is the default `name`, and Scenario::source_file is set to it.
/// @param[in] base_dir   the folder a relative `model_file` is resolved against (the file's
///                       folder, for load_scenario()); "" is the current folder.
/// @param[in] overrides  as for load_scenario().
/// @return the fully resolved scenario.
/// @throws ScenarioError for every problem (one line naming `name`, the key path and the
///         problem); no other exception escapes. It only parses and checks: it never runs a
///         simulation, and the size limits (kMaxHorizon, ...) bound what it reads and builds.
inline Scenario load_scenario_string(const std::string& text,
                                     const std::string& name,
                                     const std::string& base_dir,
                                     const std::vector<std::string>& overrides = {}) {
  detail::Reader r(name, base_dir);
  try {
    if (text.size() > kMaxScenarioBytes) {
      throw ScenarioError(name, "",
                          "the file is " + std::to_string(text.size()) +
                              " bytes; a scenario file is at most " +
                              std::to_string(kMaxScenarioBytes) + " bytes (1 MiB)");
    }
    YAML::Node root;
    try {
      root = detail::load_one_document(text, name);
    } catch (const YAML::DeepRecursion& e) {
      throw ScenarioError::syntax(
          name, e.mark.line + 1, e.mark.column + 1,
          "the document is nested more than " + std::to_string(e.depth() - 1) + " levels deep");
    } catch (const YAML::ParserException& e) {
      throw ScenarioError::syntax(name, e.mark.line + 1, e.mark.column + 1, e.msg);
    }
    Scenario sc;
    sc.source_file = name;
    for (const std::string& o : overrides) {
      detail::apply_override(r, root, o);
      sc.overrides.push_back(o);
    }
    const YAML::Node& top = root;  // const from here on: reading never inserts keys.
    return detail::resolve(r, top, std::move(sc));
  } catch (const ScenarioError&) {
    throw;
  } catch (const vpc::Error& e) {
    throw ScenarioError::internal(name, detail::strip_vpc_prefix(e.what()));
  } catch (const std::exception& e) {
    throw ScenarioError::internal(name, e.what());
  } catch (...) {
    throw ScenarioError::internal(name, "unknown exception");
  }
}

/// @brief Reads, checks and resolves a scenario file.
/// @param[in] path       the YAML file (at most kMaxScenarioBytes); a relative `model_file` in it
///                       is resolved against its folder.
/// @param[in] overrides  `key.path=value` strings (vpc_run's `--set`), applied to the YAML tree
///                       before it is resolved; the value is read as YAML (`3`, `[1, 2]`, `pi/8`).
///                       List entries are addressed as `arms[0].q_init` or `arms.0.q_init`.
/// @return the fully resolved scenario.
/// @throws ScenarioError for every problem (one line naming the file, the key path and the
///         problem); no other exception escapes.
inline Scenario load_scenario(const std::string& path,
                              const std::vector<std::string>& overrides = {}) {
  std::string text;
  std::string why;
  try {
    why = detail::read_bounded_file(path, kMaxScenarioBytes, false, &text);
  } catch (const std::exception& e) {
    throw ScenarioError::internal(path, e.what());
  }
  if (!why.empty()) throw ScenarioError(path, "", "the scenario file " + why);
  return load_scenario_string(text, path, std::filesystem::path(path).parent_path().string(),
                              overrides);
}

// ------------------------------------------------------------------------------------------------
// JSON
// ------------------------------------------------------------------------------------------------

namespace detail {

/// A minimal streaming JSON writer: objects are indented, arrays of numbers stay on one line.
class JsonWriter {
 public:
  std::string str() const { return out_ + "\n"; }

  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array(bool inline_items = false) {
    open('[');
    inline_.back() = inline_items;
  }
  void end_array() { close(']'); }
  void key(const std::string& k) {
    separator();
    out_ += quote(k) + ": ";
    after_key_ = true;
  }
  void value(double v) { raw(number(v)); }
  void value(long long v) { raw(std::to_string(v)); }
  void value(int v) { raw(std::to_string(v)); }
  void value(std::uint64_t v) { raw(std::to_string(v)); }
  void value(bool v) { raw(v ? "true" : "false"); }
  void value(const std::string& v) { raw(quote(v)); }
  void value(const char* v) { raw(quote(v)); }
  /// key(k) then value(v): one member of an object.
  template <typename T>
  void member(const std::string& k, const T& v) {
    key(k);
    value(v);
  }
  void null() { raw("null"); }
  void vector(const VecX& v) {
    begin_array(true);
    for (Index i = 0; i < v.size(); ++i) value(v(i));
    end_array();
  }
  template <typename Derived>
  void vec(const Eigen::MatrixBase<Derived>& v) {
    begin_array(true);
    for (Index i = 0; i < v.size(); ++i) value(static_cast<double>(v(i)));
    end_array();
  }
  void strings(const std::vector<std::string>& v) {
    begin_array(true);
    for (const std::string& s : v) value(s);
    end_array();
  }

  /// JSON number: shortest form that reads back exactly; null for inf/NaN (no JSON literal).
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    return Reader::format(v);
  }
  static std::string quote(const std::string& s) {
    std::string o = "\"";
    for (const char ch : s) {
      const unsigned char c = static_cast<unsigned char>(ch);
      switch (ch) {
        case '"':
          o += "\\\"";
          break;
        case '\\':
          o += "\\\\";
          break;
        case '\n':
          o += "\\n";
          break;
        case '\r':
          o += "\\r";
          break;
        case '\t':
          o += "\\t";
          break;
        case '\b':
          o += "\\b";
          break;
        case '\f':
          o += "\\f";
          break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
            o += buf;
          } else {
            o += ch;
          }
      }
    }
    return o + "\"";
  }

 private:
  void separator() {
    if (first_.empty()) return;
    if (!first_.back()) out_ += ",";
    first_.back() = false;
    if (inline_.back()) {
      if (out_.back() == ',') out_ += " ";
    } else {
      newline();
    }
  }
  void newline() { out_ += "\n" + std::string(2 * first_.size(), ' '); }
  void raw(const std::string& text) {
    if (!after_key_) separator();
    after_key_ = false;
    out_ += text;
  }
  void open(char c) {
    if (!after_key_) separator();
    after_key_ = false;
    out_ += c;
    first_.push_back(true);
    inline_.push_back(!inline_.empty() && inline_.back());
  }
  void close(char c) {
    const bool empty = first_.back();
    const bool was_inline = inline_.back();
    first_.pop_back();
    inline_.pop_back();
    if (!empty && !was_inline) newline();
    out_ += c;
  }

  std::string out_;
  std::vector<bool> first_, inline_;
  bool after_key_ = false;
};

}  // namespace detail

/// @brief The fully resolved scenario as JSON (vpc_run writes it as scenario.json): every target
/// point in F_b, desired and initial features, obstacles, joint names and limits in the URDF
/// convention from the model, camera links and every option. Infinite limits (continuous joints)
/// are written as null. Doubles are written in the shortest form that reads back exactly.
inline std::string to_json(const Scenario& sc) {
  detail::JsonWriter w;
  w.begin_object();
  w.member("name", sc.name);
  w.member("description", sc.description);
  w.member("source_file", sc.source_file);
  w.member("model_file", sc.model_file);
  w.member("joint_convention", to_string(sc.joint_convention));
  w.member("model_comparison", sc.model_comparison);
  w.member("total_dof", static_cast<long long>(sc.total_dof()));

  w.key("arms");
  w.begin_array();
  for (const ScenarioArm& a : sc.arms) {
    const ArmModel<double>& m = *a.model;
    w.begin_object();
    w.member("name", a.name);
    w.member("base_link", a.base_link);
    w.member("camera_link", a.camera_link);
    w.member("dof", static_cast<long long>(m.dof()));
    w.key("joint_names");
    std::vector<std::string> names;
    for (Index i = 0; i < m.dof(); ++i) names.push_back(m.joint_name(i));
    w.strings(names);
    w.key("lower_limits");
    w.vector(m.lower_limits());
    w.key("upper_limits");
    w.vector(m.upper_limits());
    w.key("velocity_limits");
    w.vector(m.velocity_limits());
    w.key("q_init");
    w.vector(a.q_init);
    w.key("q_star");
    if (a.q_star) {
      w.vector(*a.q_star);
    } else {
      w.null();
    }
    if (sc.joint_convention == JointConvention::Pr2Paper) {
      w.key("q_init_paper");
      w.vector(urdf_to_paper(a.q_init));
      w.key("q_star_paper");
      if (a.q_star) {
        w.vector(urdf_to_paper(*a.q_star));
      } else {
        w.null();
      }
    }
    w.key("target");
    w.begin_object();
    w.member("kind", a.target.kind == TargetKind::Square ? "square" : "points");
    if (a.target.kind == TargetKind::Square) {
      w.member("side", a.target.side);
      w.member("depth", a.target.depth);
    }
    w.key("points");
    w.begin_array();
    for (const Vec3& p : a.target.points) w.vec(p);
    w.end_array();
    w.key("s_star");
    w.vector(a.target.s_star);
    w.key("z_star");
    w.vector(a.target.z_star);
    w.end_object();
    w.key("s_init");
    w.vector(a.s_init);
    w.key("z_init");
    w.vector(a.z_init);
    w.end_object();
  }
  w.end_array();

  w.key("obstacles");
  w.begin_array();
  for (const Obstacle& o : sc.obstacles) {
    w.begin_object();
    w.member("name", o.name);
    w.member("shape", to_string(o.shape));
    w.key("center");
    w.vec(o.base_T_obstacle.translation());
    w.key("rotation");
    w.begin_array();
    for (Index r = 0; r < 3; ++r) w.vec(o.base_T_obstacle.linear().row(r));
    w.end_array();
    w.member("radius", o.radius);
    w.key("half_extents");
    w.vec(o.half_extents);
    w.member("length", o.length);
    w.end_object();
  }
  w.end_array();

  const VpcOptions& c = sc.controller;
  w.key("controller");
  w.begin_object();
  w.key("model");
  w.value(c.model == PredictionModel::Global       ? "global"
          : c.model == PredictionModel::LocalEuler ? "local_euler"
                                                   : "local_rk4");
  w.member("depth", c.depth == DepthPolicy::Real ? "real" : "desired");
  w.member("horizon", c.horizon);
  w.member("dt", c.dt);
  w.member("velocity_bound_first", c.velocity_bound_first);
  w.member("velocity_bound_later", c.velocity_bound_later);
  w.key("image_min");
  w.vec(c.image_min);
  w.key("image_max");
  w.vec(c.image_max);
  w.member("d_min", c.d_min);
  w.member("terminal_tolerance", c.terminal_tolerance);
  w.member("link_radius", c.link_radius);
  w.member("input_weight", c.input_weight);
  w.member("input_rate_weight", c.input_rate_weight);
  w.key("constraints");
  w.begin_object();
  w.member("joint_limits", c.joint_limits);
  w.member("image_bounds", c.image_bounds);
  w.member("arm_distances", c.arm_distances);
  w.member("obstacle_distances", c.obstacle_distances);
  w.member("terminal", c.terminal);
  w.end_object();
  w.end_object();

  const SolverOptions& o = sc.solver.solver;
  w.key("solver");
  w.begin_object();
  w.member("algorithm", algorithm_name(o.algorithm));
  w.member("max_time_s", o.max_time_s);
  w.member("max_evaluations", o.max_evaluations);
  w.member("ftol_rel", o.ftol_rel);
  w.member("ftol_abs", o.ftol_abs);
  w.member("xtol_rel", o.xtol_rel);
  w.member("xtol_abs", o.xtol_abs);
  w.member("constraint_tolerance", o.constraint_tolerance);
  w.member("feasibility_tolerance", sc.solver.feasibility_tolerance);
  w.member("warm_start", sc.solver.warm_start);
  w.member("warm_start_unshifted", sc.solver.warm_start_unshifted);
  w.member("precondition", sc.solver.precondition);
  w.member("precondition_regularization", sc.solver.precondition_regularization);
  w.member("precondition_damping", sc.solver.precondition_damping);
  w.member("screening", sc.solver.screening);
  w.member("screening_margin", sc.solver.screening_margin);
  w.member("screening_box", sc.solver.screening_box);
  w.member("separate_arms", sc.solver.separate_arms);
  w.end_object();

  const SimulationConfig& sim = sc.simulation;
  w.key("simulation");
  w.begin_object();
  w.member("duration", sim.loop.duration);
  w.member("convergence_tolerance", sim.loop.convergence_tolerance);
  w.member("stop_when_converged", sim.loop.stop_when_converged);
  w.member("feature_noise_std", sim.feature_noise_std);
  w.member("seed", sim.seed);
  w.end_object();

  w.key("overrides");
  w.strings(sc.overrides);
  w.key("warnings");
  w.strings(sc.warnings);
  w.end_object();
  return w.str();
}

}  // namespace vpc::app
