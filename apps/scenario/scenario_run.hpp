/// @file
/// @brief One scenario file run in closed loop against the ground-truth simulator: what vpc_run
/// does, as a function that vpc_run and the Python module (`vpc.run_scenario`) call.
///
/// App code, not part of the installed library: compiled into vpc_app (apps/CMakeLists.txt).
#pragma once

#include <string>
#include <vector>

namespace vpc::app {

/// What to run, and where to write it.
struct RunRequest {
  std::string scenario;           ///< the scenario file (docs/scenarios.md).
  std::string out;                ///< the output folder; empty: results/<the scenario's name>.
  std::vector<std::string> sets;  ///< overrides, "key.path=value" (vpc_run --set).
  bool quiet = false;             ///< no progress on stdout.
  bool plots = true;              ///< run scripts/plot_run.py on the output folder.
  std::string scripts_dir;        ///< the folder of plot_run.py (with plots).
};

/// What a run gave: vpc_run's exit code and the contents of summary.json.
struct RunOutcome {
  /// 0 converged with every constraint held in the ground truth; 1 every constraint held but the
  /// features did not converge; 2 the output folder cannot be made; 3 a constraint was violated
  /// in the ground truth; 4 the figures failed.
  int code = 0;
  std::string out;                    ///< the output folder written.
  std::string summary_json;           ///< summary.json (empty when code is 2).
  std::vector<std::string> warnings;  ///< the scenario's warnings, and files not written.
  std::vector<std::string> failures;  ///< one line per reason for a non-zero code.
};

/// @brief Reads the scenario, runs it, and writes log.csv, scenario.json, summary.json (and
/// model_errors.csv for a section 5.1 scenario, the figures with request.plots) into the output
/// folder.
/// @throws vpc::app::ScenarioError for a bad scenario file or override, naming the file, the key
/// and the expected value; vpc::Error for a model the library refuses.
RunOutcome run_scenario(const RunRequest& request);

}  // namespace vpc::app
