// tests/run_param_name.hpp — a gtest parameter name from a paper run's name
// ("fig09_tracking_d0.01" → "fig09_tracking_d0_01"), for the per-run parameterized tests.
#pragma once

#include <cctype>
#include <string>

namespace adrc_test {

/// For INSTANTIATE_TEST_SUITE_P over a parameter with a `run` name member.
struct RunParamName {
  template <typename Info>
  std::string operator()(const Info& i) const {
    std::string n = i.param.run;
    for (char& c : n)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
  }
};

}  // namespace adrc_test
