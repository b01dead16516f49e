// adrc/play_operator.hpp — hysteretic backlash: the play (backlash) operator, Figs. 3–4.
//
// Input x(t) [m] (here the relative position Δx = x3 − x1), band width d [m] (total play).
// The output p(t) [m] follows the input with a lag of at most d/2 and keeps its value while
// the input moves inside the band (memory on reversal):
//     p_k = max( x_k − d/2, min( x_k + d/2, p_{k−1} ) ).
// Hence |x − p| ≤ d/2 always. Its complement s = x − p is the stop operator, the
// "saturation with hysteresis" SatH of Fig. 4 and eq. (2): s ∈ [−d/2, d/2].
//
// Used as the "true" backlash of a realistic plant: the spring-2 deflection is p(Δx) instead of
// the memoryless smooth dead zone DZ(Δx) of eq. (3)–(4). The operator is rate-independent and
// stateful; call update() once per time step with the current input.
#pragma once

#include <algorithm>

#include "adrc/detail/scalar.hpp"
#include "adrc/detail/validation.hpp"

namespace adrc {

template <typename Scalar = double>
class PlayOperator {
 public:
  /// @param d       total play [m], > 0 and finite.
  /// @param initial initial output p_0 [m], finite.
  explicit PlayOperator(Scalar d = Scalar(0.001), Scalar initial = Scalar(0)) : d_(d), p_(initial) {
    detail::require_positive("PlayOperator", "d", d_, "backlash length [m]");
    detail::require_finite("PlayOperator", "initial", p_, "initial output [m]");
  }

  /// Feeds input x [m] and returns the new output p [m].
  Scalar update(const Scalar& x) {
    const Scalar h = d_ / Scalar(2);
    const Scalar upper = x + h;
    const Scalar lower = x - h;
    if (p_ > upper) p_ = upper;
    if (p_ < lower) p_ = lower;
    return p_;
  }

  /// Output p [m] after the last update.
  Scalar output() const { return p_; }
  /// Stop operator s = x − p [m] for the input x of the last update (SatH of Fig. 4).
  Scalar stop(const Scalar& x) const { return x - p_; }
  Scalar d() const { return d_; }
  void reset(const Scalar& p) { p_ = p; }

 private:
  Scalar d_;
  Scalar p_;
};

using PlayOperatord = PlayOperator<double>;

/// One sample of the play operator of half-width h [m] (total play 2h) on the input x [m] from
/// the held output p [m]: clamp(p, x − h, x + h), the update above as a pure function, for
/// controllers that keep p in their own state (adrc/play_inverse_adrc.hpp, adrc/ladrc_play_inverse.hpp).
template <typename Scalar>
Scalar play_step(const Scalar& p, const Scalar& x, const Scalar& h) {
  return std::min(Scalar(x + h), std::max(Scalar(x - h), p));
}

}  // namespace adrc
