// Tests of adrc/sliding_mode_observer.hpp: convergence under a bounded unknown input, and the
// equivalent control (32)–(33): the filtered injection recovers the unknown input.
#include "adrc/sliding_mode_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

// The implicit step against a brute-force solution of the same inclusion, written from the
// unreduced equations  ŷ' = ŷ + h(v̂' + l1σ + λ|σ|^{1/2}sgn σ),  v̂' = v̂ + h(f − a·v̂' + l2σ + c·s),
// s ∈ Sgn(σ), σ = y − ŷ':  for s = sign(σ) the residual R(σ) = y − ŷ'(σ) − σ is strictly
// decreasing in σ on each side of 0; if it changes sign across 0 the solution is σ = 0 and
// s ∈ [−1, 1] solves y − ŷ'(0, s) = 0 (bisection on s); otherwise bisection on σ on the side
// where R changes sign. No closed form is used, so the quadratic in |σ|^{1/2} is checked too.
struct Brute {
  double yhat, vhat, injection;
};
Brute brute_force(const SlidingModeObserverParameters<double>& p, double yh, double vh, double y,
                  double f, double h) {
  auto next = [&](double sigma, double sw, double& y1, double& v1) {
    v1 = (vh + h * (f + p.l2 * sigma + p.c * sw)) / (1 + h * p.damping);
    y1 = yh + h * (v1 + p.l1 * sigma + p.lambda * std::sqrt(std::abs(sigma)) * (sigma > 0 ? 1.0 : sigma < 0 ? -1.0 : 0.0));
  };
  auto R = [&](double sigma, double sw) {
    double y1, v1;
    next(sigma, sw, y1, v1);
    return y - y1 - sigma;
  };
  double y1, v1;
  if (R(0.0, 1.0) <= 0.0 && R(0.0, -1.0) >= 0.0) {  // σ = 0; R(0, s) is decreasing in s
    double lo = -1, hi = 1;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (lo + hi);
      (R(0.0, m) > 0 ? lo : hi) = m;
    }
    const double sw = 0.5 * (lo + hi);
    next(0.0, sw, y1, v1);
    return {y1, v1, p.c * sw};
  }
  const double sw = R(0.0, 1.0) > 0.0 ? 1.0 : -1.0;
  double lo = sw > 0 ? 0.0 : -1.0, hi = sw > 0 ? 1.0 : 0.0;  // |σ| <= 1 m for these inputs
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (R(m, sw) > 0 ? lo : hi) = m;
  }
  next(0.5 * (lo + hi), sw, y1, v1);
  return {y1, v1, p.c * sw};
}

TEST(SlidingModeObserver, ImplicitStepSolvesTheInclusionLikeBruteForce) {
  std::mt19937_64 gen(20261215);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int sliding = 0, reaching = 0, reaching_st = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    SlidingModeObserverParameters<double> p;
    p.damping = 5.0 * (1 + U(gen));  // [0, 10] 1/s
    p.l1 = 60.0 * (1 + U(gen));
    p.l2 = 2.0 * (1 + U(gen));
    p.c = 10.0 * (1 + U(gen)) + 0.1;
    // Super-twisting in half the trials (λ up to 10 m^0.5/s; the design's are 3.2 and 4.5).
    p.lambda = trial % 4 < 2 ? 0.0 : 5.0 * (1 + U(gen));
    p.phi = {Switching::Sign, 0.0};
    const SlidingModeObserver<double> obs(p);
    const double h = std::pow(10.0, -5.0 + 3.0 * (0.5 + 0.5 * U(gen)));  // 1e-5 .. 1e-2 s
    const double y = 1e-3 * U(gen), vh = 0.05 * U(gen), f = 2.0 * U(gen);
    // Half the trials start at a one-step prediction y − h·(v̂ + h·f)/(1 + h·a) within 1.5·h²·c
    // of the measurement (mostly the set-valued case), half up to 1 mm away (reaching).
    const double q = 1 + h * p.damping;
    const double yh = trial % 2 ? y + 1e-3 * U(gen) : y - h * (vh + h * f) / q + 1.5 * h * h * p.c / q * U(gen);
    const auto r = obs.implicit_step({yh, vh}, y, f, h);
    const Brute b = brute_force(p, yh, vh, y, f, h);
    (r.sliding ? sliding : reaching)++;
    if (!r.sliding && p.lambda > 0) ++reaching_st;
    ASSERT_NEAR(r.next(0), b.yhat, 1e-13) << trial;
    ASSERT_NEAR(r.next(1), b.vhat, 1e-11 * (1 + std::abs(b.vhat))) << trial;
    // s = B/G: B is a difference of positions of size |y| + |ŷ| + h·|v̂| + h²·|f|, computed to
    // about 1e-16 of that, and G = h²·c/q may be 1e-10 m, so s is known to ~1e-16·that/G.
    const double G = h * h * p.c / q;
    const double s_tol = 1e-12 + 1e-15 * (std::abs(y) + std::abs(yh) + h * std::abs(vh) + h * h * std::abs(f)) / G;
    ASSERT_NEAR(r.injection, b.injection, p.c * s_tol) << trial;
    ASSERT_LE(std::abs(r.injection), p.c * (1 + 1e-15));
    if (r.sliding) {
      ASSERT_EQ(r.next(0), y) << "on the manifold the estimate equals the measurement";
    }
  }
  EXPECT_GT(sliding, 1000);  // both branches are exercised, the reaching one with λ > 0 too
  EXPECT_GT(reaching, 1000);
  EXPECT_GT(reaching_st, 500);
}

// With λ > 0 the reaching step differs from λ = 0's: the |σ|^{1/2} term pulls ŷ' toward y. By
// hand, for a = l1 = l2 = 0, c = 1, h = 0.1, λ = 2, ŷ = v̂ = f = 0, y = 0.1 m:
//   A = 1, B = 0.1, G = 0.01, so r² + 0.2·r − 0.09 = 0, r = −0.1 + sqrt(0.01 + 0.09) = 0.216228,
//   σ = r² = 0.046754 m (λ = 0: σ = 0.09 m), v̂' = h·c = 0.1 m/s.
TEST(SlidingModeObserver, ImplicitSuperTwistingStepByHand) {
  SlidingModeObserverParameters<double> p;
  p.damping = 0;
  p.l1 = 0;
  p.l2 = 0;
  p.c = 1;
  p.lambda = 2;
  p.phi = {Switching::Sign, 0.0};
  const double r = -0.1 + std::sqrt(0.1);
  const auto st = SlidingModeObserver<double>(p).implicit_step({0, 0}, 0.1, 0.0, 0.1);
  EXPECT_FALSE(st.sliding);
  EXPECT_NEAR(st.next(0), 0.1 - r * r, 1e-15);
  EXPECT_NEAR(st.next(1), 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(st.injection, 1.0);
  p.lambda = 0;
  EXPECT_NEAR(SlidingModeObserver<double>(p).implicit_step({0, 0}, 0.1, 0.0, 0.1).next(0), 0.01, 1e-15);
}

TEST(SlidingModeObserver, ImplicitStepRefusesWhatItDoesNotDiscretize) {
  SlidingModeObserverParameters<double> p;
  p.phi = {Switching::Tanh, 1e-6};
  try {
    SlidingModeObserver<double>(p).implicit_step({0, 0}, 0.0, 0.0, 1e-3);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phi.kind"), std::string::npos) << e.what();
  }
}

// Sample-rate chattering: the observer of run() at sample time Ts, explicit Euler with the sign
// against the implicit step. Returns the total variation per second of the injection c·φ over
// t in [2, 6] s, and the largest velocity error there. The unknown input's own total variation is
// ∫|ẇ| dt / 4 s = (1.6 · 4·2/π·... ) ≈ 1.0 /s for w = 0.8 sin 2t + 0.3 over 4 s; a chattering
// injection switches between ±c every sample or two, TV ≈ 2c/Ts.
struct Chatter {
  double tv_per_s, max_vel_err;
};
Chatter chatter(bool implicit, double ts, double lambda = 0.0) {
  SlidingModeObserverParameters<double> p;
  p.damping = 3.53;
  p.l1 = 50;
  p.l2 = 1;
  p.c = 5;
  p.lambda = lambda;
  p.phi = {Switching::Sign, 0.0};
  const SlidingModeObserver<double> obs(p);
  const double a = p.damping, k = 100.0;
  double y = 0.01, v = 0.0, t = 0.0, prev = 0.0, tv = 0.0, max_vel = 0.0;
  bool have_prev = false;
  SlidingModeObserver<double>::State s(0, 0);
  const long n = std::lround(6.0 / ts);
  for (long i = 0; i < n; ++i) {
    t = static_cast<double>(i) * ts;
    const double drift = k * (0.005 * std::sin(3 * t) - y);
    double inj;
    if (implicit) {
      const auto r = obs.implicit_step(s, y, drift, ts);
      inj = r.injection;
      s = r.next;
    } else {
      inj = obs.injection(s, y);
      s += ts * obs.derivative(s, y, drift);
    }
    if (t >= 2.0) {
      if (have_prev) tv += std::abs(inj - prev);
      max_vel = std::max(max_vel, std::abs(v - s(1)));
      prev = inj;
      have_prev = true;
    }
    // The true system, exactly enough: 50 RK4 substeps of the linear plant with w held.
    const double w = 0.8 * std::sin(2 * t) + 0.3;
    const int sub = std::max(1, static_cast<int>(std::ceil(ts / 2e-5)));
    const double hh = ts / sub;
    for (int j = 0; j < sub; ++j) {
      auto fy = [&](double v_) { return v_; };
      auto fv = [&](double y_, double v_) { return k * (0.005 * std::sin(3 * t) - y_) - a * v_ + w; };
      const double k1y = fy(v), k1v = fv(y, v);
      const double k2y = fy(v + hh / 2 * k1v), k2v = fv(y + hh / 2 * k1y, v + hh / 2 * k1v);
      const double k3y = fy(v + hh / 2 * k2v), k3v = fv(y + hh / 2 * k2y, v + hh / 2 * k2v);
      const double k4y = fy(v + hh * k3v), k4v = fv(y + hh * k3y, v + hh * k3v);
      y += hh / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
      v += hh / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  return {tv / 4.0, max_vel};
}

TEST(SlidingModeObserver, ImplicitStepHasNoSampleRateChattering) {
  // w = 0.8 sin 2t + 0.3: TV of w over [2, 6] s is ∫|1.6 cos 2t| dt ≈ 4.07 in 4 s, ≈ 1.0 /s;
  // the drift k·(y_ref − y) that the observer also sees adds its own (smooth) variation.
  const Chatter fine = chatter(true, 1e-4);
  for (double ts : {1e-3, 4.42e-3}) {
    const Chatter imp = chatter(true, ts), exp = chatter(false, ts);
    // Implicit: the total variation does not grow with Ts (within 30 %, the drift's sampling).
    EXPECT_LT(imp.tv_per_s, 1.3 * fine.tv_per_s) << "Ts = " << ts;
    // Explicit Euler chatters: its TV grows like c/Ts and is far above the implicit one.
    EXPECT_GT(exp.tv_per_s, 20 * imp.tv_per_s) << "Ts = " << ts;
    // And the implicit estimate stays accurate.
    EXPECT_LT(imp.max_vel_err, 0.5 * exp.max_vel_err + 1e-3) << "Ts = " << ts;
  }
  EXPECT_LT(fine.tv_per_s, 20.0);  // of the order of the input's own variation (≈ 1 /s)
  EXPECT_GT(fine.tv_per_s, 0.5);
}

// The same with the super-twisting term (λ = 3.198 m^0.5/s, Levant's rule for c = 5 as in the
// improved design's observer (28)): implicit, it adds no chattering either.
TEST(SlidingModeObserver, ImplicitSuperTwistingStepHasNoSampleRateChattering) {
  const double lambda = 3.198;
  const Chatter fine = chatter(true, 1e-4, lambda);
  for (double ts : {1e-3, 4.42e-3}) {
    const Chatter imp = chatter(true, ts, lambda), exp = chatter(false, ts, lambda);
    EXPECT_LT(imp.tv_per_s, 1.3 * fine.tv_per_s) << "Ts = " << ts;
    EXPECT_GT(exp.tv_per_s, 20 * imp.tv_per_s) << "Ts = " << ts;
    EXPECT_LT(imp.max_vel_err, 0.5 * exp.max_vel_err + 1e-3) << "Ts = " << ts;
  }
  EXPECT_LT(fine.tv_per_s, 20.0);
  EXPECT_GT(fine.tv_per_s, 0.5);
}

}  // namespace
