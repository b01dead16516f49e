// libFuzzer target: the smooth saturation (adrc/saturation.hpp) and one observer step
// (adrc/sliding_mode_observer.hpp) over arbitrary doubles.
//   * SmoothBacklash: for any accepted (d, rho) and any finite Δx, paper_sat, sat, dead_zone and
//     both derivatives are finite, |sat| <= d/2 (plus rounding) and 0 <= -Sat' <= 1.
//   * SlidingModeObserver: for accepted parameters and inputs bounded by 1e100, the derivative
//     and the injection are finite.
// Invalid parameters must throw adrc::invalid_argument; anything else aborts.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "adrc/saturation.hpp"
#include "adrc/sliding_mode_observer.hpp"

namespace {
struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  double next() {
    double v = 0.0;
    if (n >= sizeof v) {
      std::memcpy(&v, p, sizeof v);
      p += sizeof v;
      n -= sizeof v;
    }
    return v;
  }
};
void require(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  const double d = in.next(), rho = in.next(), dx = in.next();
  try {
    const adrc::SmoothBacklash<double> bl(d, rho);
    if (std::isfinite(dx)) {
      const double s = bl.paper_sat(dx), s1 = bl.paper_sat_derivative(dx),
                   s2 = bl.paper_sat_second_derivative(dx);
      require(std::isfinite(s) && std::isfinite(s1) && std::isfinite(s2));
      require(std::isfinite(bl.sat(dx)) && std::isfinite(bl.dead_zone(dx)));
      require(std::abs(s) <= d / 2 * (1 + 1e-12) + 1e-300);
      require(s1 <= 1e-12 && s1 >= -1 - 1e-12);
    }
  } catch (const adrc::invalid_argument&) {
  }
  adrc::SlidingModeObserverParameters<double> p;
  p.damping = in.next();
  p.l1 = in.next();
  p.l2 = in.next();
  p.c = in.next();
  p.lambda = in.next();
  const double kind = in.next();
  p.phi.kind = kind < 0 ? adrc::Switching::Sign
                        : (kind < 1 ? adrc::Switching::Tanh : adrc::Switching::BoundaryLayer);
  p.phi.epsilon = in.next();
  const adrc::SlidingModeObserver<double>::State s(in.next(), in.next());
  const double y = in.next(), f = in.next();
  try {
    const adrc::SlidingModeObserver<double> obs(p);
    auto bounded = [](double v) { return std::isfinite(v) && std::abs(v) < 1e100; };
    const bool small = bounded(p.damping) && bounded(p.l1) && bounded(p.l2) && bounded(p.c) &&
                       bounded(p.lambda) && bounded(s(0)) && bounded(s(1)) && bounded(y) && bounded(f);
    const auto ds = obs.derivative(s, y, f);
    const double inj = obs.injection(s, y);
    if (small) require(std::isfinite(ds(0)) && std::isfinite(ds(1)) && std::isfinite(inj));
  } catch (const adrc::invalid_argument&) {
  }
  return 0;
}
