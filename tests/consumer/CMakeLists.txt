# A tiny downstream project: proves that find_package(adrc CONFIG REQUIRED) works from an
# installed tree and that adrc::adrc carries its include path, Eigen and C++17.
cmake_minimum_required(VERSION 3.21)
project(adrc_consumer LANGUAGES CXX)
find_package(adrc CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE adrc::adrc)
