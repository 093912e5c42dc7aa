/// @file
/// @brief vpc_campaign in one include (docs/campaigns.md): randomized closed-loop campaigns of
/// the two PR2 arms against the ground-truth simulator. The generator (campaign_generator.hpp),
/// the runs and the thread pool (campaign_run.hpp), the fault keys (campaign_faults.hpp), the
/// figures (campaign_summary.hpp, campaign_tally.hpp), the reports (campaign_report.hpp), the
/// merge of shards (campaign_merge.hpp) and the ground-truth checker they share with vpc_run
/// (ground_truth.hpp).
///
/// App code, not part of the installed library: compiled once into the static library vpc_app
/// (apps/CMakeLists.txt).
#pragma once

#include "campaign_faults.hpp"
#include "campaign_generator.hpp"
#include "campaign_merge.hpp"
#include "campaign_report.hpp"
#include "campaign_run.hpp"
#include "campaign_summary.hpp"
#include "campaign_tally.hpp"
#include "ground_truth.hpp"
#include "options.hpp"
