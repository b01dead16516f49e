// Tests of adrc/sliding_mode_observer.hpp: convergence under a bounded unknown input, and the
// equivalent control (32)–(33): the filtered injection recovers the unknown input.
#include "adrc/sliding_mode_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adrc/butterworth.hpp"

namespace {

using adrc::SlidingModeObserver;
using adrc::SlidingModeObserverParameters;
using adrc::Switching;

struct Result {
  double max_pos_err, max_vel_err, max_eq_err;
};

// Plant ẏ = v, v̇ = −a·v + k·(y_ref − y) + w(t), with w = 0.8 sin 2t + 0.3 unknown to the observer.
// Euler at h; the observer sees y and the known drift k·(y_ref − y). Errors over t ∈ [2, 6] s.
template <typename S>
Result run(SlidingModeObserverParameters<S> p, double h) {
  const double a = 3.53, k = 100.0;
  p.damping = S(a);
  const SlidingModeObserver<S> obs(p);
  const adrc::ButterworthLowPass2<S> F(adrc::ButterworthParameters<S>{S(50)});
  double y = 0.01, v = 0.0;
  typename SlidingModeObserver<S>::State s(S(0), S(0));
  Eigen::Matrix<S, 2, 1> qi = Eigen::Matrix<S, 2, 1>::Zero(), qw = qi;
  Result r{0, 0, 0};
  const long n = static_cast<long>(6.0 / h);
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * h;
    const double w = 0.8 * std::sin(2 * t) + 0.3;
    const double yref = 0.005 * std::sin(3 * t);
    const double drift = k * (yref - y);
    if (t >= 2.0) {
      r.max_pos_err = std::max(r.max_pos_err, std::abs(y - double(s(0))));
      r.max_vel_err = std::max(r.max_vel_err, std::abs(v - double(s(1))));
      // The same filter applied to w itself is the reference for the filtered injection.
      r.max_eq_err = std::max(r.max_eq_err, std::abs(double(qi(0)) - double(qw(0))));
    }
    const auto ds = obs.derivative(s, S(y), S(drift));
    const S inj = obs.injection(s, S(y));
    qi += S(h) * F.derivative(qi, inj);
    qw += S(h) * F.derivative(qw, S(w));
    s += S(h) * ds;
    const double dv = drift - a * v + w;
    y += h * v;
    v += h * dv;
  }
  return r;
}

TEST(SlidingModeObserver, ExactSignConvergesAndRecoversUnknownInput) {
  SlidingModeObserverParameters<double> p;
  p.l1 = 50;
  p.l2 = 1;
  p.c = 5;  // > sup|w| = 1.1
  p.phi.kind = Switching::Sign;
  // Explicit Euler chatters: the position error is O(h) (≈ c·h/(a + l1)) and the velocity
  // error O(√h). Both shrink with h, which is the convergence of the continuous observer.
  const Result r = run(p, 1e-5);
  EXPECT_LT(r.max_pos_err, 3e-6);
  EXPECT_LT(r.max_vel_err, 6e-3);
  EXPECT_LT(r.max_eq_err, 0.02);  // |w| up to 1.1: within 2 %
  const Result fine = run(p, 1e-6);
  EXPECT_LT(fine.max_pos_err, 0.2 * r.max_pos_err);
  EXPECT_LT(fine.max_vel_err, 0.5 * r.max_vel_err);
}

TEST(SlidingModeObserver, BoundaryLayerAndTanhConverge) {
  for (Switching k : {Switching::BoundaryLayer, Switching::Tanh}) {
    SlidingModeObserverParameters<double> p;
    p.l1 = 50;
    p.l2 = 1;
    p.c = 5;
    p.phi = {k, 1e-7};
    const Result r = run(p, 1e-5);
    EXPECT_LT(r.max_pos_err, 3e-6) << adrc::to_string(k);
    EXPECT_LT(r.max_vel_err, 6e-3) << adrc::to_string(k);
    EXPECT_LT(r.max_eq_err, 0.02) << adrc::to_string(k);
  }
}

TEST(SlidingModeObserver, SuperTwistingConverges) {
  SlidingModeObserverParameters<double> p;
  p.l1 = 0;
  p.l2 = 0;
  p.c = 5;
  p.lambda = 5;
  p.phi.kind = Switching::Sign;
  const Result r = run(p, 1e-5);
  EXPECT_LT(r.max_pos_err, 1e-6);
  EXPECT_LT(r.max_vel_err, 5e-3);
  EXPECT_LT(r.max_eq_err, 0.02);
}

TEST(SlidingModeObserver, FloatConverges) {
  SlidingModeObserverParameters<float> p;
  p.l1 = 50;
  p.l2 = 1;
  p.c = 5;
  p.phi = {Switching::Tanh, 1e-5f};
  const Result r = run(p, 1e-5);
  EXPECT_LT(r.max_pos_err, 1e-5);
  EXPECT_LT(r.max_eq_err, 0.05);
}

TEST(SlidingModeObserver, WithoutDiscontinuousTermTheEstimateIsBiased) {
  // Property check of the test itself: with c = 0 the linear observer cannot reject w.
  SlidingModeObserverParameters<double> p;
  p.l1 = 50;
  p.l2 = 1;
  p.c = 0;
  const Result r = run(p, 1e-5);
  EXPECT_GT(r.max_vel_err, 1e-2);
}

TEST(SlidingModeObserver, InjectionIsGainTimesSwitching) {
  SlidingModeObserverParameters<double> p;
  p.c = 10;
  p.phi = {Switching::BoundaryLayer, 0.5};
  const SlidingModeObserver<double> obs(p);
  // e = y − ŷ = 1.5 ⇒ φ = 1.5/(1.5 + 0.5) = 0.75
  EXPECT_DOUBLE_EQ(obs.injection({0.5, 0.0}, 2.0), 7.5);
  p.phi = {Switching::Sign, 0.0};
  EXPECT_DOUBLE_EQ(SlidingModeObserver<double>(p).injection({0.5, 0.0}, 0.5), 0.0);
}

}  // namespace
