#include "scenario_overrides.hpp"

#include <algorithm>
#include <cctype>

#include "scenario_error.hpp"
#include "yaml_reader.hpp"

namespace vpc::app::detail {

namespace {

bool is_index(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char d) { return std::isdigit(d); });
}

}  // namespace

std::vector<std::string> split_key_path(const std::string& path) {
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

std::string apply_override(const std::string& file, YAML::Node& root, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(file, "--set '" + text + "'", "expected key.path=value");
  }
  std::string key = text.substr(0, eq);
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
  const std::string value_text = text.substr(eq + 1);
  const std::vector<std::string> parts = split_key_path(key);
  if (parts.empty()) {
    throw ScenarioError(file, "--set '" + text + "'",
                        "malformed key path '" + key +
                            "'; expected e.g. controller.horizon or "
                            "arms[0].q_init");
  }
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file, key, "--set value '" + value_text + "' is not valid YAML: " + e.msg);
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
        throw ScenarioError(file, display,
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
        throw ScenarioError(file, display.empty() ? "(root)" : display,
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
  return display;
}

}  // namespace vpc::app::detail
