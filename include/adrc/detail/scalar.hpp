// adrc/detail/scalar.hpp — scalar helpers shared by every Scalar-templated header.
//
// Every model in adrc is a template on Scalar and must work for float, double and
// Eigen::AutoDiffScalar<...> (used for Jacobians). This header supplies the few
// operations that the standard library and Eigen 3.4 do not provide uniformly:
//   value_of(x)  the plain double value of x (recursing through nested AutoDiff);
//   log1p(x)     Eigen 3.4's AutoDiffScalar has no log1p; d/dx log1p(x) = 1/(1+x);
//   expm1(x)     likewise missing; d/dx expm1(x) = e^x;
//   sign(x)      sign with sign(0) = 0, derivative 0 almost everywhere;
//   clamp_limit(x, limit)  x clamped to ±limit for limit > 0, x itself otherwise (the
//                controllers' actuator limits, where 0 means none).
// It does not include <unsupported/Eigen/AutoDiff>: AutoDiff types are detected by
// their derivatives() member, so the core target depends on Eigen's core only.
#pragma once

#include <cmath>
#include <type_traits>
#include <utility>

namespace adrc::detail {

template <typename T, typename = void>
struct is_autodiff : std::false_type {};
template <typename T>
struct is_autodiff<T, std::void_t<decltype(std::declval<const T&>().derivatives())>>
    : std::true_type {};
template <typename T>
inline constexpr bool is_autodiff_v = is_autodiff<T>::value;

/// The plain value of x as a double (for validation and messages).
template <typename T>
double value_of(const T& x) {
  if constexpr (is_autodiff_v<T>) {
    return value_of(x.value());
  } else {
    return static_cast<double>(x);
  }
}

/// log(1 + x), accurate for small x, for arithmetic and AutoDiff scalars.
template <typename T>
T log1p(const T& x) {
  if constexpr (is_autodiff_v<T>) {
    using Value = std::decay_t<decltype(x.value())>;
    const Value v = x.value();
    const Value slope = Value(1) / (Value(1) + v);
    return T(detail::log1p(v), x.derivatives() * slope);
  } else {
    return std::log1p(x);
  }
}

/// expm1(x) = e^x − 1 without cancellation; AutoDiff: d/dx expm1(x) = e^x.
template <typename T>
T expm1(const T& x) {
  if constexpr (is_autodiff_v<T>) {
    using Value = std::decay_t<decltype(x.value())>;
    const Value v = x.value();
    return T(detail::expm1(v), x.derivatives() * Value(std::exp(v)));
  } else {
    return std::expm1(x);
  }
}

/// sign(x) in {-1, 0, 1}. For AutoDiff the derivative is 0 (a.e. correct).
template <typename T>
T sign(const T& x) {
  if (x > T(0)) return T(1);
  if (x < T(0)) return T(-1);
  return T(0);
}

/// x clamped to [−limit, limit] when limit > 0; x unchanged when limit <= 0 (no limit). The
/// clamped value carries no derivative (AutoDiff).
template <typename T>
T clamp_limit(const T& x, double limit) {
  if (!(limit > 0.0)) return x;
  const T lim = static_cast<T>(limit);
  if (x > lim) return lim;
  if (x < -lim) return -lim;
  return x;
}

}  // namespace adrc::detail
