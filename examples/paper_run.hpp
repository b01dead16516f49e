// examples/paper_run.hpp — the shared main() of the paper-run examples.
//
//   <run> [--out DIR] [--solver cvode|euler|sampled] [--epsilon E] [--rtol R] [--ts TS]
//         [--t-final T]
// The simulation runs default to CVODE, the _exp runs to the sampled experiment emulation.
// Writes DIR/csv/<run>.csv and DIR/summary/<run>.json (DIR defaults to build/reproduce) and
// prints the per-phase error bands. Exit codes: 0 ok, 2 bad usage/input, 3 solver failure,
// 1 anything else (I/O).
//
// Only a declaration: the definition (paper_run.cpp) is compiled once into adrc_example_runs,
// and the programs that include this header do not parse the simulation headers at all.
#pragma once

namespace examples {

/// The whole program of one paper-run example: options, run, CSV + summary JSON, report.
int paper_run_main(const char* name, int argc, char** argv);

}  // namespace examples
