// fig12_tracking_d001_exp — emulates the paper's Fig. 12 experiment (fig12_tracking_d0.01_exp): the sampled-data controller at
// Ts = 1e-5 s on a mismatched plant with encoder quantization, a ±10 V amplifier and the
// play-operator backlash. CSV and summary JSON. See examples/paper_run.hpp for the options and
// adrc/sim/paper_runs.hpp, adrc/sim/sampled_simulation.hpp for the set-up.
#include "paper_run.hpp"

int main(int argc, char** argv) { return examples::paper_run_main("fig12_tracking_d0.01_exp", argc, argv); }
