/// @file
/// @brief vpc_campaign in one include (docs/robustness.md): randomized closed-loop campaigns of
/// the two PR2 arms against the ground-truth simulator. The generator (campaign_generator.hpp),
/// the runs and the thread pool (campaign_run.hpp), the reports (campaign_report.hpp) and the
/// ground-truth checker they share with vpc_run (ground_truth.hpp).
///
/// App code, not part of the installed library: compiled once into the static library vpc_app
/// (apps/CMakeLists.txt).
#pragma once

#include "campaign_generator.hpp"
#include "campaign_report.hpp"
#include "campaign_run.hpp"
#include "ground_truth.hpp"
#include "options.hpp"
