// adrc/sim/sampled_simulation.hpp — sampled-data emulation of the paper's experiments (§5.2):
// the discrete controller, observers and filters (adrc/sampled_controller.hpp) at a sample time
// Ts, driving a continuous true plant (adrc/emulated_plant.hpp) through a zero-order hold, with
// encoder, noise, DAC, amplifier-limit and delay effects.
//
// One sample k, t_k = k·Ts, in this order (tested in tests/sampled_simulation_test.cpp):
//   1. read the sensors:   y1 = Q(x1(t_k) + n1), y2 = Q(x3(t_k) + n2) [m]
//                          Q(y) = q·round(y/q) with the encoder resolution q (ECP 210: 2 266
//                          counts/cm, q = 4.4e-6 m); n ~ N(0, σ²), seeded; each effect optional;
//   2. compute u_k [V] by (35)–(36) from y and the controller state z_k;
//   3. update the observers and filters to z_{k+1} (Euler, or ZOH for the filters);
//   4. the actuator: v_k = clamp(D(u_k), ±u_max) with D the DAC quantizer (LSB = 2·u_max/2^bits);
//      with the one-sample delay, v_{k−1} (v_{−1} = 0) is applied instead;
//   5. the plant integrates over [t_k, t_{k+1}) with the applied voltage held.
// Plant integrators (PlantIntegrator):
//   Rk4    ⌈Ts/plant_max_step⌉ RK4 substeps per sample (default substep ≤ 5e-6 s: 2 substeps at
//          the paper's Ts = 1e-5 s). Chosen by measurement (docs/performance.md): the plant's
//          fastest mode is ≈ 30 rad/s, so the RK4 error per sample is ~ (30·5e-6)^5 ≈ 1e-19.
//   Cvode  CVODE BDF re-initialized at every sample (CVodeReInit, one CVode call to t_{k+1});
//          memoryless backlash models only. Offered to check Rk4 (tests) and to measure it.
// Recorded rows (adrc/sim/recorder.hpp columns) are taken at the sample instants every
// output_dt; u is the applied voltage v; x are the true states; Γ and Ψ are the true
// disturbances of the emulated plant (with its backlash model), Ψ's ẋ1r, ẍ1r terms evaluated by
// the chain rule along the flow with φ' = 0 (the impulses of the exact sign excluded, as in
// the continuous recorder).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "adrc/closed_loop.hpp"
#include "adrc/emulated_plant.hpp"
#include "adrc/sampled_controller.hpp"
#include "adrc/sim/cvode_integrator.hpp"
#include "adrc/sim/random.hpp"
#include "adrc/sim/recorder.hpp"
#include "adrc/sim/simulate.hpp"

namespace adrc::sim {

/// ECP model 210 encoder resolution: 2 266 counts per cm [m/count].
inline constexpr double kEcpEncoderResolution = 0.01 / 2266.0;

struct SensorOptions {
  double encoder_resolution = 0.0;  ///< q [m/count], >= 0; 0 = no quantization
  double noise_std = 0.0;           ///< σ of additive Gaussian noise on y1, y2 [m], >= 0
  std::uint64_t noise_seed = 0;     ///< seed of the noise stream

  void validate() const {
    detail::require_nonnegative("SensorOptions", "encoder_resolution", encoder_resolution,
                                "encoder resolution [m/count]");
    detail::require_nonnegative("SensorOptions", "noise_std", noise_std,
                                "measurement noise standard deviation [m]");
  }
};

struct ActuatorOptions {
  double u_max = 0.0;            ///< amplifier limit |v| <= u_max [V], >= 0; 0 = no limit
  int dac_bits = 0;              ///< DAC resolution over [−u_max, u_max], 0 = off, else 2..32
  bool one_sample_delay = false;  ///< apply u_{k−1} during sample k (computation delay)

  void validate() const {
    detail::require_nonnegative("ActuatorOptions", "u_max", u_max, "amplifier limit [V]");
    if (dac_bits != 0 && (dac_bits < 2 || dac_bits > 32))
      detail::fail("ActuatorOptions", "dac_bits", dac_bits, "DAC resolution [bits]",
                   "0 (off) or in 2..32");
    if (dac_bits != 0 && u_max == 0.0)
      detail::fail("ActuatorOptions", "dac_bits", dac_bits, "DAC resolution [bits]",
                   "0 when u_max = 0 (the DAC range is [-u_max, u_max])");
  }
  double dac_lsb() const { return dac_bits ? 2.0 * u_max / std::ldexp(1.0, dac_bits) : 0.0; }
};

enum class PlantIntegrator { Rk4, Cvode };

inline const char* to_string(PlantIntegrator p) { return p == PlantIntegrator::Rk4 ? "rk4" : "cvode"; }

struct SampledOptions {
  double ts = 1e-5;  ///< controller sample time [s], > 0 (paper: 1e-5; ECP's own: 4.42e-3)
  SampledDiscretization discretization = SampledDiscretization::Euler;
  PlantIntegrator integrator = PlantIntegrator::Rk4;
  double plant_max_step = 5e-6;  ///< largest RK4 substep [s], > 0
  CvodeOptions cvode{};          ///< PlantIntegrator::Cvode only
  BacklashModel backlash = BacklashModel::Smooth;  ///< the true plant's backlash
  SensorOptions sensors{};
  ActuatorOptions actuator{};

  void validate() const {
    detail::require_positive("SampledOptions", "ts", ts, "sample time [s]");
    detail::require_positive("SampledOptions", "plant_max_step", plant_max_step,
                             "largest plant substep [s]");
    cvode.validate();
    sensors.validate();
    actuator.validate();
    if (integrator == PlantIntegrator::Cvode && backlash == BacklashModel::Play)
      detail::fail("SampledOptions", "integrator", 1.0, "plant integrator (1 = cvode)",
                   "rk4 with the play-operator backlash (the operator is stateful)");
  }
  int substeps() const { return std::max(1, static_cast<int>(std::ceil(ts / plant_max_step - 1e-9))); }

  /// Everything ideal: no quantization, noise, limit or delay; smooth backlash; Ts = ts.
  static SampledOptions ideal(double ts = 1e-5) {
    SampledOptions o;
    o.ts = ts;
    return o;
  }
  /// Ideal at the ECP 210 controller's own sample time, 4.42 ms.
  static SampledOptions ecp_ideal() { return ideal(4.42e-3); }
  /// The experiment emulation of the _exp runs: the paper's Euler at 1e-5 s, ECP encoder
  /// quantization on x1 and x3, a ±10 V amplifier behind a 16-bit DAC (dSPACE DS1103), the
  /// play-operator backlash; no added noise, no delay.
  static SampledOptions experiment() {
    SampledOptions o = ideal(1e-5);
    o.sensors.encoder_resolution = kEcpEncoderResolution;
    o.actuator.u_max = 10.0;
    o.actuator.dac_bits = 16;
    o.backlash = BacklashModel::Play;
    return o;
  }
};

/// One recorded sample: the Row plus what the controller saw and commanded.
struct SampledRow {
  Row row;
  double y1, y2;    ///< measured x1, x3 after noise and quantization [m]
  double u_command;  ///< u_k of (36) before the actuator [V] (row.u is the applied voltage)
};

/// Counters of one sampled run.
struct SampledStats {
  long samples = 0;            ///< controller samples taken
  long saturated_samples = 0;  ///< samples with |u_k| > u_max (the limit was active)
  double max_abs_u_command = 0.0;  ///< max |u_k| before the actuator [V]
  long plant_substeps = 0;         ///< RK4 substeps (Rk4)
  SolverStats cvode{};             ///< summed CVODE counters (Cvode)
};

namespace detail_sampled {

inline double quantize(double y, double q) { return q > 0.0 ? q * std::nearbyint(y / q) : y; }

}  // namespace detail_sampled

namespace detail_sampled {

/// The sensor → controller → actuator → ZOH plant loop, for any controller adapter `ctrl` with
///   double step(double t, double y1, double y2, const ReferenceSample<double>& ref, bool record)
///       u_k from the measurements (and, when record, keep what row() needs), advancing z;
///   Row row(double t, const Eigen::Vector4d& x, const Eigen::Vector4d& xdot, double u_applied,
///           const ReferenceSample<double>& ref) const      the recorded row of that sample.
/// The true plant is cfg.truth (or cfg.nominal), cfg.forces, cfg.reference.
template <typename Ctrl, typename OnRow>
SampledStats sampled_loop(const ClosedLoopConfig<double>& cfg, const SampledOptions& so,
                          const SimulationOptions& opt, Ctrl& ctrl, OnRow&& on_row) {
  so.validate();
  opt.validate();
  const double ts = so.ts;
  const long stride = std::lround(opt.output_dt / ts);
  if (stride < 1 || std::abs(static_cast<double>(stride) * ts - opt.output_dt) > 1e-9 * opt.output_dt)
    adrc::detail::fail("SimulationOptions", "output_dt", opt.output_dt, "output step [s]",
                       "an integer multiple of the sample time ts");
  const long n_samples = std::lround(std::floor(opt.t_final / ts + 1e-9));

  EmulatedPlant<double> plant(cfg.truth.value_or(cfg.nominal), so.backlash, cfg.forces);
  Xoshiro256ss noise(so.sensors.noise_seed);
  const double sigma = so.sensors.noise_std, q = so.sensors.encoder_resolution;
  const double u_max = so.actuator.u_max > 0 ? so.actuator.u_max : std::numeric_limits<double>::infinity();
  const double lsb = so.actuator.dac_lsb();
  const int nsub = so.substeps();
  const double h = ts / nsub;

  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  double u_applied = 0.0, u_pending = 0.0;
  SampledStats st;

  // PlantIntegrator::Cvode: one CVODE instance, re-initialized at every sample.
  std::optional<CvodeIntegrator> cv;
  if (so.integrator == PlantIntegrator::Cvode) {
    auto rhs = [&plant, &u_applied](double, const double* y, double* yd) {
      Eigen::Map<Eigen::Vector4d> out(yd);
      out = plant.derivative(Eigen::Map<const Eigen::Vector4d>(y), u_applied);
    };
    Eigen::VectorXd atol(4);
    atol << 1e-10, 1e-8, 1e-10, 1e-8;
    cv.emplace(rhs, CvodeIntegrator::Jacobian{}, 0.0, Eigen::VectorXd(x), atol, so.cvode);
  }

  for (long k = 0; k <= n_samples; ++k) {
    const double t = static_cast<double>(k) * ts;
    detail_sim::check_plant(x, t, opt.divergence_limit, "simulate_sampled");
    if (k == n_samples && k % stride != 0) break;
    // 1. sensors
    double y1 = x(0), y2 = x(2);
    if (sigma > 0) {
      y1 += sigma * noise.normal();
      y2 += sigma * noise.normal();
    }
    y1 = quantize(y1, q);
    y2 = quantize(y2, q);
    // 2.–3. controller (u_k from z_k, then z_{k+1})
    const ReferenceSample<double> ref = std::visit([&](const auto& r) { return r(t); }, cfg.reference);
    const bool record = k % stride == 0;
    const double u = ctrl.step(t, y1, y2, ref, record);
    ++st.samples;
    // 4. actuator
    st.max_abs_u_command = std::max(st.max_abs_u_command, std::abs(u));
    if (std::abs(u) > u_max) ++st.saturated_samples;
    double v = std::clamp(u, -u_max, u_max);
    if (lsb > 0) v = std::clamp(lsb * std::nearbyint(v / lsb), -u_max, u_max);
    if (so.actuator.one_sample_delay) {
      u_applied = u_pending;
      u_pending = v;
    } else {
      u_applied = v;
    }
    if (record) on_row(SampledRow{ctrl.row(t, x, plant.derivative(x, u_applied), u_applied, ref), y1, y2, u});
    if (k == n_samples) break;
    // 5. plant over [t_k, t_{k+1}) under ZOH
    if (cv) {
      cv->reinit(t, x);
      x = cv->advance(t + ts);
    } else {
      plant.advance(x, u_applied, h, nsub);
      st.plant_substeps += nsub;
    }
  }
  if (cv) st.cvode = cv->stats();
  return st;
}

/// The paper's controller (SampledController) in the loop; its rows carry the true Γ and Ψ of
/// the emulated plant, Ψ's ẋ1r, ẍ1r terms by the chain rule along the flow with φ' = 0.
class PaperAdapter {
 public:
  PaperAdapter(const ClosedLoopConfig<double>& cfg, const SampledOptions& so)
      : cfg_(cfg), ctrl_(cfg, so.ts, so.discretization) {
    const PlantParameters<double>& nom = cfg.nominal;
    k12_m1 = (nom.k1 + nom.k2) / nom.m1;
    b1_m1 = nom.b1 / nom.m1;
    k2_m1 = nom.k2 / nom.m1;
    ka_m1 = nom.ka / nom.m1;
    k2_m2 = nom.k2 / nom.m2;
    b2_m2 = nom.b2 / nom.m2;
    m2_k2 = nom.m2 / nom.k2;
  }
  double step(double t, double y1, double y2, const ReferenceSample<double>& ref, bool record) {
    if (record) zk_ = ctrl_.state();
    s_ = ctrl_.step(t, y1, y2, ref);
    return s_.ctrl.u;
  }
  Row row(double t, const Eigen::Vector4d& x, const Eigen::Vector4d& xd, double u_applied,
          const ReferenceSample<double>& ref) const {
    using SC = SampledController<double>;
    const auto& g = cfg_.gains;
    const double c5 = cfg_.observer.c5;
    const Compensation comp = cfg_.schedule.at(t);
    const auto& zd = s_.zdot;
    double x1r_dot =
        m2_k2 * (k2_m2 * ref.rd + b2_m2 * ref.rdd + ref.rddd - (comp.gamma ? zd(SC::kGamma) : 0.0) -
                 g.kp1 * (x(3) - ref.rd) - g.kd1 * (zd(SC::kX4Hat) - ref.rdd));
    if (cfg_.inverse.enabled()) {  // the backlash inverse's shift rate (adrc/controller.hpp)
      const double x1r0 = ctrl_.cascade().virtual_reference(ref, s_.ctrl.e1, s_.ctrl.e2_hat,
                                                            comp.gamma ? zk_(SC::kGamma) : 0.0);
      const double kk = ctrl_.cascade().inverse_slope(x1r0, x(2));
      x1r_dot = x1r_dot * (1.0 + kk) - kk * x(3);
    }
    const double x4hat_ddot = k2_m2 * (x(1) - x(3)) - b2_m2 * zd(SC::kX4Hat) + c5 * (x(3) - zd(SC::kX3Hat));
    const double x1r_ddot =
        m2_k2 * (k2_m2 * ref.rdd + b2_m2 * ref.rddd + ref.rdddd - (comp.gamma ? zd(SC::kGammaDot) : 0.0) -
                 g.kp1 * (xd(3) - ref.rdd) - g.kd1 * (x4hat_ddot - ref.rddd));
    // e1, e3 from the true states, not the quantized measurements.
    Row r = common_row(t, ref, x, s_.ctrl.x1r, u_applied);
    r.x3_hat() = zk_(SC::kX3Hat);
    r.x4_hat() = zk_(SC::kX4Hat);
    r.e3_hat() = zk_(SC::kE3Hat);
    r.e4_hat() = zk_(SC::kE4Hat);
    r.gamma_hat() = zk_(SC::kGamma);
    r.psi_hat() = zk_(SC::kPsi);
    r.gamma() = xd(3) - (k2_m2 * (x(0) - x(2)) - b2_m2 * x(3));
    r.psi() = xd(1) - (-k12_m1 * x(0) - b1_m1 * x(1) + k2_m1 * x(2) + ka_m1 * u_applied) - b1_m1 * x1r_dot -
              x1r_ddot;
    r.e4() = x(1) - x1r_dot;
    return r;
  }

 private:
  const ClosedLoopConfig<double>& cfg_;
  SampledController<double> ctrl_;
  SampledController<double>::State zk_ = SampledController<double>::State::Zero();  ///< z_k of a recorded sample
  SampledStep<double> s_{};
  double k12_m1, b1_m1, k2_m1, ka_m1, k2_m2, b2_m2, m2_k2;
};

/// A sampled form's own signals(t, z_k, y_k, ref), the continuous form's signature.
template <typename D, typename State, typename = void>
struct has_discrete_signals : std::false_type {};
template <typename D, typename State>
struct has_discrete_signals<D, State, std::void_t<decltype(std::declval<const D&>().signals(
                                          0.0, std::declval<const State&>(), Measurement<double>{},
                                          ReferenceSample<double>{}))>> : std::true_type {};

/// A controller whose sampled form takes a SampledDiscretization: discretize(ts, method).
template <typename C, typename = void>
struct has_discretization_choice : std::false_type {};
template <typename C>
struct has_discretization_choice<
    C, std::void_t<decltype(std::declval<const C&>().discretize(1.0, SampledDiscretization::Euler))>>
    : std::true_type {};

/// Any controller of adrc/controller_concept.hpp in the loop, by its sampled form; its rows
/// carry the common columns and the controller's signals at z_k.
template <typename Controller>
class ControllerAdapter {
 public:
  /// so.discretization goes to a controller that offers the choice; one that does not has its
  /// own fixed form and is refused anything but the default (Euler), by name.
  ControllerAdapter(const Controller& c, const SampledOptions& so) : c_(c), disc_(discretize(c, so)) {}
  double step(double t, double y1, double y2, const ReferenceSample<double>& ref, bool record) {
    const Measurement<double> y{y1, y2};
    if (record) {
      // The sampled form's own signals when it has them (what step() computes from z_k), else
      // the continuous form's at z_k.
      if constexpr (has_discrete_signals<decltype(disc_), typename Controller::State>::value)
        sig_ = disc_.signals(t, z_, y, ref);
      else
        sig_ = c_.signals(t, z_, y, ref);
    }
    const auto s = disc_.step(t, z_, y, ref);
    z_ = s.next;
    return s.u;
  }
  Row row(double t, const Eigen::Vector4d& x, const Eigen::Vector4d&, double u_applied,
          const ReferenceSample<double>& ref) const {
    Row r = common_row(t, ref, x, sig_.x1r, u_applied);
    static_assert(decltype(sig_.values)().size() <= static_cast<std::size_t>(Row::kSignals));
    for (std::size_t i = 0; i < sig_.values.size(); ++i) r.s[i] = sig_.values[i];
    return r;
  }

 private:
  static auto discretize(const Controller& c, const SampledOptions& so) {
    if constexpr (has_discretization_choice<Controller>::value) {
      return c.discretize(so.ts, so.discretization);
    } else {
      if (so.discretization != SampledDiscretization::Euler)
        throw invalid_argument(std::string("sampled.discretization = ") + to_string(so.discretization) +
                               " does not apply to this controller: its sampled form is its own (use euler)");
      return c.discretize(so.ts);
    }
  }

  Controller c_;
  decltype(std::declval<const Controller&>().discretize(1.0)) disc_;
  typename Controller::State z_ = Controller::State::Zero();
  decltype(std::declval<const Controller&>().signals(0.0, std::declval<const typename Controller::State&>(),
                                                     Measurement<double>{}, ReferenceSample<double>{})) sig_{};
};

}  // namespace detail_sampled

/// Runs the sampled-data loop of cfg (nominal plant, gains, observer gains, filter, switching
/// function, schedule, reference; the true plant is cfg.truth or the nominal one) from rest
/// over opt.t_final and calls on_row(const SampledRow&) every opt.output_dt, which must be a multiple
/// of so.ts. Throws adrc::invalid_argument for bad options and adrc::solver_error (flag
/// DIVERGED or NON_FINITE_STATE, with t and the state) when the plant leaves the bounds.
template <typename OnRow>
SampledStats simulate_sampled(const ClosedLoopConfig<double>& cfg, const SampledOptions& so,
                              const SimulationOptions& opt, OnRow&& on_row) {
  so.validate();
  detail_sampled::PaperAdapter a(cfg, so);
  return detail_sampled::sampled_loop(cfg, so, opt, a, on_row);
}

/// The same loop with any controller of adrc/controller_concept.hpp (its sampled form at
/// so.ts); cfg gives the true plant, forces and reference only. so.discretization goes to a
/// controller whose discretize() takes one (the play inverse); for any other controller a value
/// other than Euler throws adrc::invalid_argument naming the key.
template <typename Controller, typename OnRow>
SampledStats simulate_sampled(const ClosedLoopConfig<double>& cfg, const Controller& controller,
                              const SampledOptions& so, const SimulationOptions& opt, OnRow&& on_row) {
  so.validate();
  detail_sampled::ControllerAdapter<Controller> a(controller, so);
  return detail_sampled::sampled_loop(cfg, so, opt, a, on_row);
}

}  // namespace adrc::sim
