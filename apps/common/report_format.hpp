/// @file
/// @brief Number formatting and percentiles shared by the outputs of vpc_run (scenario.json,
/// summary.json, log.csv) and vpc_campaign (campaign.json, runs.csv), and by the scenario reader's
/// messages.
#pragma once

#include <string>
#include <vector>

namespace vpc::app {

/// Ten significant digits for CSV and JSON; "" for inf/NaN, so that "nan"/"inf" never appear.
std::string num(double v);

/// num() for JSON: null for inf/NaN (JSON has no literal for them).
std::string json_num(double v);

/// The shortest decimal form (15 or 17 significant digits) that reads back to the same double.
std::string format_exact(double v);

/// Linear-interpolated percentile p in [0, 1] of a sample; NaN for an empty sample.
double percentile(std::vector<double> v, double p);

}  // namespace vpc::app
