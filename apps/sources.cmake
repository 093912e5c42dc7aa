# The sources of the apps' libraries, by part (apps/CMakeLists.txt). tests/fuzz/CMakeLists.txt
# compiles the scenario reader again with the fuzzer's flags (VPC_APP_READER_SOURCES).
set(VPC_APP_DIR ${CMAKE_CURRENT_LIST_DIR})
# common/: what every output shares (numbers, JSON) and the ground-truth checker.
set(VPC_APP_COMMON_SOURCES ${VPC_APP_DIR}/common/report_format.cpp
                           ${VPC_APP_DIR}/common/json_writer.cpp ${VPC_APP_DIR}/common/ground_truth.cpp)
# scenario/: the scenario reader (scenario.hpp): the file, its overrides, its robot, arms and
# clearances, the controller's options, scenario.json.
set(VPC_APP_SCENARIO_READER_SOURCES
    ${VPC_APP_DIR}/scenario/expression.cpp
    ${VPC_APP_DIR}/scenario/scenario_error.cpp
    ${VPC_APP_DIR}/scenario/scenario_types.cpp
    ${VPC_APP_DIR}/scenario/options.cpp
    ${VPC_APP_DIR}/scenario/yaml_reader.cpp
    ${VPC_APP_DIR}/scenario/scenario_overrides.cpp
    ${VPC_APP_DIR}/scenario/model_file.cpp
    ${VPC_APP_DIR}/scenario/scenario_robot.cpp
    ${VPC_APP_DIR}/scenario/scenario_arms.cpp
    ${VPC_APP_DIR}/scenario/scenario_clearances.cpp
    ${VPC_APP_DIR}/scenario/scenario_resolver.cpp
    ${VPC_APP_DIR}/scenario/scenario_reader.cpp
    ${VPC_APP_DIR}/scenario/scenario_json.cpp)
# The reader with the two files of common/ it needs: what the fuzzer compiles.
set(VPC_APP_READER_SOURCES ${VPC_APP_DIR}/common/report_format.cpp
                           ${VPC_APP_DIR}/common/json_writer.cpp ${VPC_APP_SCENARIO_READER_SOURCES})
# scenario/ also runs one scenario in closed loop (scenario_run.hpp: vpc_run, the Python module).
set(VPC_APP_SCENARIO_SOURCES ${VPC_APP_SCENARIO_READER_SOURCES}
                             ${VPC_APP_DIR}/scenario/scenario_run.cpp)
# campaign/: the randomized campaigns (campaign.hpp).
set(VPC_APP_CAMPAIGN_SOURCES
    ${VPC_APP_DIR}/campaign/campaign_generator.cpp
    ${VPC_APP_DIR}/campaign/campaign_run.cpp
    ${VPC_APP_DIR}/campaign/campaign_faults.cpp
    ${VPC_APP_DIR}/campaign/campaign_summary.cpp
    ${VPC_APP_DIR}/campaign/campaign_report.cpp
    ${VPC_APP_DIR}/campaign/campaign_merge.cpp
    ${VPC_APP_DIR}/campaign/campaign_program.cpp)
