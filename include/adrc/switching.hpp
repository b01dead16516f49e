// adrc/switching.hpp — the switching function φ(e) of the sliding-mode observers (27), (28).
//
// The paper uses φ = sign. A variable-step ODE solver needs a continuous φ; we offer
//   Sign           φ(e) = sign(e)            (exact; for fixed-step Euler, as on the dSPACE)
//   BoundaryLayer  φ(e) = e / (|e| + ε)
//   Tanh           φ(e) = tanh(e / ε)
// e is an output estimation error [m]; ε [m] is the boundary-layer width, > 0 for the smooth
// kinds. Inside |e| ≲ ε the injection c·φ(e) acts like a linear gain c/ε, so ε sets how close
// the regularized observer stays to the ideal sliding mode (see docs/model.md).
#pragma once

#include <cmath>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"

namespace adrc {

enum class Switching { Sign, BoundaryLayer, Tanh };

inline const char* to_string(Switching s) {
  switch (s) {
    case Switching::Sign: return "sign";
    case Switching::BoundaryLayer: return "boundary_layer";
    case Switching::Tanh: return "tanh";
  }
  return "?";
}

template <typename Scalar = double>
struct SwitchingFunction {
  Switching kind = Switching::Tanh;
  Scalar epsilon = Scalar(1e-7);  ///< boundary layer [m], > 0 unless kind == Sign

  void validate() const {
    if (kind != Switching::Sign)
      detail::require_positive("SwitchingFunction", "epsilon", epsilon, "boundary layer [m]");
  }

  Scalar operator()(const Scalar& e) const {
    using std::abs;
    using std::tanh;
    switch (kind) {
      case Switching::Sign: return detail::sign(e);
      case Switching::BoundaryLayer: return e / (abs(e) + epsilon);
      case Switching::Tanh: return tanh(e / epsilon);
    }
    return detail::sign(e);
  }

  /// φ′(e) [1/m]: (1 − tanh²(e/ε))/ε for Tanh, ε/(|e| + ε)² for BoundaryLayer, and 0 for Sign
  /// (its derivative almost everywhere; the impulse at e = 0 is not representable).
  Scalar derivative(const Scalar& e) const {
    using std::abs;
    using std::tanh;
    switch (kind) {
      case Switching::Sign: return Scalar(0);
      case Switching::BoundaryLayer: {
        const Scalar q = abs(e) + epsilon;
        return epsilon / (q * q);
      }
      case Switching::Tanh: {
        const Scalar th = tanh(e / epsilon);
        return (Scalar(1) - th * th) / epsilon;
      }
    }
    return Scalar(0);
  }

  template <typename T>
  SwitchingFunction<T> cast() const {
    return SwitchingFunction<T>{kind, T(detail::value_of(epsilon))};
  }
};

}  // namespace adrc
