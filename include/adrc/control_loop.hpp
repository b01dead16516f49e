// adrc/control_loop.hpp — the two-mass plant closed by any controller (adrc/controller_concept.hpp)
// as one ODE.
//
// State X (4 + n): X0..X3 the plant x1 [m], x2 [m/s], x3 [m], x4 [m/s] (eqs. (5)–(8), true
// parameters), X4.. the controller's own state z (n = Controller::kStates, its units).
// Evaluation at time t: r(t); y = (x1, x3); (u, ż) = controller.evaluate(t, z, y, r(t));
// ẋ = plant(x, u). Discontinuities in t (reference edges, the controller's switch times) are
// listed by events(); the drivers stop there.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <variant>
#include <vector>

#include "adrc/controller_concept.hpp"
#include "adrc/plant.hpp"
#include "adrc/reference.hpp"

namespace adrc {

template <typename Controller>
class ControlLoop {
  static_assert(is_controller<Controller>, "Controller does not provide the members of adrc/controller_concept.hpp");

 public:
  using Scalar = typename Controller::Scalar;
  static constexpr int kPlantStates = 4;
  static constexpr int kControllerStates = Controller::kStates;
  static constexpr int kStates = 4 + Controller::kStates;
  using State = Eigen::Matrix<Scalar, kStates, 1>;
  using PlantState = Eigen::Matrix<Scalar, 4, 1>;
  using ControllerState = typename Controller::State;

  ControlLoop(const TwoMassPlant<Scalar>& plant, const Controller& controller, const Reference<Scalar>& reference)
      : plant_(plant), controller_(controller), reference_(reference) {}

  const TwoMassPlant<Scalar>& plant() const { return plant_; }
  const Controller& controller() const { return controller_; }
  const Reference<Scalar>& reference_signal() const { return reference_; }

  ReferenceSample<Scalar> reference(const Scalar& t) const {
    return std::visit([&](const auto& r) { return r(t); }, reference_);
  }

  /// The controller's evaluation at (t, X): u and ż.
  ControllerEval<Scalar, kControllerStates> control(const Scalar& t, const State& X) const {
    return controller_.evaluate(t, X.template tail<kControllerStates>(), Measurement<Scalar>{X(0), X(2)},
                                reference(t));
  }

  State derivative(const Scalar& t, const State& X) const {
    const auto c = control(t, X);
    State xd;
    xd.template head<4>() = plant_.derivative(PlantState(X.template head<4>()), c.u);
    xd.template tail<kControllerStates>() = c.zdot;
    return xd;
  }

  /// Times in (t0, t1) where the right-hand side is discontinuous in t; sorted, unique.
  std::vector<double> events(double t0, double t1) const {
    std::vector<double> e = std::visit([&](const auto& r) { return r.edges(t0, t1); }, reference_);
    for (double t : controller_.events(t0, t1)) e.push_back(t);
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    return e;
  }

  /// CVODE's absolute tolerances: plant positions the controller's position_tolerance() [m],
  /// velocities 100× that [m/s]; the controller's own absolute_tolerance().
  Eigen::Matrix<double, kStates, 1> absolute_tolerance() const {
    const double p = controller_.position_tolerance(), v = 100.0 * p;
    Eigen::Matrix<double, kStates, 1> a;
    a.template head<4>() << p, v, p, v;
    a.template tail<kControllerStates>() = controller_.absolute_tolerance();
    return a;
  }

  /// Throws unless the right-hand side is continuous in X (CVODE's requirement).
  void require_continuous(const char* who) const { controller_.require_continuous(who); }

  template <typename T>
  auto cast() const {
    using C = decltype(controller_.template cast<T>());
    return ControlLoop<C>(plant_.template cast<T>(), controller_.template cast<T>(), cast_reference<T>(reference_));
  }

 private:
  TwoMassPlant<Scalar> plant_;
  Controller controller_;
  Reference<Scalar> reference_;
};

}  // namespace adrc
