# libFuzzer targets (VPC_BUILD_FUZZERS, clang only): scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VPC_BUILD_FUZZERS needs clang for libFuzzer (-fsanitize=fuzzer), got "
                      "${CMAKE_CXX_COMPILER_ID}: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(yaml-cpp CONFIG REQUIRED)  # Debian's GCC build: linked as is, not instrumented.

# The project's warnings (vpc_warnings) but -Wsign-conversion, which clang's -Wconversion implies
# and GCC's does not: the library's headers are kept clean for GCC's set. ASan, UBSan and the
# fuzzer's coverage instrumentation, for the scenario reader and the target alike.
set(_fuzz_compile_options
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
    $<$<BOOL:${VPC_WARNINGS_AS_ERRORS}>:-Werror> -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# The scenario reader of vpc_run (VPC_APP_READER_SOURCES of apps/sources.cmake), compiled
# here with the fuzzer's flags: the fuzz build has no apps folder (VPC_BUILD_APPS=OFF).
include(${PROJECT_SOURCE_DIR}/apps/sources.cmake)
add_library(vpc_app_fuzz STATIC ${VPC_APP_READER_SOURCES})
target_include_directories(vpc_app_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/apps/common
                                               ${PROJECT_SOURCE_DIR}/apps/scenario)
target_link_libraries(vpc_app_fuzz PUBLIC vpc::vpc yaml-cpp)
target_compile_options(vpc_app_fuzz PRIVATE ${_fuzz_compile_options})
# The batches of vpc_app (apps/CMakeLists.txt): the same files share a translation unit.
set_target_properties(vpc_app_fuzz PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)

add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE vpc_app_fuzz)
target_compile_options(fuzz_scenario PRIVATE ${_fuzz_compile_options})
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_compile_definitions(fuzz_scenario
                           PRIVATE VPC_FUZZ_BASE_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")

# The URDF reader with its collision shapes, and the mesh reader: the library's headers alone
# (assimp, tinyxml2 and urdfdom are Debian's builds, linked as they are).
add_executable(fuzz_urdf fuzz_urdf.cpp)
target_compile_definitions(fuzz_urdf
                           PRIVATE VPC_FUZZ_MESH_DIR="${CMAKE_CURRENT_SOURCE_DIR}/seeds_mesh")
add_executable(fuzz_mesh fuzz_mesh.cpp)
foreach(_target fuzz_urdf fuzz_mesh)
  target_link_libraries(${_target} PRIVATE vpc::vpc)
  target_compile_options(${_target} PRIVATE ${_fuzz_compile_options})
  target_link_options(${_target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
