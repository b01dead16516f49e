# Example programs. gain_analysis needs only the core; the paper runs need adrc::sim.
add_executable(gain_analysis gain_analysis.cpp)
target_link_libraries(gain_analysis PRIVATE adrc::adrc adrc_warnings)
add_test(NAME example.gain_analysis COMMAND gain_analysis)
set_tests_properties(example.gain_analysis PROPERTIES LABELS example)
