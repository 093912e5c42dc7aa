#include "model_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <urdf_parser/urdf_parser.h>

#include "scenario_error.hpp"
#include "scenario_types.hpp"
#include "yaml_reader.hpp"

namespace vpc::app::detail {

namespace {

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

Sink& sink() {
  static Sink s;
  return s;
}

std::mutex& urdf_log_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

UrdfLog::UrdfLog() : lock_(urdf_log_mutex()) {
  sink().clear();
  previous_ = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&sink());
}

UrdfLog::~UrdfLog() { console_bridge::useOutputHandler(previous_); }

const std::string& UrdfLog::first_error() const { return sink().error; }

const std::vector<std::string>& UrdfLog::warnings() const { return sink().warnings; }

FileText read_bounded_file(const std::string& path, std::size_t max_bytes, bool regular_only) {
  namespace fs = std::filesystem;
  FileText file;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) {
    file.error = ec && ec != std::errc::no_such_file_or_directory
                     ? "cannot be read: " + ec.message()
                     : "does not exist";
    return file;
  }
  if (fs::is_directory(st)) {
    file.error = "is a folder, not a file";
    return file;
  }
  if (regular_only && !fs::is_regular_file(st)) {
    file.error = "is not a regular file";
    return file;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    file.error = "cannot be opened (permissions?)";
    return file;
  }
  std::vector<char> buf(std::size_t{1} << 16);
  for (;;) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    file.text.append(buf.data(), static_cast<std::size_t>(got));
    if (file.text.size() > max_bytes) {
      file.error = "is larger than " + std::to_string(max_bytes >> 20) + " MiB, the limit";
      return file;
    }
  }
  if (in.bad()) file.error = "cannot be read (I/O error)";
  return file;
}

std::string joined_path(const Reader& r, const std::string& given) {
  namespace fs = std::filesystem;
  const fs::path g = given;
  return (g.is_absolute() ? g : fs::path(r.base_dir()) / g).string();
}

std::string absolute_path(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  std::string out = (ec ? fs::absolute(path, ec) : canonical).string();
  return out.empty() ? path : out;
}

std::string relative_note(const std::string& given) {
  return std::filesystem::path(given).is_absolute()
             ? std::string()
             : std::string(" (resolved relative to the scenario's directory)");
}

ModelText read_model_file(const Reader& r, const YAML::Node& n, const std::string& key) {
  const std::string text = r.string(n, key);
  if (text.empty()) r.fail(key, n, "empty path; expected the URDF file of the robot");
  const std::string joined = joined_path(r, text);
  FileText file = read_bounded_file(joined, kMaxModelBytes, true);
  if (!file.error.empty()) {
    r.fail(key, n, "model file '" + joined + "' " + file.error + relative_note(text));
  }
  ModelText model;
  model.path = absolute_path(joined);
  model.xml = std::move(file.text);
  UrdfLog log;
  const urdf::ModelInterfaceSharedPtr robot = urdf::parseURDF(model.xml);
  if (!robot) {
    r.fail(key, n,
           "model file '" + model.path + "' is not a valid URDF robot" +
               (log.first_error().empty() ? std::string() : ": " + log.first_error()));
  }
  model.robot = robot->getName();
  for (const std::string& w : log.warnings()) model.warnings.push_back(key + ": " + w);
  return model;
}

}  // namespace vpc::app::detail
