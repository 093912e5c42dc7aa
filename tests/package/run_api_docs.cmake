# api_docs (tests/CMakeLists.txt): builds vpc_api_docs and fails on any Doxygen warning.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target vpc_api_docs
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "api_docs: the vpc_api_docs target failed (${rc})")
endif()
set(api ${BUILD_DIR}/docs/api)
if(NOT EXISTS ${api}/html/classvpc_1_1VpcController.html)
  message(FATAL_ERROR "api_docs: ${api}/html has no page for vpc::VpcController")
endif()
file(READ ${api}/warnings.log warnings)
if(NOT warnings STREQUAL "")
  message(FATAL_ERROR "api_docs: Doxygen warned (${api}/warnings.log):\n${warnings}")
endif()
