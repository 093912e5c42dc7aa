# The vpc_run and vpc_campaign applications (app code, not installed with the library).
find_package(yaml-cpp CONFIG REQUIRED)  # Debian libyaml-cpp-dev 0.7: imported target `yaml-cpp`
find_package(Threads REQUIRED)

# The apps' code in three libraries, each on the ones before it (sources.cmake lists the files):
# vpc_app_common (common/: number formatting, JSON, the ground-truth checker), vpc_app_scenario
# (scenario/: the scenario reader and the run of one scenario) and vpc_app_campaign (campaign/:
# the randomized campaigns). Each program's own file holds only its command line. vpc_app links
# all three, for the tests, vpc_bench and the Python module.
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(vpc_app_common STATIC ${VPC_APP_COMMON_SOURCES})
target_include_directories(vpc_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(vpc_app_common PUBLIC vpc::compiled PRIVATE vpc_warnings)
add_library(vpc_app_scenario STATIC ${VPC_APP_SCENARIO_SOURCES})
target_include_directories(vpc_app_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scenario)
target_link_libraries(vpc_app_scenario PUBLIC vpc_app_common yaml-cpp PRIVATE vpc_warnings)
add_library(vpc_app_campaign STATIC ${VPC_APP_CAMPAIGN_SOURCES})
target_include_directories(vpc_app_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/campaign)
target_link_libraries(vpc_app_campaign PUBLIC vpc_app_scenario Threads::Threads
                                       PRIVATE vpc_warnings)
add_library(vpc_app INTERFACE)
target_link_libraries(vpc_app INTERFACE vpc_app_common vpc_app_scenario vpc_app_campaign)
# Unity batches (VPC_UNITY_BUILD): each file pays GCC's 3-4 s for the headers once per batch
# instead of once per file. The files of a batch share one scope, so a name at file scope
# (anonymous namespaces included) must be unique within a library; a clash is a "redefinition"
# compile error.
if(VPC_UNITY_BUILD)
  set_target_properties(vpc_app_common vpc_app_scenario vpc_app_campaign
                        PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_run.cpp)
  add_executable(vpc_run vpc_run.cpp)
  target_link_libraries(vpc_run PRIVATE vpc_app_scenario vpc_warnings)
  target_compile_definitions(vpc_run PRIVATE VPC_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
endif()

# vpc_campaign: randomized closed-loop campaigns (campaign.hpp, docs/campaigns.md).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_campaign.cpp)
  add_executable(vpc_campaign vpc_campaign.cpp)
  target_link_libraries(vpc_campaign PRIVATE vpc_app_campaign vpc_warnings)
  target_compile_definitions(vpc_campaign PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
endif()

# vpc_stall_probe: whether the machine gives a busy thread its CPU (docs/campaigns.md, "The deadline").
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_stall_probe.cpp)
  add_executable(vpc_stall_probe vpc_stall_probe.cpp)
  target_link_libraries(vpc_stall_probe PRIVATE vpc_warnings)
endif()
