# Example programs. gain_analysis needs only the core; the paper runs need adrc::sim.
add_executable(gain_analysis gain_analysis.cpp)
target_link_libraries(gain_analysis PRIVATE adrc::adrc adrc_warnings)
add_test(NAME example.gain_analysis COMMAND gain_analysis)
set_tests_properties(example.gain_analysis PROPERTIES LABELS example)

if(TARGET adrc_sim)
  # The shared main() of the paper runs and run_paper(), compiled once (paper_run.cpp): every
  # program below would otherwise instantiate the whole simulation stack again.
  add_library(adrc_example_runs STATIC paper_run.cpp)
  target_link_libraries(adrc_example_runs PUBLIC adrc_runs PRIVATE adrc_warnings)
  # One program per paper run; each is also a ctest smoke test on a shortened horizon.
  foreach(ex fig08_tracking_d0001 fig09_tracking_d001 fig11_regulation_d0001 fig13_regulation_d001
             fig10_tracking_d0001_exp fig11_regulation_d0001_exp fig12_tracking_d001_exp
             fig13_regulation_d001_exp)
    add_executable(${ex} ${ex}.cpp)
    target_link_libraries(${ex} PRIVATE adrc_example_runs adrc_warnings)
    add_test(NAME example.${ex}.smoke
             COMMAND ${ex} --t-final 2 --out ${CMAKE_CURRENT_BINARY_DIR}/smoke)
    set_tests_properties(example.${ex}.smoke PROPERTIES LABELS example FIXTURES_SETUP smoke_${ex})
  endforeach()
endif()

# The studies of reproduce.sh (not run by ctest; the ASan preset skips them).
option(ADRC_BUILD_STUDIES "Build the study programs of reproduce.sh (convergence, ablation, gain scan, sample-rate sweep)" ON)
if(TARGET adrc_sim AND ADRC_BUILD_STUDIES)
  find_package(Threads REQUIRED)
  add_executable(convergence_study convergence_study.cpp)
  target_link_libraries(convergence_study PRIVATE adrc_example_runs Threads::Threads adrc_warnings)
  add_executable(experiment_ablation experiment_ablation.cpp)
  target_link_libraries(experiment_ablation PRIVATE adrc_example_runs Threads::Threads adrc_warnings)
  add_executable(sample_rate sample_rate.cpp)
  target_link_libraries(sample_rate PRIVATE adrc_example_runs Threads::Threads adrc_warnings)
  add_test(NAME example.sample_rate.smoke
           COMMAND bash -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/smoke-sample-rate' && '$<TARGET_FILE:sample_rate>' --t-final 1 --out '${CMAKE_CURRENT_BINARY_DIR}/smoke-sample-rate' >/dev/null && /usr/bin/python3 '${PROJECT_SOURCE_DIR}/tests/check_sweep.py' '${CMAKE_CURRENT_BINARY_DIR}/smoke-sample-rate/sweep.json'")
  set_tests_properties(example.sample_rate.smoke PROPERTIES LABELS example TIMEOUT 300)
  add_executable(compare compare.cpp)
  target_link_libraries(compare PRIVATE adrc_example_runs Threads::Threads adrc_warnings)
  add_executable(limit_cycle limit_cycle.cpp)
  target_link_libraries(limit_cycle PRIVATE adrc_example_runs Threads::Threads adrc_warnings)
  add_executable(gain_scan gain_scan.cpp)
  target_link_libraries(gain_scan PRIVATE adrc::sim Threads::Threads adrc_warnings)
endif()
