# Command-line tools, installed with the package.
find_package(Threads REQUIRED)

# The run driver (adrc::sim::run_config) instantiated once for every test, example and tool of
# this build (runs.cpp): each of them would otherwise compile the CVODE, Euler and sampled paths
# of every controller again. Not installed; the library stays header-only for its users.
add_library(adrc_runs STATIC runs.cpp)
target_compile_definitions(adrc_runs PUBLIC ADRC_EXTERN_RUNS)
target_link_libraries(adrc_runs PUBLIC adrc::sim PRIVATE adrc_warnings)
add_executable(adrc-montecarlo adrc_montecarlo.cpp)
target_link_libraries(adrc-montecarlo PRIVATE adrc_runs Threads::Threads adrc_warnings)
install(TARGETS adrc-montecarlo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# adrc-sim needs CLI11 and nlohmann-json (Debian: libcli11-dev, nlohmann-json3-dev), found in
# the top-level CMakeLists.txt so that the tests see the same targets.
if(CLI11_FOUND AND nlohmann_json_FOUND)
  add_executable(adrc-sim adrc_sim.cpp)
  target_link_libraries(adrc-sim PRIVATE adrc_runs CLI11::CLI11 nlohmann_json::nlohmann_json adrc_warnings)
  install(TARGETS adrc-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "adrc: CLI11 or nlohmann_json not found; adrc-sim is off")
endif()

# adrc-tune needs NLopt's C++ interface as well (Debian: libnlopt-cxx-dev).
# Found by file rather than by package: Debian ships two NLoptConfig.cmake (C in cmake/nlopt,
# C++ in cmake/nlopt_cxx), and find_package(NLopt) may pick the C one.
find_path(ADRC_NLOPT_INCLUDE_DIR nlopt.hpp)
find_library(ADRC_NLOPT_CXX_LIBRARY nlopt_cxx)
if(CLI11_FOUND AND nlohmann_json_FOUND AND ADRC_NLOPT_INCLUDE_DIR AND ADRC_NLOPT_CXX_LIBRARY)
  add_executable(adrc-tune adrc_tune.cpp)
  target_include_directories(adrc-tune SYSTEM PRIVATE ${ADRC_NLOPT_INCLUDE_DIR})
  target_link_libraries(adrc-tune PRIVATE adrc_runs ${ADRC_NLOPT_CXX_LIBRARY} CLI11::CLI11 nlohmann_json::nlohmann_json
                        Threads::Threads adrc_warnings)
  install(TARGETS adrc-tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "adrc: NLopt (libnlopt-cxx-dev), CLI11 or nlohmann_json not found; adrc-tune is off")
endif()
