# Command-line tools, installed with the package.
find_package(Threads REQUIRED)
add_executable(adrc-montecarlo adrc_montecarlo.cpp)
target_link_libraries(adrc-montecarlo PRIVATE adrc::sim Threads::Threads adrc_warnings)
install(TARGETS adrc-montecarlo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
