# The scenario reader of vpc_run (apps/scenario/scenario.hpp, in the library vpc_app); needs the apps
# folder (VPC_BUILD_APPS).
if(TARGET vpc_app)
  vpc_add_test(test_scenario test_scenario.cpp test_scenario_errors.cpp test_scenario_robots.cpp
               test_scenario_clearances.cpp)
  target_link_libraries(test_scenario PRIVATE vpc_app)
  if(VPC_UNITY_BUILD)  # one translation unit: the vpc headers are compiled once
    set_target_properties(test_scenario PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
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
  # One malformed file per case: exit code 2 and one line `<file>: <key.path>: <problem>`.
  # bad_case(<name> <expected text>...): runs vpc_run on bad/<name>.yaml.
  function(bad_case name)
    vpc_run_test(${name} 2 "${_bad}/${name}.yaml" "${ARGN}")
  endfunction()
  # YAML syntax, and files that are not one mapping.
  vpc_run_test(syntax_error 2 "${_bad}/syntax.yaml" "syntax.yaml:;YAML syntax error")
  bad_case(lone_comma "lone_comma.yaml:1:1: YAML syntax error: unexpected ','")
  bad_case(empty "empty.yaml: (root): the file holds no YAML mapping")
  bad_case(scalar "scalar.yaml: (root): expected a mapping of the scenario's keys"
           "got the scalar 'just a sentence")
  bad_case(list "list.yaml: (root): expected a mapping of the scenario's keys" "got a list")
  bad_case(two_documents "two_documents.yaml: the file holds several YAML documents"
           "a second one starts at line 8")
  bad_case(duplicate_key "duplicate_key.yaml: controller.horizon: duplicate key (line 10)")
  # Missing and unknown keys, with the nearest valid key.
  bad_case(missing_arms "missing_arms.yaml: arms: missing required key")
  bad_case(unknown_key "unknown_key.yaml: controller.horizn: unknown key; did you mean 'horizon'?")
  bad_case(unknown_key_top "unknown_key_top.yaml: controler: unknown key; did you mean 'controller'?")
  bad_case(unknown_key_constraints
           "unknown_key_constraints.yaml: controller.constraints.terminl: unknown key; did you mean 'terminal'?")
  bad_case(unknown_key_deep
           "unknown_key_deep.yaml: arms[0].target.square.dept: unknown key; did you mean 'depth'? (line 5)")
  bad_case(misplaced_key "misplaced_key.yaml: horizon: unknown key here; it is a key of controller")
  bad_case(control_chars "control_chars.yaml: controller. [31mhorizon: unknown key")
  # Wrong types and sizes.
  bad_case(string_for_number
           "string_for_number.yaml: controller.dt: expected a number (or an expression such as 3*pi/8), got the string 'fast'")
  bad_case(map_for_list "map_for_list.yaml: q_init: expected a list of numbers, got a mapping")
  bad_case(list_for_map "list_for_map.yaml: simulation: expected a mapping, got a list")
  bad_case(string_for_bool
           "string_for_bool.yaml: controller.constraints.terminal: expected true or false, got 'maybe'")
  bad_case(unknown_choice "unknown_choice.yaml: controller.model: unknown value 'rk4'"
           "did you mean 'local_rk4'?")
  bad_case(horizon_fraction "horizon_fraction.yaml: controller.horizon: expected an integer, got '2.5'")
  bad_case(q_init_length "q_init_length.yaml: q_init: expected 7 values, got 6")
  bad_case(image_min_length "image_min_length.yaml: controller.image_min: expected 2 values, got 3")
  # Values out of range, not finite, or beyond the size limits.
  bad_case(horizon_zero "horizon_zero.yaml: controller.horizon: value 0 is out of range; expected 1 .. 100")
  bad_case(horizon_huge "horizon_huge.yaml: controller.horizon: value 1000000000 is out of range; expected 1 .. 100"
           "grow as horizon squared")
  bad_case(dt_zero "dt_zero.yaml: controller.dt: value 0 is out of range; expected > 0 s")
  bad_case(dt_negative "dt_negative.yaml: controller.dt: value -0.05 is out of range; expected > 0 s")
  bad_case(out_of_range "out_of_range.yaml: controller.d_min: value -0.1 is out of range; expected >= 0 m")
  bad_case(image_bounds_reversed
           "image_bounds_reversed.yaml: controller.image_min[0]: image_min[0] = 4 must be < image_max[0] = -4")
  bad_case(terminal_tolerance_negative
           "terminal_tolerance_negative.yaml: controller.terminal_tolerance: value -0.5 is out of range; expected >= 0")
  bad_case(joint_noise_negative
           "joint_noise_negative.yaml: controller.joint_noise_std: value -0.0001 is out of range; expected >= 0 rad")
  bad_case(nan_value "nan_value.yaml: controller.d_min: expected a finite number, got '.nan'")
  bad_case(inf_value "inf_value.yaml: simulation.duration: expected a finite number, got '.inf'")
  bad_case(overflow_value "overflow_value.yaml: controller.link_radius: cannot evaluate '1e999': the result is not finite")
  bad_case(joint_beyond_limits
           "joint_beyond_limits.yaml: q_init[3]: joint r_elbow_flex_joint = 1 rad is outside the model's limits [-2.3213, 0]")
  bad_case(duration_huge "duration_huge.yaml: simulation.duration: duration 1000000000 s is 20000000000 periods"
           "a run has at most 100000")
  bad_case(dt_above_duration
           "dt_above_duration.yaml: controller.dt: duration 10 s (the default) is shorter than one period controller.dt = 20 s")
  # The model file: missing, a folder, not a URDF, without the link or without a joint.
  bad_case(missing_model "missing_model.yaml: model_file: model file '"
           "no_such_robot.urdf' does not exist")
  bad_case(model_is_folder "model_is_folder.yaml: model_file: model file '" "is a folder, not a file")
  bad_case(broken_urdf "broken_urdf.yaml: model_file: model file '" "broken.urdf' is not a valid URDF robot: Error reading end tag.")
  bad_case(unknown_link "unknown_link.yaml: arms[0].camera_link: cannot build the chain" "tip link 'r_camera' not found")
  bad_case(no_joint_chain "no_joint_chain.yaml: arms[0].camera_link: the chain torso_lift_link -> torso_lift_link has no moving joint")
  # The robots: a model file per arm, their places, camera axes, packages and SRDF files; the
  # clearances (a link the arm does not have is refused before the run starts).
  bad_case(no_arm_model "no_arm_model.yaml: arms[1].model_file: missing required key: there is no top-level model_file")
  bad_case(base_links_unplaced "base_links_unplaced.yaml: arms[1].base_link: base link 'torso_lift_link' differs from arms[0].base_link 'base_link' and neither arm has a base_pose")
  bad_case(missing_package "missing_package.yaml: packages.ur_description: folder '" "no_such_folder' does not exist (resolved relative to the scenario's directory)")
  bad_case(camera_axes_auto "camera_axes_auto.yaml: arms[0].camera_link: tip link 'ee_link' is not named as an optical frame" "arms[0].camera_axes: optical")
  bad_case(srdf_unknown_link "srdf_unknown_link.yaml: arms[0].srdf: SRDF '" "ur5_typo.srdf', line 4: <disable_collisions> link2 = 'forarm_link' is not a link of the robot")
  bad_case(clearance_unknown_arm "clearance_unknown_arm.yaml: clearances[0].arm: unknown arm 'rihgt'; the arms are right; did you mean 'right'?")
  bad_case(clearance_unknown_link "clearance_unknown_link.yaml: clearances[0]: no arm 1 has a link 'r_forarm_link' with collision geometry")
  vpc_run_test(missing_file 2 "${_bad}/nonexistent.yaml" "nonexistent.yaml: the scenario file does not exist")
  vpc_run_test(folder_as_file 2 "${_bad}" "bad: the scenario file is a folder, not a file")

  # Generated cases, too large or too deep to keep as files: a 1.1 MB file, 600 nested lists,
  # a 100001-value q_init, a target of 101 points and 101 obstacles.
  set(_gen ${CMAKE_CURRENT_BINARY_DIR}/bad)
  set(_arm "model_file: ${VPC_MODELS_DIR}/pr2_arms.urdf\narms:\n  - {name: right, base_link: torso_lift_link, camera_link: r_camera_optical_frame,\n     target: {square: {side: 0.1, depth: 1.0}}}\nq_star: [-0.2, 0, 0, 0, 0, 0, 0]\n")
  string(REPEAT "# a scenario file far larger than any real one\n" 24000 _text)
  file(WRITE ${_gen}/huge_file.yaml "${_text}")
  string(REPEAT "[" 600 _open)
  string(REPEAT "]" 600 _close)
  file(WRITE ${_gen}/deep_nesting.yaml "model_file: ${_open}${_close}\n")
  string(REPEAT "0, " 100000 _text)
  file(WRITE ${_gen}/huge_list.yaml "${_arm}q_init: [${_text}0]\n")
  string(REPEAT "[2, 0, 0], " 100 _text)
  string(REPLACE "{square: {side: 0.1, depth: 1.0}}" "{points: [${_text}[2, 0, 0.1]]}" _points "${_arm}")
  file(WRITE ${_gen}/too_many_points.yaml "${_points}q_init: [0, 0, 0, 0, 0, 0, 0]\n")
  string(REPEAT "  - sphere: {center: [1, 0, 0]}\n" 101 _text)
  file(WRITE ${_gen}/too_many_obstacles.yaml "${_arm}q_init: [0, 0, 0, 0, 0, 0, 0]\nobstacles:\n${_text}")
  vpc_run_test(huge_file 2 "${_gen}/huge_file.yaml" "huge_file.yaml: the scenario file is larger than 1 MiB, the limit")
  vpc_run_test(deep_nesting 2 "${_gen}/deep_nesting.yaml"
               "deep_nesting.yaml:1:;YAML syntax error: the document is nested more than 499 levels deep")
  vpc_run_test(huge_list 2 "${_gen}/huge_list.yaml" "huge_list.yaml: q_init: expected 7 values, got 100001")
  vpc_run_test(too_many_points 2 "${_gen}/too_many_points.yaml"
               "too_many_points.yaml: arms[0].target.points: 101 points; a target has at most 100")
  vpc_run_test(too_many_obstacles 2 "${_gen}/too_many_obstacles.yaml"
               "too_many_obstacles.yaml: obstacles: 101 obstacles; a scenario has at most 100")
  vpc_run_test(bad_option 2 "--frobnicate" "unknown option '--frobnicate'")
  vpc_run_test(bad_override 2
               "${PROJECT_SOURCE_DIR}/examples/scenarios/5.2-collision-free.yaml;--set;controller.horizon=0"
               "controller.horizon")
  vpc_run_test(bad_override_index 2
               "${PROJECT_SOURCE_DIR}/examples/scenarios/5.2-collision-free.yaml;--set;arms[99999999999999999999].name=x"
               "5.2-collision-free.yaml: arms: --set: '99999999999999999999' is not an index of this list of 2 entries")
  # A short run of section 5.1 writes every output (not converged in 0.5 s: exit code 1).
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/run-5.1)
  vpc_run_test(writes_outputs 1
               "${PROJECT_SOURCE_DIR}/examples/scenarios/5.1-model-comparison.yaml;--out;${_out};--set;simulation.duration=0.5;--quiet"
               "did not converge" ${_out}/log.csv ${_out}/scenario.json ${_out}/summary.json
               ${_out}/model_errors.csv ${_out}/features_arm0.png ${_out}/joints.png
               ${_out}/distances.png ${_out}/arms_3d.png ${_out}/model_errors.png)
  # summary.json counts what the solver did: in the first 0.5 s of section 5.2 the arms are
  # apart, and every solve is done arm by arm (SolverStrategy::arms = ArmSplit::WhileApart). The
  # deadline out of reach: the step budget ends every step, whatever the machine's load.
  set(_out52 ${CMAKE_CURRENT_BINARY_DIR}/run-5.2)
  vpc_run_test(counts_separated_solves 1
               "${PROJECT_SOURCE_DIR}/examples/scenarios/5.2-collision-free.yaml;--out;${_out52};--set;simulation.duration=0.5;--set;solver.max_time_s=1;--quiet"
               "did not converge" ${_out52}/summary.json)
  set_tests_properties(vpc_run_counts_separated_solves PROPERTIES FIXTURES_SETUP run_5_2)
  # Two UR5 arms placed on one cell: vpc_run writes each arm's self-collision list, and a second
  # run reads the first arm's back (srdf).
  set(_ur5 ${CMAKE_CURRENT_BINARY_DIR}/run-two-ur5)
  vpc_run_test(writes_self_collision 0
               "${CMAKE_CURRENT_SOURCE_DIR}/two_ur5.yaml;--out;${_ur5};--quiet;--no-plots"
               "" ${_ur5}/self_collision_west.srdf ${_ur5}/self_collision_east.srdf
               ${_ur5}/summary.json)
  set_tests_properties(vpc_run_writes_self_collision PROPERTIES FIXTURES_SETUP run_two_ur5)
  vpc_run_test(reads_self_collision 0
               "${CMAKE_CURRENT_SOURCE_DIR}/two_ur5.yaml;--out;${_ur5}-srdf;--quiet;--no-plots;--set;arms[0].srdf=${_ur5}/self_collision_west.srdf"
               "" ${_ur5}-srdf/self_collision_west.srdf)
  set_tests_properties(vpc_run_reads_self_collision PROPERTIES FIXTURES_REQUIRED run_two_ur5
                                                               FIXTURES_SETUP run_two_ur5_srdf)
  # The shipped UR5 scenarios and the three-arm one converge with no ground-truth violation on
  # the URDF's shapes (exit code 0). The deadline of 1 s per step lets the evaluation cap end
  # every solve, so the verdict does not depend on the machine's load.
  foreach(_ur5_file ur5-harvest-two-arms ur5-crossing three-arms)
    set(_ur5_out ${CMAKE_CURRENT_BINARY_DIR}/run-${_ur5_file})
    vpc_run_test(${_ur5_file} 0
                 "${PROJECT_SOURCE_DIR}/examples/scenarios/${_ur5_file}.yaml;--out;${_ur5_out};--quiet;--no-plots;--set;solver.max_time_s=1.0"
                 "" ${_ur5_out}/summary.json)
    set_tests_properties(vpc_run_${_ur5_file} PROPERTIES TIMEOUT 600)
  endforeach()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME vpc_run_summary_counters
             COMMAND ${Python3_EXECUTABLE} -c
                     "import json,sys; s=json.load(open(sys.argv[1])); c=s['solver_counters']; assert c['separated_solves'] >= s['steps'] > 0 and c['separated_fallbacks'] == 0 and c['coupled_holds'] == 0 and c['evaluations'] > 0 and c['stalls'] == 0 and s['stuck_steps'] == 0, c"
                     ${_out52}/summary.json)
    set_tests_properties(vpc_run_summary_counters PROPERTIES FIXTURES_REQUIRED run_5_2)
    # The list read back is the list the controller uses: the second run writes the same file,
    # and its scenario.json holds the SRDF's pairs for west only.
    add_test(NAME vpc_run_self_collision_round_trip
             COMMAND ${Python3_EXECUTABLE} -c
                     "import json,sys; a=open(sys.argv[1]).read(); b=open(sys.argv[2]).read(); assert a == b and a.count('<disable_collisions') > 5, (a, b); s=json.load(open(sys.argv[3])); w, e = s['arms']; assert w['srdf'] == sys.argv[1] and len(w['self_disabled']) == a.count('<disable_collisions') and e['self_disabled'] is None, s['arms']"
                     ${_ur5}/self_collision_west.srdf ${_ur5}-srdf/self_collision_west.srdf
                     ${_ur5}-srdf/scenario.json)
    set_tests_properties(vpc_run_self_collision_round_trip
                         PROPERTIES FIXTURES_REQUIRED "run_two_ur5;run_two_ur5_srdf")
  endif()
endif()

# The campaign of vpc_campaign (apps/campaign/campaign.hpp) and the ground-truth checker it shares with
# vpc_run (apps/common/ground_truth.hpp): the generator, the ground-truth counters, reproducible runs.
if(TARGET vpc_app)
  vpc_add_test(test_campaign test_campaign.cpp test_campaign_merge.cpp)
  target_link_libraries(test_campaign PRIVATE vpc_app)
  if(VPC_UNITY_BUILD)  # one translation unit: the controller's headers are compiled once
    set_target_properties(test_campaign PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  target_compile_definitions(test_campaign
                             PRIVATE VPC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
endif()
# Loops of the scenario files whose controller's clock cuts chosen steps (test_cut_steps.cpp).
if(TARGET vpc_app)
  vpc_add_test(test_cut_steps test_cut_steps.cpp)
  target_link_libraries(test_cut_steps PRIVATE vpc_app)
  target_compile_definitions(test_cut_steps
                             PRIVATE VPC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/examples/scenarios")
endif()
# vpc_campaign: a short campaign that must finish with no ground-truth violation and write
# campaign.json, and the command line (apps/vpc_campaign.cpp).
if(TARGET vpc_campaign)
  function(vpc_campaign_test name rc args expect)
    add_test(NAME vpc_campaign_${name}
             COMMAND ${CMAKE_COMMAND} -DVPC_RUN=$<TARGET_FILE:vpc_campaign> "-DARGS=${args}"
                     -DRC=${rc} "-DEXPECT=${expect}" "-DFILES=${ARGN}" -P
                     ${CMAKE_CURRENT_SOURCE_DIR}/run_vpc_run.cmake)
  endfunction()
  set(_campaign ${CMAKE_CURRENT_BINARY_DIR}/campaign-short)
  vpc_campaign_test(short 0 "--n;8;--jobs;2;--seed;1;--duration;2;--quiet;--out;${_campaign}"
                    "d_min 0, joint limits 0, velocity bound 0" ${_campaign}/campaign.json
                    ${_campaign}/runs.csv)
  set_tests_properties(vpc_campaign_short PROPERTIES TIMEOUT 1200)
  # Every option is read: a campaign says its runs, seed, threads and time per target; a replay
  # (--only) its run and seed, and writes the run's scenario and step log.
  set(_pr2 ${VPC_MODELS_DIR}/pr2_arms.urdf)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/campaign-options)
  vpc_campaign_test(reads_options 0
                    "--n;2;--seed;5;--jobs;3;--duration;0.1;--model;${_pr2};--out;${_out}"
                    "vpc_campaign: 2 runs, seed 5, 3 thread(s), 0.1 s per target, deadline 1 s -> ${_out}"
                    ${_out}/campaign.json ${_out}/runs.csv ${_out}/targets.csv)
  vpc_campaign_test(replays_one_run 0
                    "--only;4;--seed;18446744073709551615;--duration;0.1;--quiet;--out;${_out}"
                    "vpc_campaign: run 4 of seed 18446744073709551615" ${_out}/run-4.json
                    ${_out}/run-4.csv)
  vpc_campaign_test(default_seed 0 "--only;0;--duration;0.1;--out;${_out}"
                    "vpc_campaign: run 0 of seed 1;\"seed\": 1," ${_out}/run-0.json)
  vpc_campaign_test(help 0 "--help" "usage: vpc_campaign [--n N]")
  # A bad command line is one line on stderr, naming the option and the expected value, and exit
  # code 2.
  vpc_campaign_test(bad_option 2 "--n;zero" "vpc_campaign: --n: expected an integer >= 1, got 'zero'")
  vpc_campaign_test(bad_n_zero 2 "--n;0" "vpc_campaign: --n: expected an integer >= 1, got '0'")
  vpc_campaign_test(bad_n_suffix 2 "--n;5x" "vpc_campaign: --n: expected an integer >= 1, got '5x'")
  vpc_campaign_test(bad_n_missing 2 "--n" "vpc_campaign: --n needs a value")
  vpc_campaign_test(bad_jobs 2 "--jobs;0" "vpc_campaign: --jobs: expected an integer in [1, 4096]")
  vpc_campaign_test(bad_seed_negative 2 "--seed;-1" "vpc_campaign: --seed: expected an integer in")
  vpc_campaign_test(bad_seed_huge 2 "--seed;99999999999999999999"
                    "vpc_campaign: --seed: expected an integer")
  vpc_campaign_test(bad_duration 2 "--duration;0"
                    "vpc_campaign: --duration: expected seconds per target in (0, 600]")
  vpc_campaign_test(bad_duration_nan 2 "--duration;nan" "vpc_campaign: --duration: expected seconds")
  vpc_campaign_test(bad_only 2 "--only;-2" "vpc_campaign: --only: expected a run index >= 0")
  vpc_campaign_test(bad_out 2 "--out;--quiet" "vpc_campaign: --out: expected a path")
  vpc_campaign_test(bad_unknown 2 "--frobnicate" "vpc_campaign: unknown option '--frobnicate'")
  vpc_campaign_test(bad_extra 2 "extra" "vpc_campaign: unknown option 'extra'")
  # Faults, deadline, sharding and merge (docs/campaigns.md): bad values are named, and two
  # faulted shards merge into one campaign.
  vpc_campaign_test(bad_seed_range 2 "--seed-range;5:5"
                    "vpc_campaign: --seed-range: expected A:B, scenarios A .. B-1 with 0 <= A < B")
  vpc_campaign_test(bad_n_and_seed_range 2 "--n;4;--seed-range;0:4"
                    "vpc_campaign: --n and --seed-range both given")
  vpc_campaign_test(bad_deadline 2 "--deadline;0"
                    "vpc_campaign: --deadline: expected seconds per controller step in (0, 60]")
  vpc_campaign_test(bad_arms 2 "--arms;in-turn"
                    "vpc_campaign: --arms: expected in_turn, while_apart or never, got 'in-turn'")
  vpc_campaign_test(bad_depth 2 "--depth;measured"
                    "vpc_campaign: --depth: expected real or desired, got 'measured'")
  vpc_campaign_test(bad_control_horizon 2 "--control-horizon;6"
                    "vpc_campaign: --control-horizon: expected an integer in [0, 5], got '6'")
  vpc_campaign_test(bad_fault_key 2 "--faults;--set;faults.occlusion=0.1"
                    "vpc_campaign: --set: unknown key 'faults.occlusion';occlusion_rate, occlusion_max_periods")
  vpc_campaign_test(bad_fault_value 2 "--set;faults.loss_rate=2"
                    "loss_rate = 2;expected a probability in [0, 1]")
  vpc_campaign_test(bad_set 2 "--set;controller.horizon=3" "vpc_campaign: --set: expected faults.KEY=VALUE")
  vpc_campaign_test(bad_merge_options 2 "--merge;a;b;--n;3"
                    "vpc_campaign: --merge takes the shards' folders, --out and --quiet only; got --n")
  vpc_campaign_test(bad_merge_missing 2 "--merge;${CMAKE_CURRENT_BINARY_DIR}/no-such-shard"
                    "no-such-shard/campaign.json: cannot read the file")
  set(_shards ${CMAKE_CURRENT_BINARY_DIR}/campaign-shards)
  vpc_campaign_test(faults_shard_a 0
                    "--seed-range;0:1;--faults;--duration;0.3;--jobs;1;--out;${_shards}/a"
                    "vpc_campaign: 1 runs, seed 1, 1 thread(s), 0.3 s per target, deadline 1 s, faults on"
                    ${_shards}/a/campaign.json)
  vpc_campaign_test(faults_shard_b 0
                    "--seed-range;1:2;--faults;--duration;0.3;--jobs;1;--out;${_shards}/b"
                    "(scenarios 1 .. 1)" ${_shards}/b/campaign.json)
  set_tests_properties(vpc_campaign_faults_shard_a vpc_campaign_faults_shard_b
                       PROPERTIES FIXTURES_SETUP campaign_shards)
  vpc_campaign_test(merges_shards 0 "--merge;${_shards}/b;${_shards}/a;--out;${_shards}/merged"
                    "vpc_campaign: merged 2 shard(s), scenarios [0, 2) of seed 1"
                    ${_shards}/merged/campaign.json ${_shards}/merged/runs.csv
                    ${_shards}/merged/targets.csv)
  set_tests_properties(vpc_campaign_merges_shards PROPERTIES FIXTURES_REQUIRED campaign_shards)
endif()
# vpc_stall_probe spins for the time asked and reports its stalls of both kinds; a bad command
# line is one line naming the option and the expected range, exit code 2.
if(TARGET vpc_stall_probe)
  function(vpc_stall_probe_test name rc args expect)
    add_test(NAME vpc_stall_probe_${name}
             COMMAND ${CMAKE_COMMAND} -DVPC_RUN=$<TARGET_FILE:vpc_stall_probe> "-DARGS=${args}"
                     -DRC=${rc} "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_vpc_run.cmake)
  endfunction()
  vpc_stall_probe_test(spins 0 "--seconds;0.3;--threshold;0.5"
                       "vpc_stall_probe: 0.3 s spun; ;stall(s) > 0.5 ms: ;with the thread's CPU time running")
  vpc_stall_probe_test(bad_seconds 2 "--seconds;0"
                       "vpc_stall_probe: --seconds: expected seconds in (0, 3600], got '0'")
  vpc_stall_probe_test(bad_threshold 2 "--threshold;x"
                       "vpc_stall_probe: --threshold: expected milliseconds in (0, 1000], got 'x'")
  vpc_stall_probe_test(bad_option 2 "--jobs;2" "vpc_stall_probe: unknown option '--jobs'")
endif()
