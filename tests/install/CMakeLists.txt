# A project that uses the installed vpc package, as a user would.
cmake_minimum_required(VERSION 3.21)
project(vpc_consumer LANGUAGES CXX)
find_package(vpc 0.1 CONFIG REQUIRED)
# The package must not push the project's own warning flags onto its users.
get_target_property(_opts vpc::vpc INTERFACE_COMPILE_OPTIONS)
if(_opts)
  message(FATAL_ERROR "vpc::vpc exports compile options to consumers: ${_opts}")
endif()
add_executable(vpc_consumer main.cpp)
target_link_libraries(vpc_consumer PRIVATE vpc::vpc)
