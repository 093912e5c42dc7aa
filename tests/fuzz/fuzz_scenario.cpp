// libFuzzer target of the scenario reader (apps/scenario/scenario.hpp, compiled into vpc_app_fuzz with the
// same sanitizer and coverage flags, tests/fuzz/CMakeLists.txt): the input bytes are a scenario
// file, read by vpc::app::load_scenario_string() with examples/scenarios as its folder, so that the
// seeds' `model_file: ../../models/pr2_arms.urdf` resolves. Leading lines `#set key.path=value`
// (YAML comments) are also passed as --set overrides, to reach that code too.
//
// The expected outcomes are a resolved scenario or one ScenarioError. A finding is anything else:
// a sanitizer report, another exception, or a ScenarioError that is internal (an exception the
// reader did not anticipate), spans several lines or does not start with the file's name; and an
// accepted scenario that breaks the reader's guarantees (sizes, ranges, finite values).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace {

constexpr const char* kName = "fuzz.yaml";

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_scenario: %s\n", what.c_str());
  std::abort();
}

/// The overrides of the leading `#set ` lines.
std::vector<std::string> overrides_of(const std::string& text) {
  std::vector<std::string> sets;
  std::size_t at = 0;
  while (text.compare(at, 5, "#set ") == 0 && sets.size() < 8) {
    const std::size_t end = text.find('\n', at);
    sets.push_back(text.substr(at + 5, end == std::string::npos ? end : end - at - 5));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return sets;
}

bool finite(const vpc::VecX& v) { return v.allFinite(); }

/// What every accepted scenario guarantees (docs/scenarios.md).
void check(const vpc::app::Scenario& sc) {
  namespace app = vpc::app;
  if (sc.arms.empty() || sc.arms.size() > app::kMaxArms) finding("accepted arm count");
  if (sc.obstacles.size() > app::kMaxObstacles) finding("accepted obstacle count");
  const vpc::VpcOptions& c = sc.controller;
  if (c.horizon < 1 || c.horizon > app::kMaxHorizon) finding("accepted horizon");
  if (!(c.dt > 0.0) || !(sc.simulation.loop.duration >= c.dt)) finding("accepted dt/duration");
  if (!(sc.simulation.loop.duration / c.dt <= app::kMaxPeriods)) finding("accepted periods");
  if (!(c.image_min.array() < c.image_max.array()).all()) finding("accepted image bounds");
  if (!(c.d_min >= 0.0) || !(c.terminal_tolerance >= 0.0)) finding("accepted d_min/tolerance");
  if (!(app::controller_size(sc).bytes <= app::kMaxControllerBytes)) finding("accepted size");
  for (const app::ScenarioArm& a : sc.arms) {
    if (!a.model || a.model->dof() < 1) finding("accepted arm without joints");
    const vpc::Index n = a.model->dof();
    const vpc::Index np = static_cast<vpc::Index>(a.target.points.size());
    if (a.q_init.size() != n || !finite(a.q_init)) finding("accepted q_init");
    if (a.q_star && (a.q_star->size() != n || !finite(*a.q_star))) finding("accepted q_star");
    if (np < 1 || static_cast<std::size_t>(np) > app::kMaxTargetPoints) finding("accepted points");
    if (a.target.s_star.size() != 2 * np || !finite(a.target.s_star)) finding("accepted s_star");
    if (a.target.z_star.size() != np || !(a.target.z_star.array() > 0.0).all()) {
      finding("accepted z_star");
    }
    if (a.s_init.size() != 2 * np || !finite(a.s_init) || !(a.z_init.array() > 0.0).all()) {
      finding("accepted s_init/z_init");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const vpc::app::Scenario sc =
        vpc::app::load_scenario_string(text, kName, VPC_FUZZ_BASE_DIR, overrides_of(text));
    check(sc);
    if (vpc::app::to_json(sc).empty()) finding("empty JSON");
  } catch (const vpc::app::ScenarioError& e) {
    const std::string what = e.what();
    if (e.is_internal()) finding("unanticipated error: " + what);
    if (what.find('\n') != std::string::npos) finding("message of several lines: " + what);
    if (what.rfind(kName, 0) != 0) finding("message does not start with the file: " + what);
  }
  return 0;
}
