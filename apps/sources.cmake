# The sources of the static library vpc_app, by part. Included by apps/CMakeLists.txt and by
# tests/fuzz/CMakeLists.txt, which compiles the scenario part again with the fuzzer's flags.
set(VPC_APP_DIR ${CMAKE_CURRENT_LIST_DIR})
# The scenario reader (scenario.hpp) and what every output shares (numbers, JSON, options).
set(VPC_APP_SCENARIO_SOURCES
    ${VPC_APP_DIR}/report_format.cpp
    ${VPC_APP_DIR}/json_writer.cpp
    ${VPC_APP_DIR}/expression.cpp
    ${VPC_APP_DIR}/scenario_error.cpp
    ${VPC_APP_DIR}/scenario_types.cpp
    ${VPC_APP_DIR}/options.cpp
    ${VPC_APP_DIR}/yaml_reader.cpp
    ${VPC_APP_DIR}/scenario_overrides.cpp
    ${VPC_APP_DIR}/model_file.cpp
    ${VPC_APP_DIR}/scenario_robot.cpp
    ${VPC_APP_DIR}/scenario_arms.cpp
    ${VPC_APP_DIR}/scenario_clearances.cpp
    ${VPC_APP_DIR}/scenario_resolver.cpp
    ${VPC_APP_DIR}/scenario_reader.cpp
    ${VPC_APP_DIR}/scenario_json.cpp)
# The ground-truth checker (vpc_run, vpc_campaign), the run of one scenario (vpc_run, the Python
# module) and the campaign (campaign.hpp).
set(VPC_APP_CAMPAIGN_SOURCES
    ${VPC_APP_DIR}/ground_truth.cpp
    ${VPC_APP_DIR}/scenario_run.cpp
    ${VPC_APP_DIR}/campaign_generator.cpp
    ${VPC_APP_DIR}/campaign_run.cpp
    ${VPC_APP_DIR}/campaign_faults.cpp
    ${VPC_APP_DIR}/campaign_summary.cpp
    ${VPC_APP_DIR}/campaign_report.cpp
    ${VPC_APP_DIR}/campaign_merge.cpp)
