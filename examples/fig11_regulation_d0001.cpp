// fig11_regulation_d0001 — regenerates the paper's Fig. 11 run (fig11_regulation_d0.001): CSV and summary JSON.
// See examples/paper_run.hpp for the options and adrc/sim/paper_runs.hpp for the set-up.
#include "paper_run.hpp"

int main(int argc, char** argv) { return examples::paper_run_main("fig11_regulation_d0.001", argc, argv); }
