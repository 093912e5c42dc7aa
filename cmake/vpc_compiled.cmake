# vpc_compiled (vpc::compiled): the project's own programs, tests and benchmarks link the library
# compiled once instead of header-only (include/vpc/core/compiled.hpp). Every translation unit that
# links it gets VPC_COMPILED, so its vpc headers bring declarations only: 3-4 s of GCC per unit
# instead of 25-30 s for <vpc/vpc.hpp>. The definitions are compiled here, in one translation
# unit, include/vpc/compiled.hxx, the file a user compiles to do the same: its functions inline
# into each other as they do header-only, so the benchmarks measure what a header-only user runs.
# It must include every .hxx: a missing one fails the configure. Built only for a target that
# links it (EXCLUDE_FROM_ALL): a project that adds vpc with add_subdirectory() may link
# vpc::compiled too, or nothing is compiled.
file(GLOB _vpc_hxx RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/vpc/*/*.hxx)
file(STRINGS ${PROJECT_SOURCE_DIR}/include/vpc/compiled.hxx _vpc_listed
     REGEX "^#include <vpc/.*\\.hxx>")
foreach(_h ${_vpc_hxx})
  if(NOT "#include <${_h}>" IN_LIST _vpc_listed)
    message(FATAL_ERROR "include/vpc/compiled.hxx: no #include <${_h}>; expected every .hxx")
  endif()
endforeach()
# VPC_COMPILED_UNITS > 1 splits the definitions into that many translation units instead, in the
# order of the files, to build on several cores at once; calls between units then do not inline
# (the asan preset's choice: its build waits for this library, its speed does not matter).
set(VPC_COMPILED_UNITS 1 CACHE STRING "Translation units of vpc_compiled (1: vpc/compiled.hxx)")
if(NOT VPC_COMPILED_UNITS MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "VPC_COMPILED_UNITS = '${VPC_COMPILED_UNITS}'; expected an integer >= 1")
endif()
set(_vpc_units)
if(VPC_COMPILED_UNITS EQUAL 1)
  set(_src ${PROJECT_BINARY_DIR}/compiled/vpc_compiled.cpp)
  file(GENERATE OUTPUT ${_src} CONTENT "#include <vpc/compiled.hxx>\n")
  list(APPEND _vpc_units ${_src})
else()
  list(LENGTH _vpc_hxx _n)
  math(EXPR _per "(${_n} + ${VPC_COMPILED_UNITS} - 1) / ${VPC_COMPILED_UNITS}")
  set(_k 0)
  set(_content "")
  foreach(_h ${_vpc_hxx})
    string(APPEND _content "#include <${_h}>\n")
    math(EXPR _k "${_k} + 1")
    math(EXPR _last "${_k} % ${_per}")
    if(_last EQUAL 0 OR _k EQUAL _n)
      list(LENGTH _vpc_units _u)
      set(_src ${PROJECT_BINARY_DIR}/compiled/vpc_compiled_${_u}.cpp)
      file(GENERATE OUTPUT ${_src} CONTENT "${_content}")
      list(APPEND _vpc_units ${_src})
      set(_content "")
    endif()
  endforeach()
endif()
add_library(vpc_compiled STATIC EXCLUDE_FROM_ALL ${_vpc_units})
set_target_properties(vpc_compiled PROPERTIES UNITY_BUILD OFF)
add_library(vpc::compiled ALIAS vpc_compiled)
target_compile_definitions(vpc_compiled PUBLIC VPC_COMPILED)
target_link_libraries(vpc_compiled PUBLIC vpc::vpc PRIVATE vpc_warnings)
