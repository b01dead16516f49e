// gain_analysis — prints the linear cascade analysis behind the choice of kp2, kd2
// (docs/model.md, "Choice of kp2 and kd2"): closed-loop poles along ζ2 = 1 and, for small kd2,
// the smallest kp2 that is stable.
#include <adrc/cascade_analysis.hpp>
#include <cstdio>

int main() {
  const adrc::PlantParameters<double> p;
  const adrc::ControllerGains<double> defaults;
  const auto d = adrc::cascade_poles(p, defaults);
  std::printf("outer (18) poles: %.2f %+.2fj   inner (23) poles: %.2f, %.2f\n", d.outer(0).real(),
              d.outer(0).imag(), d.inner(0).real(), d.inner(1).real());
  std::printf("\n| wn2 [rad/s] | kp2 | kd2 | closed-loop poles | max Re |\n|---|---|---|---|---|\n");
  const double K0 = (p.k1 + p.k2) / p.m1, b1 = p.b1 / p.m1;
  for (double wn : {22.0, 30.0, 50.0, 70.0, 89.106, 150.0}) {
    adrc::ControllerGains<double> g;
    g.kp2 = wn * wn - K0;
    g.kd2 = 2 * wn - b1;
    const auto r = adrc::cascade_poles(p, g);
    std::printf("| %.1f | %.0f | %.2f |", wn, g.kp2, g.kd2);
    for (int i = 0; i < 4; ++i) std::printf(" %.2f%+.2fj", r.closed_loop(i).real(), r.closed_loop(i).imag());
    std::printf(" | %.2f |\n", r.max_real());
  }
  std::printf("\nsmallest stable kp2 (step 1) for small kd2:\n");
  for (double kd2 : {0.0, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0}) {
    double first = -1;
    for (double kp2 = 0; kp2 < 20000; kp2 += 1) {
      adrc::ControllerGains<double> g;
      g.kp2 = kp2;
      g.kd2 = kd2;
      if (adrc::cascade_poles(p, g).max_real() < 0) {
        first = kp2;
        break;
      }
    }
    if (first < 0)
      std::printf("  kd2 = %4.0f: unstable for every kp2 in [0, 20000)\n", kd2);
    else
      std::printf("  kd2 = %4.0f: stable from kp2 = %.0f\n", kd2, first);
  }
  return 0;
}
