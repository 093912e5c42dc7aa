# vpc_bench: every bench_*.cpp of this folder in one Google Benchmark executable.
find_package(benchmark CONFIG REQUIRED)
file(GLOB _vpc_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(_vpc_bench_sources)
  add_executable(vpc_bench ${_vpc_bench_sources})
  target_link_libraries(vpc_bench PRIVATE vpc::vpc vpc_warnings benchmark::benchmark_main)
  target_include_directories(vpc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(vpc_bench PRIVATE VPC_MODELS_DIR="${VPC_MODELS_DIR}")
  if(VPC_BUILD_TESTS)
    # Smoke run: every benchmark executes once, so a broken benchmark fails the suite.
    add_test(NAME vpc_bench_smoke COMMAND vpc_bench --benchmark_min_time=0.001
                                          --benchmark_format=json --benchmark_out=/dev/null)
    set_tests_properties(vpc_bench_smoke PROPERTIES TIMEOUT 600)
  endif()
endif()
