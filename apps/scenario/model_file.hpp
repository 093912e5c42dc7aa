/// @file
/// @brief Reading the files a scenario names (internal to the scenario reader): paths resolved
/// against the scenario's folder, bounded file reads, model files checked to parse as a URDF
/// robot, and UrdfLog, which captures what urdfdom reports through console_bridge.
#pragma once

#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <yaml-cpp/yaml.h>

namespace vpc::app::detail {

class Reader;

/// @brief Collects what urdfdom reports through console_bridge while a UrdfLog is alive, instead
/// of letting it print several lines to the standard error: the reader puts the first error in
/// its one-line message and turns warnings into scenario warnings. One UrdfLog at a time (a
/// mutex serialises them); the handler it installs lives as long as the program.
class UrdfLog {
 public:
  UrdfLog();
  ~UrdfLog();
  UrdfLog(const UrdfLog&) = delete;
  UrdfLog& operator=(const UrdfLog&) = delete;

  /// The first error reported, on one line; empty if none.
  const std::string& first_error() const;
  /// The warnings reported, one line each, without repeats.
  const std::vector<std::string>& warnings() const;

 private:
  std::lock_guard<std::mutex> lock_;
  console_bridge::OutputHandler* previous_ = nullptr;
};

/// A file's text, or why it could not be read.
struct FileText {
  std::string text;   ///< the whole file, when error is empty.
  std::string error;  ///< empty on success, else why ("does not exist", ...).
};

/// @brief Reads a whole file, at most `max_bytes` of it.
/// @param[in] regular_only  reject anything but a regular file (a pipe could block forever).
FileText read_bounded_file(const std::string& path, std::size_t max_bytes, bool regular_only);

/// A path a scenario gives (a model file, an SRDF, a package folder): `given` if absolute, else
/// joined to the reader's base folder (the scenario file's folder).
std::string joined_path(const Reader& r, const std::string& given);

/// `path` made absolute, and canonical where it exists (for scenario.json).
std::string absolute_path(const std::string& path);

/// " (resolved relative to the scenario's directory)" for a relative `given`, else "".
std::string relative_note(const std::string& given);

/// A model file: its absolute path and its text, checked to parse as a URDF robot.
struct ModelText {
  std::string path;                   ///< absolute path.
  std::string xml;                    ///< the URDF text.
  std::string robot;                  ///< the URDF's robot name.
  std::vector<std::string> warnings;  ///< urdfdom's warnings, as scenario warnings.
};

/// Reads the model file that node `n` at key path `key` names (`model_file` or
/// `arms[i].model_file`), relative to the reader's base folder (the scenario file's folder), and
/// checks that urdfdom parses it.
ModelText read_model_file(const Reader& r, const YAML::Node& n, const std::string& key);

}  // namespace vpc::app::detail
