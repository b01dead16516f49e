// The run driver of adrc/sim/paper_runs.hpp instantiated once for the project's tests, examples
// and tools (target adrc_runs; see ADRC_EXTERN_RUNS there). Compile time only: the code is the
// header's.
#include "adrc/sim/paper_runs.hpp"
#include "adrc/sim/scenario.hpp"

namespace adrc::sim {
template const std::vector<ScenarioKey>& scenario_keys<0>();
template class BasicRecorder<0>;
template SolverStats simulate_cvode<ClosedLoop<double>, SampleFn12>(
    const ClosedLoop<double>&, const State12&, const SimulationOptions&, const CvodeOptions&, SampleFn12&&);
template void simulate_euler<ClosedLoop<double>, SampleFn12>(
    const ClosedLoop<double>&, const State12&, const SimulationOptions&, double, SampleFn12&&);
template RunResult run_config<0>(const PaperRun&, const ClosedLoopConfig<double>&, const ControllerSpec&,
                                 const SolverSettings&, const SimulationOptions&, const RunOutput&);
}  // namespace adrc::sim
