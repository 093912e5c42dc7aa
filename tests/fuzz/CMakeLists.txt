# libFuzzer targets (VPC_BUILD_FUZZERS, clang only): scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VPC_BUILD_FUZZERS needs clang for libFuzzer (-fsanitize=fuzzer), got "
                      "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(yaml-cpp CONFIG REQUIRED)  # Debian's GCC build: linked as is, not instrumented.

# The scenario reader of vpc_run (apps/scenario.hpp), with ASan and UBSan.
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(fuzz_scenario PRIVATE vpc::vpc yaml-cpp)
# The project's warnings (vpc_warnings) but -Wsign-conversion, which clang's -Wconversion implies
# and GCC's does not: the library's headers are kept clean for GCC's set.
target_compile_options(
  fuzz_scenario
  PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
          $<$<BOOL:${VPC_WARNINGS_AS_ERRORS}>:-Werror> -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_definitions(fuzz_scenario
                           PRIVATE VPC_FUZZ_BASE_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
