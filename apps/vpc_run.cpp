// vpc_run: runs one scenario file (docs/scenarios.md) in closed loop against the ground-truth
// simulator, prints its progress, and writes log.csv, scenario.json, summary.json and the figures
// into the output folder. Section 5.1 scenarios also write model_errors.csv.
//
// Usage: vpc_run SCENARIO.yaml [--out DIR] [--set key.path=value ...] [--quiet] [--no-plots]
// Exit codes: 0 converged with every constraint held in the ground truth; 1 every constraint held
// but the features did not converge (e.g. a goal the constraints make unreachable); 2 bad command
// line or scenario; 3 a constraint was violated in the ground truth; 4 the figures failed.
#include <iostream>
#include <string>

#include <vpc/core/error.hpp>

#include "scenario.hpp"
#include "scenario_run.hpp"

namespace {

using Args = vpc::app::RunRequest;

constexpr const char* kUsage =
    "usage: vpc_run SCENARIO.yaml [--out DIR] [--set key.path=value ...] [--quiet] [--no-plots]";

/// The command line, or (error non-empty) why it is not one: one line, or the usage for --help.
struct CommandLine {
  Args args;
  std::string error;
};

CommandLine parse_args(int argc, char** argv) {
  CommandLine c;
  Args& args = c.args;
  const auto fail = [&](const std::string& error) {
    c.error = error;
    return c;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" || a == "--set") {
      if (i + 1 >= argc) return fail("vpc_run: " + a + " needs a value; " + kUsage);
      (a == "--out" ? args.out : (args.sets.emplace_back(), args.sets.back())) = argv[++i];
    } else if (a == "--quiet") {
      args.quiet = true;
    } else if (a == "--no-plots") {
      args.plots = false;
    } else if (a == "-h" || a == "--help") {
      return fail(kUsage);
    } else if (!a.empty() && a[0] == '-') {
      return fail("vpc_run: unknown option '" + a + "'; " + kUsage);
    } else if (args.scenario.empty()) {
      args.scenario = a;
    } else {
      return fail("vpc_run: more than one scenario file ('" + args.scenario + "', '" + a + "'); " +
                  kUsage);
    }
  }
  if (args.scenario.empty()) return fail(std::string("vpc_run: no scenario file; ") + kUsage);
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine command_line = parse_args(argc, argv);
  if (!command_line.error.empty()) {
    std::cerr << command_line.error << "\n";
    return 2;
  }
  Args& args = command_line.args;
  args.scripts_dir = VPC_SCRIPTS_DIR;
  try {
    const vpc::app::RunOutcome outcome = vpc::app::run_scenario(args);
    for (const std::string& w : outcome.warnings) std::cerr << "vpc_run: warning: " << w << "\n";
    for (const std::string& f : outcome.failures) std::cerr << "vpc_run: " << f << "\n";
    return outcome.code;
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
