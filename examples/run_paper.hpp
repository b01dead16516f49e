// examples/run_paper.hpp — adrc::sim::run_paper, compiled once (paper_run.cpp) for the studies of
// examples/, which would otherwise each instantiate the CVODE and sampled-data drivers again.
#pragma once

#include <adrc/sim/paper_runs.hpp>

namespace examples {

/// adrc::sim::run_paper without keeping the rows (RunResult::rows stays empty).
adrc::sim::RunResult run_paper(const adrc::sim::PaperRun& run, const adrc::sim::SolverSettings& s,
                               const adrc::sim::SimulationOptions& opt = {});

}  // namespace examples
