#include "campaign_faults.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <optional>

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

/// One key of the controller's side of a fault (an option of RunOptions::controller or ::vpc):
/// how it reads, sets and checks its value, and what a valid one is.
struct ControllerField {
  const char* key;
  double (*get)(const RunOptions&);
  void (*set)(RunOptions&, double);
  bool (*valid)(double);
  const char* expected;  // the valid values, for the message of a bad one
};

constexpr const char* kPlanned = "planned_joint_noise_std";

const std::vector<ControllerField>& controller_fields() {
  static const std::vector<ControllerField> f = {
      {"outlier_gate",  // ControllerOptions::outlier_gate; 0 stands for no gate
       [](const RunOptions& ro) { return ro.controller.outlier_gate.value_or(0.0); },
       [](RunOptions& ro, double v) {
         ro.controller.outlier_gate = v == 0.0 ? std::nullopt : std::optional<double>(v);
       },
       [](double v) { return v == 0.0 || (std::isfinite(v) && v > 0.0); },
       "a finite distance > 0 (normalised units), or 0 for no gate"},
      {kPlanned,  // VpcOptions::joint_noise_std, the noise the controller plans for
       [](const RunOptions& ro) { return ro.vpc.joint_noise_std; },
       [](RunOptions& ro, double v) { ro.vpc.joint_noise_std = v; },
       [](double v) { return std::isfinite(v) && v >= 0.0; },
       "a finite standard deviation >= 0 rad (0: the controller plans for exact joints)"},
  };
  return f;
}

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
    for (const ControllerField& f : controller_fields()) k.emplace_back(f.key);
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
  for (const ControllerField& f : controller_fields()) {
    if (key != f.key) continue;
    f.set(ro, v);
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
  for (const ControllerField& f : controller_fields()) out.emplace_back(f.key, f.get(ro));
  return out;
}

std::string check_faults(const RunOptions& ro) {
  try {
    vpc::detail::validate(ro.faults);
  } catch (const vpc::InvalidArgument& e) {
    return e.what();
  }
  for (const ControllerField& f : controller_fields()) {
    const double v = f.get(ro);
    if (!f.valid(v)) {
      return std::string("faults.") + f.key + " = " + vpc::detail::to_text(v) + "; expected " +
             f.expected;
    }
  }
  return "";
}

}  // namespace vpc::campaign
