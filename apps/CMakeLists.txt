# The vpc_run and vpc_campaign applications (app code, not installed with the library).
find_package(yaml-cpp CONFIG REQUIRED)  # Debian libyaml-cpp-dev 0.7: imported target `yaml-cpp`
find_package(Threads REQUIRED)

# vpc_app: the scenario reader, the ground-truth checker and the campaign, compiled once and
# linked by vpc_run, vpc_campaign, tests/apps and vpc_bench (sources.cmake lists the files).
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_library(vpc_app STATIC ${VPC_APP_SCENARIO_SOURCES} ${VPC_APP_CAMPAIGN_SOURCES})
target_include_directories(vpc_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpc_app PUBLIC vpc::compiled yaml-cpp Threads::Threads PRIVATE vpc_warnings)
# Unity batches (VPC_UNITY_BUILD): each file pays GCC's 3-4 s for the headers once per batch
# instead of once per file; batches of 6 keep both cores busy. The files of a batch share one
# scope, so a name at file scope (anonymous namespaces included) must be unique across apps/; a
# clash is a "redefinition" compile error.
if(VPC_UNITY_BUILD)
  set_target_properties(vpc_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_run.cpp)
  add_executable(vpc_run vpc_run.cpp)
  target_link_libraries(vpc_run PRIVATE vpc_app vpc_warnings)
  target_compile_definitions(vpc_run PRIVATE VPC_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
endif()

# vpc_campaign: randomized closed-loop campaigns (campaign.hpp, docs/campaigns.md).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_campaign.cpp)
  add_executable(vpc_campaign vpc_campaign.cpp)
  target_link_libraries(vpc_campaign PRIVATE vpc_app vpc_warnings)
  target_compile_definitions(vpc_campaign PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
endif()

# vpc_stall_probe: whether the machine gives a busy thread its CPU (docs/campaigns.md, "The deadline").
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_stall_probe.cpp)
  add_executable(vpc_stall_probe vpc_stall_probe.cpp)
  target_link_libraries(vpc_stall_probe PRIVATE vpc_warnings)
endif()
