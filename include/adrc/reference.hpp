// adrc/reference.hpp — reference signals r(t) [m] for the control objective (11).
//
// Each returns a ReferenceSample with r [m], ṙ [m/s], r̈ [m/s²] (used by (35)) and, for the
// ideal controller of §3 (adrc/ideal_controller.hpp), r⃛ [m/s³] and r⁗ [m/s⁴].
//   SineReference         r = A·sin(ωt)                     (§5.1: A = 0.01 m, ω = 1 rad/s)
//   PulseReference        r = level on [kT, kT + T/2), 0 on [kT + T/2, (k+1)T)
//                         (§5.2: level 0.01 m, 0.1 Hz ⇒ T = 10 s: 5 s at 0.01, 5 s at 0);
//                         piecewise constant, ṙ = r̈ = 0; edges at multiples of T/2.
//   SmoothPulseReference  the same pulse with each edge replaced by a degree-7 smootherstep
//                         transition of duration τ starting at the edge: C³, so r, ṙ, r̈ (and
//                         r⃛) are continuous; r⁗ is bounded but jumps at the transition ends.
#pragma once

#include <cmath>
#include <variant>
#include <vector>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"

namespace adrc {

template <typename Scalar = double>
struct ReferenceSample {
  Scalar r = Scalar(0);      ///< [m]
  Scalar rd = Scalar(0);     ///< ṙ [m/s]
  Scalar rdd = Scalar(0);    ///< r̈ [m/s²]
  Scalar rddd = Scalar(0);   ///< r⃛ [m/s³]
  Scalar rdddd = Scalar(0);  ///< r⁗ [m/s⁴]
};

template <typename Scalar = double>
class SineReference {
 public:
  /// @param amplitude [m], finite; @param omega [rad/s], > 0.
  explicit SineReference(Scalar amplitude = Scalar(0.01), Scalar omega = Scalar(1))
      : a_(amplitude), w_(omega) {
    detail::require_finite("SineReference", "amplitude", a_, "amplitude [m]");
    detail::require_positive("SineReference", "omega", w_, "angular frequency [rad/s]");
  }
  ReferenceSample<Scalar> operator()(const Scalar& t) const {
    using std::cos;
    using std::sin;
    const Scalar s = sin(w_ * t), c = cos(w_ * t);
    const Scalar w2 = w_ * w_;
    return {a_ * s, a_ * w_ * c, -a_ * w2 * s, -a_ * w2 * w_ * c, a_ * w2 * w2 * s};
  }
  /// No discontinuities.
  std::vector<double> edges(double, double) const { return {}; }
  Scalar amplitude() const { return a_; }
  Scalar omega() const { return w_; }

 private:
  Scalar a_, w_;
};

namespace detail {
/// Index of the half-period that contains t, and the time since it started.
inline void pulse_phase(double t, double half, long& k, double& since) {
  k = static_cast<long>(std::floor(t / half));
  since = t - static_cast<double>(k) * half;
}
inline std::vector<double> pulse_edges(double half, double t0, double t1) {
  std::vector<double> e;
  for (long k = static_cast<long>(std::floor(t0 / half)) + 1;; ++k) {
    const double te = static_cast<double>(k) * half;
    if (te >= t1) break;
    if (te > t0) e.push_back(te);
  }
  return e;
}
}  // namespace detail

template <typename Scalar = double>
class PulseReference {
 public:
  /// @param level high value [m], finite; @param period T [s], > 0 (edges every T/2).
  explicit PulseReference(Scalar level = Scalar(0.01), Scalar period = Scalar(10))
      : level_(level), period_(period) {
    detail::require_finite("PulseReference", "level", level_, "pulse level [m]");
    detail::require_positive("PulseReference", "period", period_, "pulse period [s]");
  }
  ReferenceSample<Scalar> operator()(const Scalar& t) const {
    long k;
    double since;
    detail::pulse_phase(detail::value_of(t), detail::value_of(period_) / 2, k, since);
    ReferenceSample<Scalar> s;
    s.r = (k % 2 == 0) ? level_ : Scalar(0);
    return s;
  }
  /// Discontinuity times in (t0, t1) [s].
  std::vector<double> edges(double t0, double t1) const {
    return detail::pulse_edges(detail::value_of(period_) / 2, t0, t1);
  }
  Scalar level() const { return level_; }
  Scalar period() const { return period_; }

 private:
  Scalar level_, period_;
};

template <typename Scalar = double>
class SmoothPulseReference {
 public:
  /// @param rise transition time τ [s], > 0 and <= period/2.
  SmoothPulseReference(Scalar level = Scalar(0.01), Scalar period = Scalar(10),
                       Scalar rise = Scalar(0.5))
      : level_(level), period_(period), rise_(rise) {
    detail::require_finite("SmoothPulseReference", "level", level_, "pulse level [m]");
    detail::require_positive("SmoothPulseReference", "period", period_, "pulse period [s]");
    detail::require_positive("SmoothPulseReference", "rise", rise_, "transition time [s]");
    if (detail::value_of(rise_) > detail::value_of(period_) / 2)
      detail::fail("SmoothPulseReference", "rise", detail::value_of(rise_), "transition time [s]",
                   "<= period/2");
  }
  /// Starts at r(0) = 0 and rises to `level` over [0, τ]; falls at T/2, rises at T, ...
  ReferenceSample<Scalar> operator()(const Scalar& t) const {
    long k;
    double since_d;
    detail::pulse_phase(detail::value_of(t), detail::value_of(period_) / 2, k, since_d);
    ReferenceSample<Scalar> s;
    const bool rising = (k % 2 == 0);
    const Scalar start = rising ? Scalar(0) : level_;
    const Scalar delta = rising ? level_ : -level_;
    if (since_d >= detail::value_of(rise_)) {
      s.r = start + delta;
      return s;
    }
    // τ-normalized time; t enters polynomially so AutoDiff time derivatives stay exact.
    const Scalar x = (t - Scalar(static_cast<double>(k)) * period_ / Scalar(2)) / rise_;
    const Scalar x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x, x6 = x5 * x, x7 = x6 * x;
    // smootherstep S(x) = 35x⁴ − 84x⁵ + 70x⁶ − 20x⁷ and its derivatives
    const Scalar S = 35 * x4 - 84 * x5 + 70 * x6 - 20 * x7;
    const Scalar S1 = 140 * x3 - 420 * x4 + 420 * x5 - 140 * x6;
    const Scalar S2 = 420 * x2 - 1680 * x3 + 2100 * x4 - 840 * x5;
    const Scalar S3 = 840 * x - 5040 * x2 + 8400 * x3 - 4200 * x4;
    const Scalar S4 = 840 - 10080 * x + 25200 * x2 - 16800 * x3;
    const Scalar i1 = Scalar(1) / rise_, i2 = i1 * i1;
    s.r = start + delta * S;
    s.rd = delta * S1 * i1;
    s.rdd = delta * S2 * i2;
    s.rddd = delta * S3 * i2 * i1;
    s.rdddd = delta * S4 * i2 * i2;
    return s;
  }
  /// Times in (t0, t1) where r⁗ jumps: every edge and every transition end [s].
  std::vector<double> edges(double t0, double t1) const {
    const double half = detail::value_of(period_) / 2, tau = detail::value_of(rise_);
    std::vector<double> e;
    for (long k = static_cast<long>(std::floor(t0 / half)) - 1;; ++k) {
      const double a = static_cast<double>(k) * half;
      if (a >= t1) break;
      for (double te : {a, a + tau})
        if (te > t0 && te < t1 && (e.empty() || te > e.back())) e.push_back(te);
    }
    return e;
  }

 private:
  Scalar level_, period_, rise_;

 public:
  Scalar level() const { return level_; }
  Scalar period() const { return period_; }
  Scalar rise() const { return rise_; }
};

/// Any of the references above.
template <typename Scalar = double>
using Reference =
    std::variant<SineReference<Scalar>, PulseReference<Scalar>, SmoothPulseReference<Scalar>>;

/// The same reference with scalar T (for AutoDiff copies of a loop).
template <typename T, typename Scalar>
Reference<T> cast_reference(const Reference<Scalar>& ref) {
  struct Cast {
    Reference<T> operator()(const SineReference<Scalar>& r) const {
      return SineReference<T>(T(detail::value_of(r.amplitude())), T(detail::value_of(r.omega())));
    }
    Reference<T> operator()(const PulseReference<Scalar>& r) const {
      return PulseReference<T>(T(detail::value_of(r.level())), T(detail::value_of(r.period())));
    }
    Reference<T> operator()(const SmoothPulseReference<Scalar>& r) const {
      return SmoothPulseReference<T>(T(detail::value_of(r.level())), T(detail::value_of(r.period())),
                                     T(detail::value_of(r.rise())));
    }
  };
  return std::visit(Cast{}, ref);
}

}  // namespace adrc
