#include "yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "expression.hpp"
#include "options.hpp"
#include "report_format.hpp"
#include "scenario_error.hpp"

namespace vpc::app::detail {

namespace {

/// A YAML spelling of infinity or NaN (`.inf`, `-.Inf`, `.nan`, `nan`, `infinity`, ...).
bool is_non_finite_literal(std::string s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s == ".inf" || s == ".nan" || s == "inf" || s == "nan" || s == "infinity";
}

/// A bare word (`five`, `true`, `fast`) that is not the expression `pi`.
bool is_word(const std::string& s) {
  if (s.empty() || s == "pi" || s == "PI") return false;
  if (!std::isalpha(static_cast<unsigned char>(s[0])) && s[0] != '_') return false;
  return std::all_of(s.begin(), s.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

}  // namespace

const std::vector<std::pair<std::string, std::vector<std::string>>>& section_keys() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> sections = {
      {"",
       {"name", "description", "model_file", "packages", "joint_convention", "arms", "q_init",
        "q_star", "obstacles", "clearances", "preset", "controller", "solver", "simulation",
        "model_comparison"}},
      {"controller", controller_keys()},
      {"controller.constraints", constraint_keys()},
      {"solver", solver_keys()},
      {"simulation", simulation_keys()},
      {"arms[]",
       {"name", "model_file", "base_link", "camera_link", "camera_axes", "base_pose", "srdf",
        "q_init", "q_star", "target", "targets"}},
      {"arms[].base_pose", {"xyz", "rpy"}},
      {"arms[].target", {"square", "points", "s_star", "z_star"}},
      {"arms[].targets[]", {"square", "points", "s_star", "z_star", "q_star"}},
      {"arms[].target.square", {"side", "depth"}},
      {"obstacles[]", {"name", "sphere", "box", "cylinder", "capsule"}},
      {"obstacles[].sphere", {"center", "radius"}},
      {"obstacles[].box", {"center", "rpy", "half_extents"}},
      {"obstacles[].cylinder", {"center", "rpy", "radius", "length"}},
      {"obstacles[].capsule", {"center", "rpy", "radius", "length"}},
      {"clearances[]", {"arm", "link", "with", "obstacle", "d_min", "exclude"}},
      {"clearances[].with", {"arm", "link"}},
  };
  return sections;
}

const std::vector<std::string>& keys_of(const std::string& section) {
  for (const auto& s : section_keys()) {
    if (s.first == section) return s.second;
  }
  throw std::logic_error("scenario reader: no section '" + section + "'");
}

std::string sections_with(const std::string& key, const std::vector<std::string>& allowed) {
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

std::string strip_vpc_prefix(const std::string& m) {
  if (m.rfind("[vpc] ", 0) != 0) return m;
  const std::size_t colon = m.find(": ", 6);
  return colon == std::string::npos ? m : m.substr(colon + 2);
}

std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

const char* node_kind(const YAML::Node& n) {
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

std::string quote_text(const std::string& text) {
  constexpr std::size_t kMax = 60;
  return "'" + (text.size() <= kMax ? text : text.substr(0, kMax - 3) + "...") + "'";
}

std::string scalar_text(const YAML::Node& n) {
  return n.IsScalar() ? quote_text(n.Scalar()) : std::string(node_kind(n));
}

YAML::Node lookup(const YAML::Node& map, const std::string& key) {
  if (!map.IsDefined() || !map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node v = map[key];
  return v.IsDefined() ? v : YAML::Node(YAML::NodeType::Undefined);
}

bool is_positive(double v) { return v > 0.0; }
bool is_non_negative(double v) { return v >= 0.0; }

// --- Reader --------------------------------------------------------------------------------------

void Reader::fail(const std::string& path,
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

void Reader::check_map(const YAML::Node& n,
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

YAML::Node Reader::required(const YAML::Node& map,
                            const std::string& path,
                            const std::string& key) const {
  const YAML::Node v = map[key];
  if (!v.IsDefined()) fail(child_path(path, key), map, "missing required key");
  return v;
}

double Reader::number(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) fail(path, n, std::string("expected a number, got ") + node_kind(n));
  const std::string& text = n.Scalar();
  if (is_non_finite_literal(text)) {
    fail(path, n, "expected a finite number, got " + quote_text(text));
  }
  if (is_word(text)) {
    fail(path, n,
         "expected a number (or an expression such as 3*pi/8), got the string " + quote_text(text));
  }
  try {
    return evaluate_expression(text);
  } catch (const ExpressionError& e) {
    fail(path, n, e.what());
  }
}

double Reader::number_in(const YAML::Node& n,
                         const std::string& path,
                         Range ok,
                         const std::string& range) const {
  const double v = number(n, path);
  if (!ok(v)) fail(path, n, "value " + format_exact(v) + " is out of range; expected " + range);
  return v;
}

double Reader::number_or(const YAML::Node& map,
                         const std::string& path,
                         const std::string& key,
                         double fallback,
                         Range ok,
                         const std::string& range) const {
  return map[key].IsDefined() ? number_in(map[key], child_path(path, key), ok, range) : fallback;
}

bool Reader::boolean_or(const YAML::Node& map,
                        const std::string& path,
                        const std::string& key,
                        bool fallback) const {
  return map[key].IsDefined() ? boolean(map[key], child_path(path, key)) : fallback;
}

long long Reader::integer(const YAML::Node& n,
                          const std::string& path,
                          long long lo,
                          long long hi,
                          const std::string& why_max) const {
  const double v = number(n, path);
  if (v != std::floor(v)) fail(path, n, "expected an integer, got " + scalar_text(n));
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    fail(path, n,
         "value " + format_exact(v) + " is out of range; expected " + std::to_string(lo) + " .. " +
             std::to_string(hi) +
             (v > static_cast<double>(hi) && !why_max.empty() ? " (" + why_max + ")" : ""));
  }
  return static_cast<long long>(v);
}

bool Reader::boolean(const YAML::Node& n, const std::string& path) const {
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  fail(path, n, "expected true or false, got " + scalar_text(n));
}

std::string Reader::string(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) fail(path, n, std::string("expected a string, got ") + node_kind(n));
  return n.Scalar();
}

std::string Reader::choice(const YAML::Node& n,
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

VecX Reader::vector(const YAML::Node& n, const std::string& path, Index size) const {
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

}  // namespace vpc::app::detail
