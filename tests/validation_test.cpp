// Every validation path: the exception type and the exact message (field, value, constraint).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "adrc/adrc.hpp"

namespace {

template <typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const adrc::invalid_argument& e) {
    return e.what();
  } catch (...) {
    return "wrong exception type";
  }
  return "no exception";
}

TEST(Validation, PlantParameters) {
  auto msg = [](auto mutate) {
    adrc::PlantParameters<double> p;
    mutate(p);
    return message_of([&] { p.validate(); });
  };
  EXPECT_EQ(msg([](auto& p) { p.m1 = 0; }),
            "PlantParameters.m1 = 0: mass m1 [kg] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.m2 = -1; }),
            "PlantParameters.m2 = -1: mass m2 [kg] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.k1 = NAN; }),
            "PlantParameters.k1 = nan: spring constant k1 [N/m] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.k2 = INFINITY; }),
            "PlantParameters.k2 = inf: spring constant k2 [N/m] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.b1 = 0; }),
            "PlantParameters.b1 = 0: damping b1 [kg/s] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.b2 = -0.1; }),
            "PlantParameters.b2 = -0.1: damping b2 [kg/s] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.ka = 0; }),
            "PlantParameters.ka = 0: amplifier constant ka [N/V] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.d = -0.001; }),
            "PlantParameters.d = -0.001: backlash length [m] must be > 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.rho = -5; }),
            "PlantParameters.rho = -5: smoothness rho [1/m] must be >= 0 and finite");
  // Constructors validate.
  adrc::PlantParameters<double> bad;
  bad.d = 0;
  EXPECT_EQ(message_of([&] { adrc::TwoMassPlant<double>{bad}; }),
            "PlantParameters.d = 0: backlash length [m] must be > 0 and finite");
  EXPECT_EQ(message_of([&] { adrc::TwoMassPlant<double>({}, bad); }),
            "PlantParameters.d = 0: backlash length [m] must be > 0 and finite");
  EXPECT_EQ(message_of([&] { adrc::TwoMassPlant<double>({}, std::nullopt, {NAN, 0.0}); }),
            "ExternalForces.f1 = nan: force on m1 [N] must be finite");
}

TEST(Validation, ControllerGains) {
  auto msg = [](auto mutate) {
    adrc::ControllerGains<double> g;
    mutate(g);
    return message_of([&] { adrc::CascadedController<double>({}, g); });
  };
  EXPECT_EQ(msg([](auto& g) { g.kp1 = -1; }),
            "ControllerGains.kp1 = -1: gain kp1 [1/s^2] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& g) { g.kd1 = NAN; }),
            "ControllerGains.kd1 = nan: gain kd1 [1/s] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& g) { g.kp2 = -2; }),
            "ControllerGains.kp2 = -2: gain kp2 [1/s^2] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& g) { g.kd2 = INFINITY; }),
            "ControllerGains.kd2 = inf: gain kd2 [1/s] must be >= 0 and finite");
}

TEST(Validation, ObserverAndSwitching) {
  auto msg = [](auto mutate) {
    adrc::SlidingModeObserverParameters<double> p;
    mutate(p);
    return message_of([&] { adrc::SlidingModeObserver<double>{p}; });
  };
  EXPECT_EQ(msg([](auto& p) { p.damping = -1; }),
            "SlidingModeObserverParameters.damping = -1: known damping a [1/s] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.l1 = -1; }),
            "SlidingModeObserverParameters.l1 = -1: linear gain l1 [1/s] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.l2 = NAN; }),
            "SlidingModeObserverParameters.l2 = nan: linear gain l2 [1/s^2] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.c = -3; }),
            "SlidingModeObserverParameters.c = -3: discontinuous gain c [m/s^2] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.lambda = -1; }),
            "SlidingModeObserverParameters.lambda = -1: super-twisting gain lambda [m^0.5/s] must be >= 0 and finite");
  EXPECT_EQ(msg([](auto& p) { p.phi = {adrc::Switching::Tanh, 0.0}; }),
            "SwitchingFunction.epsilon = 0: boundary layer [m] must be > 0 and finite");
  // The exact sign needs no ε.
  EXPECT_EQ(msg([](auto& p) { p.phi = {adrc::Switching::Sign, 0.0}; }), "no exception");
}

TEST(Validation, BacklashFilterAndPlay) {
  EXPECT_EQ(message_of([] { adrc::SmoothBacklash<double>(0.0); }),
            "SmoothBacklash.d = 0: backlash length [m] must be > 0 and finite");
  EXPECT_EQ(message_of([] { adrc::SmoothBacklash<double>(0.001, -1.0); }),
            "SmoothBacklash.rho = -1: smoothness rho [1/m] must be > 0 and finite");
  // Found by tests/fuzz/fuzz_numerics: rho·d overflowing made paper_sat return NaN.
  EXPECT_EQ(message_of([] { adrc::SmoothBacklash<double>(1e99, 2.4e295); }),
            "SmoothBacklash.rho = 2.4e+295: smoothness rho [1/m] must be such that rho*d is finite "
            "and rho*d/2 >= 1.2e-38");
  EXPECT_THROW(adrc::SmoothBacklash<double>(4e-17, 2e-305), adrc::invalid_argument);
  EXPECT_EQ(message_of([] { adrc::ButterworthLowPass2<double>({-50.0}); }),
            "ButterworthParameters.omega_c = -50: cut-off frequency omega_c [rad/s] must be > 0 and finite");
  EXPECT_EQ(message_of([] { adrc::PlayOperator<double>(NAN); }),
            "PlayOperator.d = nan: backlash length [m] must be > 0 and finite");
  EXPECT_EQ(message_of([] { adrc::PlayOperator<double>(0.001, INFINITY); }),
            "PlayOperator.initial = inf: initial output [m] must be finite");
  EXPECT_EQ(message_of([] { adrc::SineReference<double>(0.01, -1.0); }),
            "SineReference.omega = -1: angular frequency [rad/s] must be > 0 and finite");
  EXPECT_EQ(message_of([] { adrc::PulseReference<double>(0.01, 0.0); }),
            "PulseReference.period = 0: pulse period [s] must be > 0 and finite");
}

TEST(Validation, ClosedLoopValidatesEveryPart) {
  adrc::ClosedLoopConfig<double> c;
  c.observer.c3 = -10;
  EXPECT_EQ(message_of([&] { adrc::ClosedLoop<double>{c}; }),
            "SlidingModeObserverParameters.c = -10: discontinuous gain c [m/s^2] must be >= 0 and finite");
  c = {};
  c.filter.omega_c = 0;
  EXPECT_EQ(message_of([&] { adrc::ClosedLoop<double>{c}; }),
            "ButterworthParameters.omega_c = 0: cut-off frequency omega_c [rad/s] must be > 0 and finite");
  c = {};
  c.schedule.gamma_on = NAN;
  EXPECT_EQ(message_of([&] { adrc::ClosedLoop<double>{c}; }),
            "CompensationSchedule.gamma_on = nan: switch time [s] must be not NaN");
}

}  // namespace
