# vpc_compiled (vpc::compiled): the project's own programs, tests and benchmarks link the library
# compiled once instead of header-only (include/vpc/core/compiled.hpp). Every translation unit that
# links it gets VPC_COMPILED, so its vpc headers bring declarations only: 3-4 s of GCC per unit
# instead of 25-30 s for <vpc/vpc.hpp>. The definitions are compiled here, in one translation
# unit, include/vpc/compiled.hxx, the file a user compiles to do the same: its functions inline
# into each other as they do header-only, so the benchmarks measure what a header-only user runs.
# It must include every .hxx: a missing one fails the configure.
file(GLOB _vpc_hxx RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/vpc/*/*.hxx)
file(STRINGS ${PROJECT_SOURCE_DIR}/include/vpc/compiled.hxx _vpc_listed
     REGEX "^#include <vpc/.*\\.hxx>")
foreach(_h ${_vpc_hxx})
  if(NOT "#include <${_h}>" IN_LIST _vpc_listed)
    message(FATAL_ERROR "include/vpc/compiled.hxx: no #include <${_h}>; expected every .hxx")
  endif()
endforeach()
set(_vpc_unit ${PROJECT_BINARY_DIR}/compiled/vpc_compiled.cpp)
file(GENERATE OUTPUT ${_vpc_unit} CONTENT "#include <vpc/compiled.hxx>\n")
add_library(vpc_compiled STATIC ${_vpc_unit})
add_library(vpc::compiled ALIAS vpc_compiled)
target_compile_definitions(vpc_compiled PUBLIC VPC_COMPILED)
target_link_libraries(vpc_compiled PUBLIC vpc::vpc PRIVATE vpc_warnings)
