# Command-line tools, installed with the package.
find_package(Threads REQUIRED)
add_executable(adrc-montecarlo adrc_montecarlo.cpp)
target_link_libraries(adrc-montecarlo PRIVATE adrc::sim Threads::Threads adrc_warnings)
install(TARGETS adrc-montecarlo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# adrc-sim needs CLI11 and nlohmann-json (Debian: libcli11-dev, nlohmann-json3-dev), found in
# the top-level CMakeLists.txt so that the tests see the same targets.
if(CLI11_FOUND AND nlohmann_json_FOUND)
  add_executable(adrc-sim adrc_sim.cpp)
  target_link_libraries(adrc-sim PRIVATE adrc::sim CLI11::CLI11 nlohmann_json::nlohmann_json adrc_warnings)
  install(TARGETS adrc-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "adrc: CLI11 or nlohmann_json not found; adrc-sim is off")
endif()
