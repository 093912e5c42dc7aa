# The vpc_run application and its scenario reader (app code, not installed with the library).
find_package(yaml-cpp CONFIG REQUIRED)  # Debian libyaml-cpp-dev 0.7: imported target `yaml-cpp`

# Header-only scenario reader (scenario.hpp), shared by vpc_run and tests/apps.
add_library(vpc_app INTERFACE)
target_include_directories(vpc_app INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vpc_app INTERFACE vpc::vpc yaml-cpp)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_run.cpp)
  add_executable(vpc_run vpc_run.cpp)
  target_link_libraries(vpc_run PRIVATE vpc_app vpc_warnings)
  target_compile_definitions(vpc_run PRIVATE VPC_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
endif()

# vpc_campaign: randomized closed-loop campaigns (apps/campaign.hpp, docs/robustness.md).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vpc_campaign.cpp)
  find_package(Threads REQUIRED)
  add_executable(vpc_campaign vpc_campaign.cpp)
  target_link_libraries(vpc_campaign PRIVATE vpc_app vpc_warnings Threads::Threads)
  target_compile_definitions(vpc_campaign PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
endif()
