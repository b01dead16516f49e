// adrc/controller_concept.hpp — what makes a type an output-feedback controller of the
// two-mass plant, so that adrc::ControlLoop (adrc/control_loop.hpp), the CVODE and Euler
// drivers (adrc/sim/simulate.hpp) and the tools accept any controller, chosen at compile time
// (odeint's "a system is a functor": duck typing, no virtual base class).
//
// A controller C, templated on its scalar (double, or an Eigen::AutoDiffScalar for the
// Jacobian), provides:
//   using Scalar;                              the scalar type
//   static constexpr int kStates;              n >= 0, the size of its own state z
//   using State = Eigen::Matrix<Scalar, kStates, 1>;
//   ControllerEval<Scalar, kStates> evaluate(const Scalar& t, const State& z,
//                                            const Measurement<Scalar>& y,
//                                            const ReferenceSample<Scalar>& ref) const;
//       the continuous-time form: u [V] and dz/dt from t [s], z, the measurements
//       y = (x1, x3) [m] and the reference sample (r, ṙ, r̈, ...). No algebraic loop: u may not
//       depend on dz/dt.
//   std::vector<double> events(double t0, double t1) const;
//       times in (t0, t1) where evaluate() is discontinuous in t (switch-on times, ...).
//   double position_tolerance() const;
//       CVODE's absolute tolerance of the plant positions [m] this controller needs resolved
//       (velocities get 100× that [m/s]);
//   Eigen::Matrix<double, kStates, 1> absolute_tolerance() const;
//       CVODE's absolute tolerances of z, in z's units.
//   void require_continuous(const char* who) const;
//       throws adrc::invalid_argument when evaluate() is discontinuous in z (the exact sign):
//       CVODE needs a continuous right-hand side.
//   template <typename T> <C of scalar T> cast() const;
//   static std::vector<std::string> signal_names();   names with units of its recorded signals
//   RecordedSignals<M> signals(t, z, y, ref) const;    x1r [m] and those signals' values
//   The sampled form, one step at Ts in the order read → u → update:
//     SampledEval<Scalar, kStates> step(const Scalar& t, const State& z, const Measurement<Scalar>& y,
//                                       const ReferenceSample<Scalar>& ref) const
//   of the object returned by discretize(double ts) (the discrete matrices are computed once).
// Parameters are a struct with defaults and validate(), as everywhere in adrc.
//
// is_controller<C> checks the members above at compile time; ControlLoop static_asserts it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <type_traits>
#include <utility>
#include <vector>

#include "adrc/reference.hpp"

namespace adrc {

/// The measured outputs (9)–(10): y1 = x1, y2 = x3 [m].
template <typename Scalar = double>
struct Measurement {
  Scalar y1 = Scalar(0);  ///< x1 [m]
  Scalar y2 = Scalar(0);  ///< x3 [m]
};

/// The continuous-time form's result: the control and the controller state's derivative.
template <typename Scalar, int N>
struct ControllerEval {
  Scalar u = Scalar(0);  ///< [V]
  Eigen::Matrix<Scalar, N, 1> zdot = Eigen::Matrix<Scalar, N, 1>::Zero();
};

/// What a controller records besides the common columns: the virtual reference x1r [m] of
/// its cascade and N named signals (C::signal_names(), with units).
template <int N>
struct RecordedSignals {
  double x1r = 0;
  std::array<double, N> values{};
};

/// The sampled form's result: u_k, computed from z_k (before the update), and z_{k+1}.
template <typename Scalar, int N>
struct SampledEval {
  Scalar u = Scalar(0);  ///< [V]
  Eigen::Matrix<Scalar, N, 1> next = Eigen::Matrix<Scalar, N, 1>::Zero();
};

namespace detail {
template <typename C, typename = void>
struct is_controller_impl : std::false_type {};
template <typename C>
struct is_controller_impl<
    C, std::void_t<typename C::Scalar, typename C::State, decltype(C::kStates),
                   decltype(std::declval<const C&>().evaluate(
                       std::declval<const typename C::Scalar&>(), std::declval<const typename C::State&>(),
                       std::declval<const Measurement<typename C::Scalar>&>(),
                       std::declval<const ReferenceSample<typename C::Scalar>&>())),
                   decltype(std::declval<const C&>().events(0.0, 1.0)),
                   decltype(std::declval<const C&>().absolute_tolerance()),
                   decltype(std::declval<const C&>().position_tolerance()),
                   decltype(std::declval<const C&>().require_continuous("")),
                   decltype(std::declval<const C&>().template cast<double>())>>
    : std::bool_constant<std::is_same_v<typename C::State,
                                        Eigen::Matrix<typename C::Scalar, C::kStates, 1>>> {};
}  // namespace detail

/// True when C has every member listed in the header comment.
template <typename C>
inline constexpr bool is_controller = detail::is_controller_impl<C>::value;

}  // namespace adrc
