#include "scenario_error.hpp"

namespace vpc::app {

namespace {

std::string compose(const std::string& file,
                    const std::string& key_path,
                    const std::string& problem) {
  return ScenarioError::one_line(file + ": " +
                                 (key_path.empty() ? std::string() : key_path + ": ") + problem);
}

}  // namespace

ScenarioError::ScenarioError(const std::string& file,
                             const std::string& key_path,
                             const std::string& problem)
    : vpc::Error(compose(file, key_path, problem)),
      file_(file),
      key_path_(key_path),
      problem_(one_line(problem)) {}

ScenarioError::ScenarioError(const std::string& file,
                             int line,
                             int column,
                             const std::string& message)
    : vpc::Error(one_line(file + ":" + std::to_string(line) + ":" + std::to_string(column) +
                          ": YAML syntax error: " + message)),
      file_(file),
      problem_(one_line("YAML syntax error: " + message)) {}

ScenarioError ScenarioError::internal(const std::string& file, const std::string& what) {
  ScenarioError e(file, "", "internal error of the scenario reader: " + what);
  e.internal_ = true;
  return e;
}

ScenarioError ScenarioError::syntax(const std::string& file,
                                    int line,
                                    int column,
                                    const std::string& message) {
  return ScenarioError(file, line, column, message);
}

std::string ScenarioError::one_line(std::string s) {
  for (char& c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
  }
  return s;
}

}  // namespace vpc::app
