# Benchmarks: Google Benchmark and boost odeint (Debian libbenchmark-dev, libboost-dev).
# odeint is a dependency of this benchmark target only, never of the library.
find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
add_executable(adrc_bench bench_main.cpp)
target_link_libraries(adrc_bench PRIVATE adrc::sim benchmark::benchmark Boost::headers Threads::Threads)
target_compile_options(adrc_bench PRIVATE -Wall -Wextra)
