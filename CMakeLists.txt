cmake_minimum_required(VERSION 3.21)
project(adrc VERSION 0.1.0 DESCRIPTION "Header-only ADRC for the 2DOF mass-spring-damper with backlash"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- adrc::adrc: core models, observers, filters, controller (Eigen only) -------------------
add_library(adrc INTERFACE)
add_library(adrc::adrc ALIAS adrc)
target_include_directories(adrc INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(adrc INTERFACE Eigen3::Eigen)
target_compile_features(adrc INTERFACE cxx_std_17)

# --- adrc::sim: the SUNDIALS CVODE harness --------------------------------------------------
find_package(SUNDIALS QUIET COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense)
if(SUNDIALS_FOUND)
  find_package(Threads REQUIRED)  # CsvWriter formats on a second thread
  add_library(adrc_sim INTERFACE)
  add_library(adrc::sim ALIAS adrc_sim)
  set_target_properties(adrc_sim PROPERTIES EXPORT_NAME sim)
  target_link_libraries(adrc_sim INTERFACE adrc SUNDIALS::cvode SUNDIALS::nvecserial
                        SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense Threads::Threads)
else()
  message(STATUS "adrc: SUNDIALS not found; adrc::sim, examples and simulation tests are off")
endif()

# --- install and export ---------------------------------------------------------------------
if(PROJECT_IS_TOP_LEVEL)
  install(DIRECTORY include/adrc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS adrc EXPORT adrcTargets)
  install(EXPORT adrcTargets NAMESPACE adrc:: DESTINATION ${CMAKE_INSTALL_DATADIR}/adrc/cmake)
  if(TARGET adrc_sim)
    install(TARGETS adrc_sim EXPORT adrcSimTargets)
    install(EXPORT adrcSimTargets NAMESPACE adrc:: DESTINATION ${CMAKE_INSTALL_DATADIR}/adrc/cmake)
  endif()
  configure_package_config_file(cmake/adrcConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/adrcConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/adrc/cmake)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/adrcConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/adrcConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/adrcConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/adrc/cmake)
endif()

# --- our own targets: warnings are private to them, never leaked to consumers ----------------
if(PROJECT_IS_TOP_LEVEL)
  add_library(adrc_warnings INTERFACE)
  target_compile_options(adrc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wconversion)
  option(ADRC_WERROR "Treat warnings as errors in adrc's own targets (CI)" OFF)
  if(ADRC_WERROR)
    target_compile_options(adrc_warnings INTERFACE -Werror)
  endif()

  if(TARGET adrc_sim)
    find_package(CLI11 CONFIG QUIET)
    find_package(nlohmann_json 3.11 CONFIG QUIET)
    add_subdirectory(src)  # before tests/, which runs the tools
  endif()
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  add_subdirectory(examples)
  option(ADRC_BUILD_BENCHMARKS "Build bench/ (needs libbenchmark-dev and libboost-dev)" OFF)
  if(ADRC_BUILD_BENCHMARKS AND TARGET adrc_sim)
    add_subdirectory(bench)
  endif()
endif()
