// tests/asymmetric.hpp — parameter sets in which every quantity a swap could confuse differs:
// m1 ≠ m2, k1 ≠ k2, b1 ≠ b2, c1..c6 all different, kp1..kd2 not the paper's, and a true plant
// that differs from the nominal one. With the paper's symmetric values (m1 = m2 = 0.49,
// c1 = c4, c2 = c5) an m1↔m2 or c1↔c4 mix-up gives the same numbers and no test can fail;
// with these it cannot hide. The same numbers as the oracle's asymmetric tracking set
// (tests/oracle_test.cpp), where they were checked to give a stable, non-trivial loop.
#pragma once

#include "adrc/closed_loop.hpp"

namespace adrc_test {

inline adrc::PlantParameters<double> asymmetric_nominal() {
  adrc::PlantParameters<double> p;
  p.m1 = 0.55;
  p.m2 = 0.42;
  p.k1 = 131.0;
  p.k2 = 69.5;
  p.b1 = 1.52;
  p.b2 = 2.13;
  p.ka = 1.31;
  p.d = 0.002;
  return p;
}

/// The "true" plant beside asymmetric_nominal(): every parameter a few per cent off.
inline adrc::PlantParameters<double> asymmetric_truth() {
  adrc::PlantParameters<double> p;
  p.m1 = 0.58;
  p.m2 = 0.40;
  p.k1 = 126.0;
  p.k2 = 72.0;
  p.b1 = 1.80;
  p.b2 = 2.40;
  p.ka = 1.25;
  p.d = 0.0023;
  return p;
}

inline adrc::ControllerGains<double> asymmetric_gains() { return {140.0, 4.3, 6900.0, 163.0}; }

/// c1..c6 all different (c1 [1/s], c2 [1/s²], c3 [m/s²], c4, c5, c6 likewise).
inline adrc::ObserverGains<double> asymmetric_observer() {
  adrc::ObserverGains<double> g;
  g.c1 = 44.0;
  g.c2 = 1.6;
  g.c3 = 8.5;
  g.c4 = 61.0;
  g.c5 = 0.7;
  g.c6 = 6.3;
  return g;
}

/// A closed-loop configuration with all of the above, Butterworth ωc = 42 rad/s (not the
/// paper's 50), the 8 mm / 1.3 rad/s sine, and `phi` as given.
inline adrc::ClosedLoopConfig<double> asymmetric_config(adrc::SwitchingFunction<double> phi) {
  adrc::ClosedLoopConfig<double> c;
  c.nominal = asymmetric_nominal();
  c.truth = asymmetric_truth();
  c.gains = asymmetric_gains();
  c.observer = asymmetric_observer();
  c.filter = {42.0};
  c.phi = phi;
  c.reference = adrc::SineReference<double>(0.008, 1.3);
  return c;
}

}  // namespace adrc_test
