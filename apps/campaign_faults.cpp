#include "campaign_faults.hpp"

#include <cmath>
#include <exception>
#include <limits>

#include <vpc/core/error.hpp>

namespace vpc::campaign {

namespace {

/// One key of FaultOptions: a rate or size (real) or a number of periods.
struct FaultField {
  const char* key;
  double FaultOptions::*real;
  int FaultOptions::*periods;
};

const std::vector<FaultField>& fields() {
  static const std::vector<FaultField> f = {
      {"occlusion_rate", &FaultOptions::occlusion_rate, nullptr},
      {"occlusion_max_periods", nullptr, &FaultOptions::occlusion_max_periods},
      {"loss_rate", &FaultOptions::loss_rate, nullptr},
      {"loss_max_periods", nullptr, &FaultOptions::loss_max_periods},
      {"outlier_rate", &FaultOptions::outlier_rate, nullptr},
      {"outlier_min", &FaultOptions::outlier_min, nullptr},
      {"outlier_max", &FaultOptions::outlier_max, nullptr},
      {"delay_rate", &FaultOptions::delay_rate, nullptr},
      {"delay_max_periods", nullptr, &FaultOptions::delay_max_periods},
      {"joint_noise_std", &FaultOptions::joint_noise_std, nullptr},
  };
  return f;
}

constexpr const char* kGate = "outlier_gate";
constexpr const char* kPlanned = "planned_joint_noise_std";

/// The number `text` if it is one (finite or not: the checks say which values are valid).
bool parse_real(const std::string& text, double& v) {
  std::size_t pos = 0;
  try {
    v = std::stod(text, &pos);
  } catch (const std::exception&) {
    return false;
  }
  return pos == text.size();
}

}  // namespace

const std::vector<std::string>& fault_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const FaultField& f : fields()) k.emplace_back(f.key);
    k.emplace_back(kGate);
    k.emplace_back(kPlanned);
    return k;
  }();
  return keys;
}

std::string fault_key_list() {
  std::string s;
  for (const std::string& k : fault_keys()) s += (s.empty() ? "" : ", ") + k;
  return s;
}

void apply_fault_preset(RunOptions& ro) {
  FaultOptions& f = ro.faults;
  f.occlusion_rate = 0.01;  // per point and period: about 5 % of the point-periods hidden
  f.occlusion_max_periods = 10;
  f.loss_rate = 0.002;      // per arm and period: one loss every 25 s of an arm, a third of them
  f.loss_max_periods = 15;  // longer than max_lost_periods = 10, so that they hold the arm
  f.outlier_rate = 0.002;   // per seen point and period
  f.outlier_min = 0.3;      // beyond the gate, well inside the image bounds
  f.outlier_max = 1.0;
  f.delay_rate = 0.1;  // per frame, 1 or 2 periods late
  f.delay_max_periods = 2;
  f.joint_noise_std = 1e-4;          // rad, about one count of a 16-bit encoder
  ro.controller.outlier_gate = 0.2;  // normalised units, below outlier_min
}

void plan_for_joint_noise(RunOptions& ro, const std::vector<std::string>& keys_set) {
  for (const std::string& k : keys_set) {
    if (k == kPlanned) return;
  }
  ro.vpc.joint_noise_std = ro.faults.joint_noise_std;
}

std::string set_fault_key(RunOptions& ro, const std::string& key, const std::string& value) {
  double v = 0.0;
  if (!parse_real(value, v)) return "faults." + key + ": expected a number, got '" + value + "'";
  if (key == kPlanned) {
    ro.vpc.joint_noise_std = v;
    return "";
  }
  if (key == kGate) {
    if (v == 0.0) {
      ro.controller.outlier_gate.reset();
    } else {
      ro.controller.outlier_gate = v;
    }
    return "";
  }
  for (const FaultField& f : fields()) {
    if (key != f.key) continue;
    if (f.real != nullptr) {
      ro.faults.*f.real = v;
      return "";
    }
    if (!(std::abs(v) < 1e9) || v != std::floor(v)) {
      return "faults." + key + ": expected an integer number of periods, got '" + value + "'";
    }
    ro.faults.*f.periods = static_cast<int>(v);
    return "";
  }
  return "unknown key 'faults." + key + "'; expected faults.<key> with a key among " +
         fault_key_list();
}

std::vector<std::pair<std::string, double>> fault_values(const RunOptions& ro) {
  std::vector<std::pair<std::string, double>> out;
  for (const FaultField& f : fields()) {
    out.emplace_back(
        f.key, f.real != nullptr ? ro.faults.*f.real : static_cast<double>(ro.faults.*f.periods));
  }
  out.emplace_back(kGate, ro.controller.outlier_gate.value_or(0.0));
  out.emplace_back(kPlanned, ro.vpc.joint_noise_std);
  return out;
}

std::string check_faults(const RunOptions& ro) {
  try {
    vpc::detail::validate(ro.faults);
  } catch (const vpc::InvalidArgument& e) {
    return e.what();
  }
  const std::optional<double>& g = ro.controller.outlier_gate;
  if (g && !(std::isfinite(*g) && *g > 0.0)) {
    return "faults.outlier_gate = " + vpc::detail::to_text(*g) +
           "; expected a finite distance > 0 (normalised units), or 0 for no gate";
  }
  const double planned = ro.vpc.joint_noise_std;
  if (!(std::isfinite(planned) && planned >= 0.0)) {
    return std::string("faults.") + kPlanned + " = " + vpc::detail::to_text(planned) +
           "; expected a finite standard deviation >= 0 rad (0: the controller plans for exact "
           "joints)";
  }
  return "";
}

}  // namespace vpc::campaign
