// libFuzzer target: the adrc-sim scenario-file loader (src/scenario_file.hpp) on arbitrary bytes.
// Any input must either load or throw adrc::invalid_argument with a message; every other
// exception, crash, leak or undefined behaviour (ASan + UBSan) is a bug. A scenario that loads
// must print and read back to the same file.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "scenario_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const adrc::sim::Scenario s = adrc_cli::parse_scenario(text, "fuzz");
    const std::string printed = adrc_cli::scenario_json(s);
    if (adrc_cli::scenario_json(adrc_cli::parse_scenario(printed, "printed")) != printed) std::abort();
    // --set with the input's first line as an assignment.
    adrc::sim::Scenario o = s;
    try {
      adrc_cli::apply_override(o, text.substr(0, text.find('\n')));
    } catch (const adrc::invalid_argument&) {
    }
  } catch (const adrc::invalid_argument& e) {
    if (std::string(e.what()).empty()) std::abort();
  }
  return 0;
}
