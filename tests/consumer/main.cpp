#include <adrc/adrc.hpp>
#include <cmath>
#include <cstdio>

int main() {
  adrc::ClosedLoop<double> loop;  // the paper's fig. 8 set-up
  adrc::ClosedLoop<double>::State x = adrc::ClosedLoop<double>::State::Zero();
  for (int k = 0; k < 100000; ++k) x += 1e-5 * loop.derivative(k * 1e-5, x);  // 1 s of Euler
  std::printf("x3(1 s) = %.6f m, r(1 s) = %.6f m\n", x(2), loop.reference(1.0).r);
  return std::abs(x(2) - loop.reference(1.0).r) < 2e-3 ? 0 : 1;
}
