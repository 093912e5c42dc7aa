/// @file
/// @brief ScenarioError: every problem of a scenario file, as one line
/// `<file>: <key.path>: <problem>`.
#pragma once

#include <string>

#include <vpc/core/error.hpp>

namespace vpc::app {

/// @brief A malformed scenario. what() is one line: `<file>: <key.path>: <problem>`, or
/// `<file>:<line>:<col>: YAML syntax error: <msg>` for a file that is not valid YAML.
class ScenarioError : public vpc::Error {
 public:
  /// @param[in] file      the scenario file, as given to load_scenario().
  /// @param[in] key_path  dotted path of the offending key (`controller.horizon`,
  ///                      `arms[0].q_init[3]`); empty for problems of the whole file.
  /// @param[in] problem   what is wrong; newlines are replaced by spaces.
  ScenarioError(const std::string& file, const std::string& key_path, const std::string& problem);

  /// @brief A failure that no check of the reader anticipated (an exception of a library the
  /// reader did not catch where it happened). Still one line naming the file, but without a key
  /// path: is_internal() is true, and the parser's fuzz target reports it as a finding.
  static ScenarioError internal(const std::string& file, const std::string& what);

  /// A YAML syntax error at 1-based line and column.
  static ScenarioError syntax(const std::string& file,
                              int line,
                              int column,
                              const std::string& message);

  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }
  /// True for an unanticipated failure (see internal()); false for every diagnosed problem.
  bool is_internal() const { return internal_; }

  /// Replaces every line break, tab and other control character by a space, so that the message
  /// is one line and a hostile file cannot send terminal escape sequences.
  static std::string one_line(std::string s);

 private:
  ScenarioError(const std::string& file, int line, int column, const std::string& message);

  std::string file_, key_path_, problem_;
  bool internal_ = false;
};

}  // namespace vpc::app
