// examples/parallel.hpp — run n independent jobs on two threads (the machine's core count).
#pragma once

#include <adrc/sim/parallel.hpp>

#include <cstddef>
#include <utility>

namespace examples {

/// Calls job(i) for i in [0, n) from two threads; jobs must not share mutable state.
template <typename Job>
void parallel_for(std::size_t n, Job&& job) {
  adrc::sim::parallel_for(n, 2, std::forward<Job>(job));
}

}  // namespace examples
