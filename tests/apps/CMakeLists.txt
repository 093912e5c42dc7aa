# Scenario reader of vpc_run (apps/scenario.hpp); needs the apps folder (VPC_BUILD_APPS).
if(TARGET vpc_app)
  vpc_add_test(test_scenario test_scenario.cpp)
  target_link_libraries(test_scenario PRIVATE vpc_app)
  target_compile_definitions(test_scenario
                             PRIVATE VPC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
endif()

# vpc_run: a malformed scenario is one clear line on stderr and exit code 2.
if(TARGET vpc_run)
  function(vpc_run_test name rc args expect)
    add_test(NAME vpc_run_${name}
             COMMAND ${CMAKE_COMMAND} -DVPC_RUN=$<TARGET_FILE:vpc_run> "-DARGS=${args}" -DRC=${rc}
                     "-DEXPECT=${expect}" "-DFILES=${ARGN}" -P
                     ${CMAKE_CURRENT_SOURCE_DIR}/run_vpc_run.cmake)
  endfunction()
  set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/bad)
  vpc_run_test(syntax_error 2 "${_bad}/syntax.yaml" "syntax.yaml:;YAML syntax error")
  vpc_run_test(unknown_key 2 "${_bad}/unknown_key.yaml"
               "unknown_key.yaml: controller.horizn: unknown key;did you mean 'horizon'")
  vpc_run_test(missing_model 2 "${_bad}/missing_model.yaml" "missing_model.yaml: model_file;no_such_robot.urdf")
  vpc_run_test(out_of_range 2 "${_bad}/out_of_range.yaml" "out_of_range.yaml: controller.d_min")
  vpc_run_test(missing_file 2 "${_bad}/nonexistent.yaml" "nonexistent.yaml")
  vpc_run_test(bad_option 2 "--frobnicate" "unknown option '--frobnicate'")
  vpc_run_test(bad_override 2
               "${PROJECT_SOURCE_DIR}/examples/scenarios/5.2-collision-free.yaml;--set;controller.horizon=0"
               "controller.horizon")
  # A short run of section 5.1 writes every output (not converged in 0.5 s: exit code 1).
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/run-5.1)
  vpc_run_test(writes_outputs 1
               "${PROJECT_SOURCE_DIR}/examples/scenarios/5.1-model-comparison.yaml;--out;${_out};--set;simulation.duration=0.5;--quiet"
               "did not converge" ${_out}/log.csv ${_out}/scenario.json ${_out}/summary.json
               ${_out}/model_errors.csv ${_out}/features_arm0.png ${_out}/joints.png
               ${_out}/distances.png ${_out}/arms_3d.png ${_out}/model_errors.png)
endif()
