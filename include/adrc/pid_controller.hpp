// adrc/pid_controller.hpp — cascaded PID, a baseline for the paper's controller. A controller
// in the sense of adrc/controller_concept.hpp; state z (3): the outer integral I [m·s] of
// e = r − x3, and the states ξ3 [m], ξ1 [m] of the two derivative filters (velocities are not
// measured).
//
// Outer stage, a PID on x3 that gives the virtual reference x1r [m]:
//   v3 = (x3 − ξ3)/τ,   ξ̇3 = v3                 (filtered derivative of x3, 1/(τs + 1)·s) [m/s]
//   x1r = Kp·(r − x3) + Ki·I + Kd·(ṙ − v3)                                                  [m]
//   İ = (r − x3) + (u − u_raw)/(Kp,i·Ki·Tt)                    (back-calculation, Tt = 1/ωc)
// Inner stage, a PD on x1 (derivative on the measurement, no derivative of x1r) that gives u:
//   v1 = (x1 − ξ1)/τi,  ξ̇1 = v1                                                           [m/s]
//   u_raw = Kp,i·(x1r − x1) − Kd,i·v1,   u = clamp(u_raw, ±u_limit) when u_limit > 0        [V]
// The anti-windup term is zero while u is not clamped (and always when u_limit = 0); when it
// acts, Ki·I moves u back toward the limit with time constant Tt. It is continuous in the
// state, so CVODE needs no events for it.
//
// Tuning rule (PidParameters, gains()), stated before any run of our plant: exact pole
// placement on the nominal linear plant without backlash (DZ(Δx) = Δx, eqs. (6), (8)), one
// stage at a time, with each derivative filter's time constant one of the unknowns:
//   outer: m2·ẍ3 + b2·ẋ3 + k2·x3 = k2·x1 with x1 = x1r (the inner loop taken as ideal). The
//     closed stage is of 4th order (plant 2, I, ξ3); its poles are placed at
//     (s + ωc)³·(s + N·ωc):
//       τ = 1/(3ωc + Nωc − b2/m2),  Ki = ωc³·Nωc·m2·τ/k2,
//       Kp = (ωc³ + 3ωc²·Nωc)·m2·τ/k2 − 1 − Ki·τ,
//       Kd = ((3ωc² + 3ωc·Nωc)·m2·τ − b2 − k2·τ·(1 + Kp))/k2;
//   inner: m1·ẍ1 + b1·ẋ1 + (k1 + k2)·x1 = ka·u with x3 held (its coupling k2·x3 is a
//     disturbance the outer integral removes). The closed stage is of 3rd order (plant 2, ξ1);
//     its poles are placed at (s + ωc,i)²·(s + N·ωc,i):
//       τi = 1/(2ωc,i + Nωc,i − b1/m1),  Kp,i = (ωc,i²·Nωc,i·m1·τi − (k1 + k2))/ka,
//       Kd,i = ((ωc,i² + 2ωc,i·Nωc,i)·m1·τi − b1 − τi·(k1 + k2 + ka·Kp,i))/ka.
//   Defaults: ωc = √(k2/m2 + kp1) = 17.8 rad/s (eq. (18) with the paper's kp1 = 158.8: the
//   outer bandwidth of the controller it is compared with, as the LADRC rule), ωc,i = 5·ωc
//   (the stage separation of our kp2, kd2 and of the LADRC rule), N = 10 (a derivative filter
//   a decade above its stage; Åström & Hägglund's usual N = 8…20).
// validate() refuses bandwidths that are not > 0 and finite, N < 1, and a plant for which the
// rule gives a gain or a time constant that is not > 0 (ωc too low for it): named errors.
//
// Sampled form (discretize(ts)): the same law at sample k with the filters' exact ZOH updates,
// β = exp(−Ts/τ):  v_k = (y_k − ξ_k)·(1 − β)/Ts  (= (ξ_{k+1} − ξ_k)/Ts: a filtered difference,
// the plain backward difference when τ ≪ Ts),  ξ_{k+1} = ξ_k + (1 − β)·(y_k − ξ_k), and
// I_{k+1} = I_k + Ts·İ_k; order read y → u_k → update, as the paper's dSPACE loop.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "adrc/controller_concept.hpp"
#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"

namespace adrc {

/// The gains the rule gives (PidParameters::gains), in the units of the header's law.
template <typename Scalar = double>
struct PidGains {
  Scalar kp;    ///< outer proportional gain [m/m]
  Scalar ki;    ///< outer integral gain [1/s]
  Scalar kd;    ///< outer derivative gain [s]
  Scalar tau;   ///< outer derivative-filter time constant [s]
  Scalar kpi;   ///< inner proportional gain [V/m]
  Scalar kdi;   ///< inner derivative gain [V·s/m]
  Scalar taui;  ///< inner derivative-filter time constant [s]
};

template <typename Scalar = double>
struct PidParameters {
  Scalar omega_c = Scalar(17.821221012246802);   ///< outer stage's triple pole ωc [rad/s]
  Scalar omega_ci = Scalar(89.10610506123402);   ///< inner stage's double pole ωc,i [rad/s]
  Scalar n_filter = Scalar(10);                  ///< derivative-filter pole N·ω of each stage, N >= 1
  /// Actuator limit known to the controller [V], >= 0; 0 = none (then no anti-windup acts).
  double u_limit = 0.0;

  /// The rule of the header comment for an outer bandwidth omega_c [rad/s].
  static PidParameters from_rule(Scalar omega_c) { return {omega_c, Scalar(5) * omega_c, Scalar(10), 0.0}; }
  /// The rule applied to a nominal plant and the paper's outer gain kp1 [1/s²].
  static PidParameters from_rule(const PlantParameters<double>& nominal, double kp1 = 158.8) {
    return from_rule(Scalar(std::sqrt(nominal.k2 / nominal.m2 + kp1)));
  }

  void validate() const {
    constexpr const char* w = "PidParameters";
    detail::require_positive(w, "omega_c", detail::value_of(omega_c), "outer stage's pole [rad/s]");
    detail::require_positive(w, "omega_ci", detail::value_of(omega_ci), "inner stage's pole [rad/s]");
    detail::require_finite(w, "n_filter", detail::value_of(n_filter), "derivative-filter ratio N [-]");
    if (!(n_filter >= Scalar(1)))
      detail::fail(w, "n_filter", detail::value_of(n_filter), "derivative-filter ratio N [-]",
                   ">= 1 (the filter pole N·ω at or above its stage's)");
    detail::require_nonnegative(w, "u_limit", u_limit, "actuator limit known to the controller [V]");
  }

  /// The pole-placement rule on the nominal plant p. Throws adrc::invalid_argument, naming the
  /// bandwidth, when a gain or time constant it gives is not > 0.
  PidGains<Scalar> gains(const PlantParameters<Scalar>& p) const {
    validate();
    const Scalar wc = omega_c, po = n_filter * omega_c, wi = omega_ci, pi = n_filter * omega_ci;
    PidGains<Scalar> g;
    g.tau = Scalar(1) / (Scalar(3) * wc + po - p.b2 / p.m2);
    g.ki = wc * wc * wc * po * p.m2 * g.tau / p.k2;
    g.kp = (wc * wc * wc + Scalar(3) * wc * wc * po) * p.m2 * g.tau / p.k2 - Scalar(1) - g.ki * g.tau;
    g.kd = ((Scalar(3) * wc * wc + Scalar(3) * wc * po) * p.m2 * g.tau - p.b2 - p.k2 * g.tau * (Scalar(1) + g.kp)) / p.k2;
    const Scalar K = p.k1 + p.k2;
    g.taui = Scalar(1) / (Scalar(2) * wi + pi - p.b1 / p.m1);
    g.kpi = (wi * wi * pi * p.m1 * g.taui - K) / p.ka;
    g.kdi = ((wi * wi + Scalar(2) * wi * pi) * p.m1 * g.taui - p.b1 - g.taui * (K + p.ka * g.kpi)) / p.ka;
    auto positive = [](const char* field, const Scalar& bw, const Scalar& v, const char* what) {
      if (!(v > Scalar(0)))
        detail::fail("PidParameters", field, detail::value_of(bw), "pole [rad/s]",
                     (std::string("high enough for the nominal plant (the rule gives ") + what + " = " +
                      detail::format_value(detail::value_of(v)) + ", not > 0)")
                         .c_str());
    };
    positive("omega_c", wc, g.tau, "tau");
    positive("omega_c", wc, g.kp, "Kp");
    positive("omega_c", wc, g.ki, "Ki");
    positive("omega_c", wc, g.kd, "Kd");
    positive("omega_ci", wi, g.taui, "tau_i");
    positive("omega_ci", wi, g.kpi, "Kp_i");
    positive("omega_ci", wi, g.kdi, "Kd_i");
    return g;
  }

  template <typename T>
  PidParameters<T> cast() const {
    auto v = [](const Scalar& x) { return T(detail::value_of(x)); };
    return {v(omega_c), v(omega_ci), v(n_filter), u_limit};
  }
};

template <typename Scalar_ = double>
class CascadedPid {
 public:
  using Scalar = Scalar_;
  static constexpr int kStates = 3;
  using State = Eigen::Matrix<Scalar, 3, 1>;
  enum Index : int { kI = 0, kXi3, kXi1 };

  /// Named internal signals for recordings (signals() order), with units.
  static std::vector<std::string> signal_names() {
    return {"I [m*s]", "x4_hat [m/s]", "x2_hat [m/s]", "u_raw [V]"};
  }

  explicit CascadedPid(const PlantParameters<Scalar>& nominal = {}, const PidParameters<Scalar>& p = {})
      : nominal_((nominal.validate(), nominal)), p_(p), g_(p.gains(nominal)) {}

  const PidParameters<Scalar>& parameters() const { return p_; }
  const PidGains<Scalar>& gains() const { return g_; }
  const PlantParameters<Scalar>& nominal() const { return nominal_; }

  /// The law at (z, y, ref) given the two filtered derivatives v3, v1 [m/s].
  struct Law {
    Scalar x1r, u_raw, u, idot;
  };
  Law law(const State& z, const Measurement<Scalar>& y, const ReferenceSample<Scalar>& ref, const Scalar& v3,
          const Scalar& v1) const {
    Law l;
    const Scalar e = ref.r - y.y2;
    l.x1r = g_.kp * e + g_.ki * z(kI) + g_.kd * (ref.rd - v3);
    l.u_raw = g_.kpi * (l.x1r - y.y1) - g_.kdi * v1;
    l.u = detail::clamp_limit(l.u_raw, p_.u_limit);
    l.idot = e;
    if (p_.u_limit > 0) l.idot += (l.u - l.u_raw) * p_.omega_c / (g_.kpi * g_.ki);  // 1/Tt = ωc
    return l;
  }

  ControllerEval<Scalar, 3> evaluate(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& y,
                                     const ReferenceSample<Scalar>& ref) const {
    const Scalar v3 = (y.y2 - z(kXi3)) / g_.tau, v1 = (y.y1 - z(kXi1)) / g_.taui;
    const Law l = law(z, y, ref, v3, v1);
    ControllerEval<Scalar, 3> e;
    e.u = l.u;
    e.zdot << l.idot, v3, v1;
    return e;
  }

  /// x1r [m] and the recorded signals (signal_names() order) of the continuous form.
  RecordedSignals<4> signals(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& y,
                             const ReferenceSample<Scalar>& ref) const {
    const Scalar v3 = (y.y2 - z(kXi3)) / g_.tau, v1 = (y.y1 - z(kXi1)) / g_.taui;
    return record(z, law(z, y, ref, v3, v1), v3, v1);
  }

  std::vector<double> events(double, double) const { return {}; }
  /// 1e-7 m: the plant resolution the paper controller's reproduction setting (ε = 1e-5 m) uses.
  double position_tolerance() const { return 1e-7; }
  /// The integral [m·s] and both filter states [m] at the plant's position resolution.
  Eigen::Matrix<double, 3, 1> absolute_tolerance() const { return Eigen::Matrix<double, 3, 1>::Constant(1e-7); }
  void require_continuous(const char*) const {}  // continuous in the state (clamp, back-calculation)

  template <typename T>
  CascadedPid<T> cast() const {
    return CascadedPid<T>(nominal_.template cast<T>(), p_.template cast<T>());
  }

  /// The sampled form at sample time ts [s] > 0.
  class Discrete {
   public:
    Discrete(const CascadedPid& c, Scalar ts) : c_(c), ts_(ts) {
      detail::require_positive("CascadedPid::discretize", "ts", detail::value_of(ts), "sample time [s]");
      using std::exp;
      a3_ = Scalar(1) - exp(-ts / c.g_.tau);
      a1_ = Scalar(1) - exp(-ts / c.g_.taui);
    }
    /// One sample from the stored state z_k (read → u_k → update).
    SampledEval<Scalar, 3> step(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& y,
                                const ReferenceSample<Scalar>& ref) const {
      const Scalar d3 = a3_ * (y.y2 - z(kXi3)), d1 = a1_ * (y.y1 - z(kXi1));
      const Law l = c_.law(z, y, ref, d3 / ts_, d1 / ts_);
      SampledEval<Scalar, 3> s;
      s.u = l.u;
      s.next << z(kI) + ts_ * l.idot, z(kXi3) + d3, z(kXi1) + d1;
      return s;
    }
    /// The recorded signals at sample k (as step() computes them).
    RecordedSignals<4> signals(const Scalar& /*t*/, const State& z, const Measurement<Scalar>& y,
                               const ReferenceSample<Scalar>& ref) const {
      const Scalar v3 = a3_ * (y.y2 - z(kXi3)) / ts_, v1 = a1_ * (y.y1 - z(kXi1)) / ts_;
      return c_.record(z, c_.law(z, y, ref, v3, v1), v3, v1);
    }

   private:
    CascadedPid c_;
    Scalar ts_, a3_{}, a1_{};
  };
  Discrete discretize(Scalar ts) const { return Discrete(*this, ts); }

 private:
  RecordedSignals<4> record(const State& z, const Law& l, const Scalar& v3, const Scalar& v1) const {
    RecordedSignals<4> r;
    r.x1r = detail::value_of(l.x1r);
    r.values = {detail::value_of(z(kI)), detail::value_of(v3), detail::value_of(v1), detail::value_of(l.u_raw)};
    return r;
  }

  PlantParameters<Scalar> nominal_;
  PidParameters<Scalar> p_;
  PidGains<Scalar> g_;
};

}  // namespace adrc
