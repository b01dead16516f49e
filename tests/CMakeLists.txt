find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per header, as tests/<name>_test.cpp.
set(ADRC_CORE_TESTS
  saturation play_operator plant butterworth sliding_mode_observer reference controller
  validation autodiff cascade_analysis sampled_controller float emulated_plant)
foreach(name IN LISTS ADRC_CORE_TESTS)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE adrc::adrc GTest::gtest_main adrc_warnings)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endforeach()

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
  foreach(name cvode_integrator simulate recorder regression sampled_simulation monte_carlo)
    add_executable(${name}_test ${name}_test.cpp)
    target_link_libraries(${name}_test PRIVATE adrc::sim GTest::gtest_main adrc_warnings)
    gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sim TIMEOUT 300)
  endforeach()
  # One hour of simulated time: stability and no drift (label "long"; a few seconds).
  add_executable(long_run_test long_run_test.cpp)
  target_link_libraries(long_run_test PRIVATE adrc::sim GTest::gtest_main adrc_warnings)
  gtest_discover_tests(long_run_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long TIMEOUT 900)
  # The summary JSON of an example is valid JSON with the specified keys.
  add_test(NAME example.summary_json_keys
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
            ${PROJECT_BINARY_DIR}/examples/smoke/summary/fig08_tracking_d0.001.json)
  set_tests_properties(example.summary_json_keys PROPERTIES LABELS example
                       FIXTURES_REQUIRED smoke_fig08_tracking_d0001)
endif()

# The command-line tools from the shell: exit codes, messages, no partial output.
if(TARGET adrc-montecarlo)
  add_test(NAME cli.montecarlo
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/montecarlo_cli_test.sh
            $<TARGET_FILE:adrc-montecarlo> ${CMAKE_CURRENT_BINARY_DIR}/cli-montecarlo)
  set_tests_properties(cli.montecarlo PROPERTIES LABELS cli TIMEOUT 300)
endif()
if(TARGET adrc-sim)
  add_executable(scenario_test scenario_test.cpp)
  target_include_directories(scenario_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(scenario_test PRIVATE ADRC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(scenario_test PRIVATE adrc::sim nlohmann_json::nlohmann_json GTest::gtest_main adrc_warnings)
  gtest_discover_tests(scenario_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
  add_test(NAME cli.sim
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_cli_test.sh
            $<TARGET_FILE:adrc-sim> ${CMAKE_CURRENT_BINARY_DIR}/cli-sim)
  set_tests_properties(cli.sim PROPERTIES LABELS cli TIMEOUT 300)
endif()
