find_package(GTest REQUIRED)
include(GoogleTest)

# One test file per header (tests/<name>_test.cpp), one test binary per label. Most of the
# compile time is the instantiation of the same templates (the closed loop, its AutoDiff
# Jacobian, the CVODE driver) in every file, so the files of a binary are compiled as a unity
# build in ADRC_TEST_UNITY_BATCH-sized batches: each template is instantiated once per batch,
# and two batches keep both cores of the CI machine busy.
set(ADRC_TEST_UNITY_BATCH 7 CACHE STRING "test files per unity-build TU (0 = one TU per binary)")
function(adrc_test_binary name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON
                        UNITY_BUILD_BATCH_SIZE ${ADRC_TEST_UNITY_BATCH})
  target_link_libraries(${name} PRIVATE GTest::gtest_main adrc_warnings)
endfunction()

set(ADRC_CORE_TESTS
  saturation play_operator plant butterworth sliding_mode_observer reference controller
  validation autodiff cascade_analysis sampled_controller float emulated_plant ladrc pid
  describing_function play_inverse ladrc_play_inverse shortest_double)
list(TRANSFORM ADRC_CORE_TESTS APPEND _test.cpp)
adrc_test_binary(adrc_core_tests ${ADRC_CORE_TESTS})
target_link_libraries(adrc_core_tests PRIVATE adrc::adrc)
gtest_discover_tests(adrc_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# The tuner on NLopt (adrc/sim/tuner.hpp), on problems with known optima.
find_path(ADRC_NLOPT_INCLUDE_DIR nlopt.hpp)
find_library(ADRC_NLOPT_CXX_LIBRARY nlopt_cxx)
if(ADRC_NLOPT_INCLUDE_DIR AND ADRC_NLOPT_CXX_LIBRARY)
  add_executable(tuner_test tuner_test.cpp)
  target_include_directories(tuner_test SYSTEM PRIVATE ${ADRC_NLOPT_INCLUDE_DIR})
  target_link_libraries(tuner_test PRIVATE adrc::adrc ${ADRC_NLOPT_CXX_LIBRARY} GTest::gtest_main adrc_warnings)
  gtest_discover_tests(tuner_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endif()

# The committed fuzz corpus, replayed through each target's entry point (no libFuzzer needed).
add_executable(fuzz_numerics_replay fuzz/fuzz_numerics.cpp fuzz/replay_main.cpp)
target_link_libraries(fuzz_numerics_replay PRIVATE adrc::adrc adrc_warnings)
add_test(NAME fuzz.numerics.corpus
         COMMAND fuzz_numerics_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/numerics)
set_tests_properties(fuzz.numerics.corpus PROPERTIES LABELS fuzz)

# Packaging: install the tree and build a consumer project against it with find_package.
add_test(NAME packaging.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DADRC_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(packaging.find_package_consumer PROPERTIES LABELS packaging TIMEOUT 300)

# The CVODE harness and the paper runs.
if(TARGET adrc_sim)
  set(ADRC_SIM_TESTS cvode_integrator simulate recorder regression sampled_simulation monte_carlo
                     long_run oracle estimates improved)
  list(TRANSFORM ADRC_SIM_TESTS APPEND _test.cpp)
  adrc_test_binary(adrc_sim_tests ${ADRC_SIM_TESTS})
  target_link_libraries(adrc_sim_tests PRIVATE adrc_runs)
  gtest_discover_tests(adrc_sim_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-LongRun.*"
                       PROPERTIES LABELS sim TIMEOUT 300)
  # One hour of simulated time: stability and no drift (label "long"; a few seconds).
  gtest_discover_tests(adrc_sim_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "LongRun.*"
                       PROPERTIES LABELS long TIMEOUT 900)
  # The summary JSON of every example smoke run is valid JSON with the specified keys.
  set(ADRC_SMOKE_RUNS fig08_tracking_d0001:fig08_tracking_d0.001 fig09_tracking_d001:fig09_tracking_d0.01
      fig11_regulation_d0001:fig11_regulation_d0.001 fig13_regulation_d001:fig13_regulation_d0.01
      fig10_tracking_d0001_exp:fig10_tracking_d0.001_exp fig11_regulation_d0001_exp:fig11_regulation_d0.001_exp
      fig12_tracking_d001_exp:fig12_tracking_d0.01_exp fig13_regulation_d001_exp:fig13_regulation_d0.01_exp)
  foreach(pair IN LISTS ADRC_SMOKE_RUNS)
    string(REPLACE ":" ";" pair "${pair}")
    list(GET pair 0 ex)
    list(GET pair 1 run)
    add_test(NAME example.${ex}.summary_json_keys
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
              ${PROJECT_BINARY_DIR}/examples/smoke/summary/${run}.json)
    set_tests_properties(example.${ex}.summary_json_keys PROPERTIES LABELS example
                         FIXTURES_REQUIRED smoke_${ex})
  endforeach()
endif()

# The command-line tools from the shell: exit codes, messages, no partial output.
add_test(NAME cli.gap_crossings
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gap_crossings_test.sh ${PROJECT_SOURCE_DIR}/scripts/gap_crossings.py
          ${CMAKE_CURRENT_BINARY_DIR}/cli-gap-crossings)
set_tests_properties(cli.gap_crossings PROPERTIES LABELS cli)
add_test(NAME cli.gap_observability
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gap_observability_test.sh ${PROJECT_SOURCE_DIR}/scripts/gap_observability.py
          ${CMAKE_CURRENT_BINARY_DIR}/cli-gap-observability)
set_tests_properties(cli.gap_observability PROPERTIES LABELS cli)
add_test(NAME cli.creep_at_rest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/creep_at_rest_test.sh ${PROJECT_SOURCE_DIR}/scripts/creep_at_rest.py
          ${CMAKE_CURRENT_BINARY_DIR}/cli-creep-at-rest)
set_tests_properties(cli.creep_at_rest PROPERTIES LABELS cli)
add_test(NAME cli.stage_windows
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/stage_windows_test.sh ${PROJECT_SOURCE_DIR}/scripts/stage_windows.py
          ${CMAKE_CURRENT_BINARY_DIR}/cli-stage-windows)
set_tests_properties(cli.stage_windows PROPERTIES LABELS cli)
add_test(NAME cli.mc_goals
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mc_goals_test.sh ${PROJECT_SOURCE_DIR}/scripts/mc_goals.py
          ${CMAKE_CURRENT_BINARY_DIR}/cli-mc-goals)
set_tests_properties(cli.mc_goals PROPERTIES LABELS cli)
if(TARGET adrc-sim)
  add_test(NAME cli.gap_estimate
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gap_estimate_test.sh $<TARGET_FILE:adrc-sim>
            ${CMAKE_CURRENT_BINARY_DIR}/cli-gap-estimate)
  set_tests_properties(cli.gap_estimate PROPERTIES LABELS cli)
endif()
if(TARGET adrc-montecarlo)
  add_test(NAME cli.montecarlo
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/montecarlo_cli_test.sh
            $<TARGET_FILE:adrc-montecarlo> ${CMAKE_CURRENT_BINARY_DIR}/cli-montecarlo)
  set_tests_properties(cli.montecarlo PROPERTIES LABELS cli TIMEOUT 300)
endif()
if(TARGET adrc-sim AND TARGET adrc-montecarlo)
  add_test(NAME cli.mc_rerun
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mc_rerun_test.sh ${PROJECT_SOURCE_DIR}/scripts/mc_rerun.py
            $<TARGET_FILE:adrc-montecarlo> $<TARGET_FILE:adrc-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-mc-rerun)
  set_tests_properties(cli.mc_rerun PROPERTIES LABELS cli TIMEOUT 300)
endif()
if(TARGET adrc-tune AND TARGET adrc-sim AND TARGET adrc-montecarlo)
  add_test(NAME cli.tune
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/tune_cli_test.sh
            $<TARGET_FILE:adrc-tune> $<TARGET_FILE:adrc-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-tune
            $<TARGET_FILE:adrc-montecarlo>)
  set_tests_properties(cli.tune PROPERTIES LABELS cli TIMEOUT 300)
endif()
if(TARGET adrc-sim)
  add_executable(scenario_test scenario_test.cpp)
  target_include_directories(scenario_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(scenario_test PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(scenario_test PRIVATE adrc_runs nlohmann_json::nlohmann_json GTest::gtest_main adrc_warnings)
  gtest_discover_tests(scenario_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
  add_executable(fuzz_scenario_replay fuzz/fuzz_scenario.cpp fuzz/replay_main.cpp)
  target_include_directories(fuzz_scenario_replay PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fuzz_scenario_replay PRIVATE adrc_runs nlohmann_json::nlohmann_json adrc_warnings)
  add_test(NAME fuzz.scenario.corpus
           COMMAND fuzz_scenario_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/scenario)
  set_tests_properties(fuzz.scenario.corpus PROPERTIES LABELS fuzz)
  add_test(NAME cli.sim
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_cli_test.sh
            $<TARGET_FILE:adrc-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-sim)
  set_tests_properties(cli.sim PROPERTIES LABELS cli TIMEOUT 300)
  add_test(NAME cli.tune_round
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/tune_round_test.sh ${PROJECT_SOURCE_DIR}/scripts/tune_round.sh
            $<TARGET_FILE:adrc-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-tune-round)
  set_tests_properties(cli.tune_round PROPERTIES LABELS cli TIMEOUT 120)
endif()
