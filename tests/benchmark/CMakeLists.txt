# vpc_bench: every bench_*.cpp of this folder in one Google Benchmark executable.
find_package(benchmark CONFIG REQUIRED)
file(GLOB _vpc_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# The controller benchmarks replay the paper's scenario files: they need the scenario reader
# (vpc_app, yaml-cpp), which exists only with VPC_BUILD_APPS.
if(NOT TARGET vpc_app)
  list(FILTER _vpc_bench_sources EXCLUDE REGEX "/bench_(controller|scaling|ipopt)\\.cpp$")
  message(STATUS "vpc_bench: without the controller benchmarks (they need VPC_BUILD_APPS=ON)")
endif()
# IPOPT, the peer solver of BM_ControllerStepIpopt: vpc_bench only (the library never links it).
set(_vpc_bench_ipopt OFF)
if(TARGET vpc_app)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
  endif()
  if(IPOPT_FOUND)
    set(_vpc_bench_ipopt ON)
    message(STATUS "vpc_bench: with the IPOPT peer benchmarks (IPOPT ${IPOPT_VERSION})")
  else()
    list(FILTER _vpc_bench_sources EXCLUDE REGEX "/bench_ipopt\\.cpp$")
    message(STATUS "vpc_bench: without the IPOPT peer benchmarks (pkg-config finds no ipopt; "
                   "Debian: coinor-libipopt-dev)")
  endif()
endif()
if(_vpc_bench_sources)
  add_executable(vpc_bench ${_vpc_bench_sources})
  # One translation unit (VPC_UNITY_BUILD): the vpc headers cost each one 30-40 s of GCC's time.
  # Names at file scope, anonymous namespaces included, must differ between the bench_*.cpp.
  if(VPC_UNITY_BUILD)
    set_target_properties(vpc_bench PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  target_link_libraries(vpc_bench PRIVATE vpc::compiled vpc_warnings benchmark::benchmark_main)
  target_include_directories(vpc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(vpc_bench PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
  if(TARGET vpc_app)
    target_link_libraries(vpc_bench PRIVATE vpc_app)
    target_compile_definitions(vpc_bench
                               PRIVATE VPC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
  endif()
  if(_vpc_bench_ipopt)
    target_link_libraries(vpc_bench PRIVATE PkgConfig::IPOPT)
  endif()
  if(VPC_BUILD_TESTS)
    # Smoke run: every benchmark executes once, so a broken benchmark fails the suite. The
    # controller benchmarks replay 1 state of a 0.5 s recording instead of 16 of 4 s; the scaling
    # sweep records 0.5 s of each setting's loop with a 50 ms step deadline.
    add_test(NAME vpc_bench_smoke COMMAND vpc_bench --benchmark_min_time=0.001
                                          --benchmark_format=json --benchmark_out=/dev/null)
    set_tests_properties(
      vpc_bench_smoke
      PROPERTIES TIMEOUT 600 ENVIRONMENT
                 "VPC_BENCH_STATES=1;VPC_BENCH_RECORD_SECONDS=0.5;VPC_BENCH_SCALING_STATES=1;VPC_BENCH_SCALING_SECONDS=0.5;VPC_BENCH_SCALING_DEADLINE=0.05")
  endif()
endif()
