/// @file
/// @brief Number formatting and percentiles shared by the reports of vpc_run (summary.json,
/// CSV) and vpc_campaign (campaign.json, runs.csv).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace vpc::app {

/// Ten significant digits for CSV and JSON; "" for inf/NaN, so that "nan"/"inf" never appear.
inline std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// num() for JSON: null for inf/NaN (JSON has no literal for them).
inline std::string json_num(double v) { return std::isfinite(v) ? num(v) : "null"; }

/// Linear-interpolated percentile p in [0, 1] of a sample; NaN for an empty sample.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace vpc::app
