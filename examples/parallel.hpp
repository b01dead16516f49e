// examples/parallel.hpp — run n independent jobs on two threads (the machine's core count).
#pragma once

#include <atomic>
#include <cstddef>
#include <thread>

namespace examples {

/// Calls job(i) for i in [0, n) from two threads; jobs must not share mutable state.
template <typename Job>
void parallel_for(std::size_t n, Job&& job) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < n;) job(i);
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
}

}  // namespace examples
