// fig09_tracking_d001 — regenerates the paper's Fig. 9 run (fig09_tracking_d0.01): CSV and summary JSON.
// See examples/paper_run.hpp for the options and adrc/sim/paper_runs.hpp for the set-up.
#include "paper_run.hpp"

int main(int argc, char** argv) { return examples::paper_run_main("fig09_tracking_d0.01", argc, argv); }
