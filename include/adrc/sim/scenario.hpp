// adrc/sim/scenario.hpp — one closed-loop scenario as plain data, the table of its keys, and
// the paper runs as scenarios. The examples (examples/paper_run.hpp) and the adrc-sim tool
// (src/) both go through paper_scenario() and run_scenario(): one definition, not two.
//
// Keys use the paper's symbols, grouped: plant.{m1 m2 k1 k2 b1 b2 ka d rho} (nominal, what the
// controller uses), truth.{same} (the integrated plant; each defaults to plant.*),
// truth.backlash, forces.{f1 f2}, reference.{kind amplitude omega level period rise},
// gains.{kp1 kd1 kp2 kd2 u_limit}, observer.{c1..c6 lambda_e lambda_x}, filter.{omega_c order gamma_scale},
// schedule.{gamma_on psi_on}, solver.{kind switching epsilon rtol atol_scale max_step
// max_num_steps max_order ts}, sampled.{discretization plant_max_step encoder_resolution
// noise_std noise_seed u_max dac_bits delay}, simulation.{t_final output_dt divergence_limit}.
// scenario_keys() is the single table: the JSON loader, --set, --help and docs/cli.md use it.
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "adrc/sim/improved.hpp"
#include "adrc/sim/paper_runs.hpp"

namespace adrc::sim {

enum class ReferenceShape { Sine, Pulse, SmoothPulse };

inline const char* to_string(ReferenceShape k) {
  switch (k) {
    case ReferenceShape::Sine: return "sine";
    case ReferenceShape::Pulse: return "pulse";
    case ReferenceShape::SmoothPulse: return "smooth_pulse";
  }
  return "?";
}

/// r(t) as data (adrc/reference.hpp builds the signal).
struct ReferenceSpec {
  ReferenceShape kind = ReferenceShape::Sine;
  double amplitude = 0.01;  ///< sine amplitude [m]
  double omega = 1.0;       ///< sine angular frequency [rad/s]
  double level = 0.01;      ///< pulse level [m]
  double period = 10.0;     ///< pulse period [s]
  double rise = 0.5;        ///< smooth pulse transition time [s]

  Reference<double> build() const {
    switch (kind) {
      case ReferenceShape::Sine: return SineReference<double>(amplitude, omega);
      case ReferenceShape::Pulse: return PulseReference<double>(level, period);
      case ReferenceShape::SmoothPulse: return SmoothPulseReference<double>(level, period, rise);
    }
    return SineReference<double>(amplitude, omega);
  }
  ReferenceKind objective() const {
    return kind == ReferenceShape::Sine ? ReferenceKind::Tracking : ReferenceKind::Regulation;
  }
};

struct Scenario {
  std::string name = "custom";
  /// The built-in paper run the scenario starts from ("" = the library defaults): it carries the
  /// figure and the paper's claim below into a scenario file ("base").
  std::string base;
  std::string figure;           ///< the paper's figure, if any
  double paper_error = 0.0;     ///< the paper's error after compensation [m], 0 if none
  std::string paper_claim;
  PlantParameters<double> plant{};
  std::map<std::string, double> truth;  ///< true-plant values that differ from plant.*
  ExternalForces<double> forces{};
  ReferenceSpec reference{};
  ControllerGains<double> gains{};
  ObserverGains<double> observer{};
  ButterworthParameters<double> filter{};
  double gamma_scale = 1.0;  ///< α of α·Γ̃ in (35) (adrc/paper_adrc.hpp)
  CompensationSchedule schedule{};
  SolverSettings solver{};
  SimulationOptions simulation{};
  ControllerSpec controller{};  ///< which controller closes the loop, and its parameters
  /// Keys set explicitly (by a scenario file or --set; see assign()): each must apply to the
  /// solver the scenario runs with, or validate() rejects it rather than ignore it.
  std::set<std::string> given;

  PlantParameters<double> true_plant() const {
    PlantParameters<double> t = plant;
    for (const auto& [k, v] : truth) *field(t, k) = v;
    return t;
  }
  static double* field(PlantParameters<double>& p, const std::string& k) {
    if (k == "m1") return &p.m1;
    if (k == "m2") return &p.m2;
    if (k == "k1") return &p.k1;
    if (k == "k2") return &p.k2;
    if (k == "b1") return &p.b1;
    if (k == "b2") return &p.b2;
    if (k == "ka") return &p.ka;
    if (k == "d") return &p.d;
    if (k == "rho") return &p.rho;
    throw adrc::invalid_argument("no plant parameter '" + k + "'");
  }

  ClosedLoopConfig<double> config() const {
    ClosedLoopConfig<double> c;
    c.nominal = plant;
    if (!truth.empty()) c.truth = true_plant();
    c.forces = forces;
    c.gains = gains;
    c.observer = observer;
    c.filter = filter;
    c.gamma_scale = gamma_scale;
    c.phi = solver.phi;
    c.schedule = schedule;
    c.reference = reference.build();
    return c;
  }
  PaperRun meta() const {
    return {name, reference.objective(), plant.d, figure, paper_error, paper_claim,
            solver.kind == SolverKind::Sampled};
  }
  /// Validates everything a run needs; throws adrc::invalid_argument naming struct and field.
  void validate() const {
    const ClosedLoop<double> loop(config());  // plant, truth, gains, observers, filter, reference
    gains.validate();
    controller.validate();
    simulation.validate();
    solver.cvode.validate();
    solver.phi.validate();
    if (solver.kind == SolverKind::Cvode && solver.phi.kind == Switching::Sign)
      detail::fail("Scenario", "solver.switching", 0.0, "switching function (0 = sign)",
                   "tanh or boundary_layer with the cvode solver");
    if (solver.kind == SolverKind::Euler)
      detail::require_positive("Scenario", "solver.ts", solver.euler_ts, "Euler step [s]");
    if (solver.kind == SolverKind::Sampled) solver.sampled.validate();
    if (reference.kind == ReferenceShape::Sine && reference.omega * simulation.output_dt > 1.0)
      throw adrc::invalid_argument(
          "reference.omega = " + detail::format_value(reference.omega) + " rad/s with simulation.output_dt = " +
          detail::format_value(simulation.output_dt) + " s: the output grid cannot show the reference "
          "(omega*output_dt = " + detail::format_value(reference.omega * simulation.output_dt) +
          " > 1, fewer than 6.3 samples per period); lower omega or output_dt");
    require_given_keys_apply();
  }

  /// Throws adrc::invalid_argument for the first key in `given` that the scenario's solver
  /// would ignore, naming the key, the solver and what to do (defined after scenario_keys()).
  void require_given_keys_apply() const;
};

/// The paper run `run` as a scenario, with its default solver (CVODE, or the experiment
/// emulation for the _exp runs).
inline Scenario paper_scenario(const PaperRun& run) {
  Scenario s;
  s.name = run.name;
  s.base = run.name;
  s.figure = run.figure;
  s.paper_error = run.paper_error;
  s.paper_claim = run.paper_claim;
  s.solver = default_settings(run);
  const ClosedLoopConfig<double> c = paper_config(run, s.solver);
  s.plant = c.nominal;
  if (c.truth) {
    const PlantParameters<double>& t = *c.truth;
    const double tv[9] = {t.m1, t.m2, t.k1, t.k2, t.b1, t.b2, t.ka, t.d, t.rho};
    const double nv[9] = {s.plant.m1, s.plant.m2, s.plant.k1, s.plant.k2, s.plant.b1,
                          s.plant.b2, s.plant.ka, s.plant.d, s.plant.rho};
    const char* names[9] = {"m1", "m2", "k1", "k2", "b1", "b2", "ka", "d", "rho"};
    for (int i = 0; i < 9; ++i)
      if (tv[i] != nv[i]) s.truth[names[i]] = tv[i];
  }
  s.forces = c.forces;
  s.gains = c.gains;
  s.observer = c.observer;
  s.filter = c.filter;
  s.gamma_scale = c.gamma_scale;
  s.schedule = c.schedule;
  s.reference.kind = run.kind == ReferenceKind::Tracking ? ReferenceShape::Sine : ReferenceShape::Pulse;
  return s;
}

inline Scenario paper_scenario(const std::string& name) { return paper_scenario(paper_run(name)); }

/// The paper run `run` with the improved controller (adrc/sim/improved.hpp), named
/// "<run>_improved".
inline Scenario improved_scenario(const PaperRun& run) {
  Scenario s = paper_scenario(run);
  s.name = run.name + "_improved";
  apply_improved(s.controller, s.gains, s.observer);
  apply_improved_switching(s.solver);
  return s;
}

/// A built-in scenario by name: a paper run, or "<paper run>_improved".
inline Scenario named_scenario(const std::string& name) {
  const std::string suffix = "_improved";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    return improved_scenario(paper_run(name.substr(0, name.size() - suffix.size())));
  return paper_scenario(paper_run(name));
}

template <int = 0>  // instantiated only where called: a header-only cost otherwise paid by every includer
RunResult run_scenario(const Scenario& s, const RunOutput& out) {
  s.validate();
  return run_config(s.meta(), s.config(), s.controller, s.solver, s.simulation, out);
}

template <int = 0>  // instantiated only where called: a header-only cost otherwise paid by every includer
RunResult run_scenario(const Scenario& s, const RunProgress& progress = {}) {
  RunOutput out;
  out.progress = progress;
  return run_scenario(s, out);
}

// --- the key table ----------------------------------------------------------------------------

using ScenarioValue = std::variant<double, long, bool, std::string>;

struct ScenarioKey {
  enum class Type { Number, Integer, Boolean, Choice };
  enum class Constraint { Positive, NonNegative, Finite, None };
  std::string key;    ///< "plant.m1"
  Type type;
  std::string unit;   ///< "kg", "" for none
  std::string help;
  Constraint constraint = Constraint::None;
  std::vector<std::string> choices;  ///< Type::Choice
  std::function<std::optional<ScenarioValue>(const Scenario&)> get;  ///< nullopt: not set
  std::function<void(Scenario&, const ScenarioValue&)> set;
  long int_min = 0, int_max = 0;  ///< Type::Integer: allowed range
  /// When the key has an effect; empty: always. applies_to says when, in words ("solver.kind =
  /// sampled"), for errors, --list-keys and docs/cli.md.
  std::function<bool(const Scenario&)> applies{};
  std::string applies_to{};

  std::string type_name() const {
    switch (type) {
      case Type::Number: return "number";
      case Type::Integer: return "integer";
      case Type::Boolean: return "boolean";
      case Type::Choice: {
        std::string c;
        for (const auto& x : choices) c += (c.empty() ? "" : "|") + x;
        return c;
      }
    }
    return "?";
  }
  std::string constraint_text() const {
    switch (constraint) {
      case Constraint::Positive: return "> 0 and finite";
      case Constraint::NonNegative: return ">= 0 and finite";
      case Constraint::Finite: return "finite";
      case Constraint::None: break;
    }
    if (type == Type::Choice) return "one of " + type_name();
    if (type == Type::Integer) return std::to_string(int_min) + ".." + std::to_string(int_max);
    return "";
  }
  /// Throws adrc::invalid_argument "key = value: help [unit] must be constraint".
  void check(const ScenarioValue& v) const {
    if (type == Type::Integer) {
      const long x = std::get<long>(v);
      if (x < int_min || x > int_max)
        throw adrc::invalid_argument(key + " = " + std::to_string(x) + ": " + help + " must be in " +
                                     std::to_string(int_min) + ".." + std::to_string(int_max));
      return;
    }
    if (type != Type::Number) return;
    const double x = std::get<double>(v);
    const bool ok = constraint == Constraint::Positive      ? std::isfinite(x) && x > 0
                    : constraint == Constraint::NonNegative ? std::isfinite(x) && x >= 0
                    : constraint == Constraint::Finite      ? std::isfinite(x)
                                                            : true;
    if (!ok)
      throw adrc::invalid_argument(key + " = " + detail::format_value(x) + ": " + help +
                                   (unit.empty() ? "" : " [" + unit + "]") + " must be " +
                                   constraint_text());
  }
};

namespace detail_scenario {

using K = ScenarioKey;

inline K number(std::string key, std::string unit, std::string help, K::Constraint c,
                std::function<double&(Scenario&)> ref) {
  K k{std::move(key), K::Type::Number, std::move(unit), std::move(help), c, {}, {}, {}};
  k.get = [ref](const Scenario& s) -> std::optional<ScenarioValue> {
    return ref(const_cast<Scenario&>(s));
  };
  k.set = [ref](Scenario& s, const ScenarioValue& v) { ref(s) = std::get<double>(v); };
  return k;
}

inline K boolean(std::string key, std::string help, std::function<bool&(Scenario&)> ref) {
  K k{std::move(key), K::Type::Boolean, "", std::move(help), K::Constraint::None, {}, {}, {}};
  k.get = [ref](const Scenario& s) -> std::optional<ScenarioValue> {
    return ref(const_cast<Scenario&>(s));
  };
  k.set = [ref](Scenario& s, const ScenarioValue& v) { ref(s) = std::get<bool>(v); };
  return k;
}

inline K integer(std::string key, std::string unit, std::string help, long lo, long hi,
                 std::function<long(const Scenario&)> get, std::function<void(Scenario&, long)> set) {
  K k{std::move(key), K::Type::Integer, std::move(unit), std::move(help), K::Constraint::None, {}, {}, {}};
  k.int_min = lo;
  k.int_max = hi;
  k.get = [get](const Scenario& s) -> std::optional<ScenarioValue> { return get(s); };
  k.set = [set](Scenario& s, const ScenarioValue& v) { set(s, std::get<long>(v)); };
  return k;
}

template <typename E>
K choice(std::string key, std::string help, std::vector<std::pair<std::string, E>> options,
         std::function<E&(Scenario&)> ref) {
  K k{std::move(key), K::Type::Choice, "", std::move(help), K::Constraint::None, {}, {}, {}};
  for (const auto& o : options) k.choices.push_back(o.first);
  k.get = [ref, options](const Scenario& s) -> std::optional<ScenarioValue> {
    const E e = ref(const_cast<Scenario&>(s));
    for (const auto& o : options)
      if (o.second == e) return ScenarioValue(o.first);
    return std::nullopt;
  };
  k.set = [ref, options](Scenario& s, const ScenarioValue& v) {
    for (const auto& o : options)
      if (o.first == std::get<std::string>(v)) ref(s) = o.second;
  };
  return k;
}

/// k, with effect only for the listed solvers.
inline K only_for(K k, std::vector<SolverKind> kinds, std::string when) {
  k.applies = [kinds](const Scenario& s) {
    return std::find(kinds.begin(), kinds.end(), s.solver.kind) != kinds.end();
  };
  k.applies_to = std::move(when);
  return k;
}

}  // namespace detail_scenario

/// Every scenario key, in the order of docs/cli.md. A function template only so that the
/// project's build compiles its several hundred accessor lambdas once (src/runs.cpp,
/// ADRC_EXTERN_RUNS below) instead of in every tool and test that reads scenarios.
template <int = 0>
const std::vector<ScenarioKey>& scenario_keys() {
  using namespace detail_scenario;
  using C = ScenarioKey::Constraint;
  static const std::vector<ScenarioKey> keys = [] {
    std::vector<ScenarioKey> v;
    struct P {
      const char* name;
      const char* unit;
      const char* help;
      C c;
    };
    const P plant[9] = {{"m1", "kg", "mass m1", C::Positive},
                        {"m2", "kg", "mass m2", C::Positive},
                        {"k1", "N/m", "spring constant k1", C::Positive},
                        {"k2", "N/m", "spring constant k2", C::Positive},
                        {"b1", "kg/s", "damping b1", C::Positive},
                        {"b2", "kg/s", "damping b2", C::Positive},
                        {"ka", "N/V", "amplifier constant ka", C::Positive},
                        {"d", "m", "backlash length d", C::Positive},
                        {"rho", "1/m", "smoothness rho of eq. (4); 0 selects 10/d", C::NonNegative}};
    for (const P& p : plant) {
      const std::string n = p.name;
      v.push_back(number("plant." + n, p.unit, std::string("nominal ") + p.help, p.c,
                         [n](Scenario& s) -> double& { return *Scenario::field(s.plant, n); }));
    }
    for (const P& p : plant) {
      const std::string n = p.name;
      ScenarioKey k{"truth." + n, ScenarioKey::Type::Number, p.unit,
                    std::string("true ") + p.help + " (default: plant." + n + ")", p.c, {}, {}, {}};
      k.get = [n](const Scenario& s) -> std::optional<ScenarioValue> {
        const auto it = s.truth.find(n);
        if (it == s.truth.end()) return std::nullopt;
        return it->second;
      };
      k.set = [n](Scenario& s, const ScenarioValue& x) { s.truth[n] = std::get<double>(x); };
      v.push_back(k);
    }
    v.push_back(only_for(choice<BacklashModel>(
        "truth.backlash", "true backlash model (sampled solver only; the controller always uses (4))",
        {{"smooth", BacklashModel::Smooth}, {"dead_zone", BacklashModel::DeadZone}, {"play", BacklashModel::Play}},
        [](Scenario& s) -> BacklashModel& { return s.solver.sampled.backlash; }), {SolverKind::Sampled}, "solver.kind = sampled (cvode and euler integrate the smooth model (4))"));
    v.push_back(number("forces.f1", "N", "constant external force on m1", C::Finite,
                       [](Scenario& s) -> double& { return s.forces.f1; }));
    v.push_back(number("forces.f2", "N", "constant external force on m2", C::Finite,
                       [](Scenario& s) -> double& { return s.forces.f2; }));
    v.push_back(choice<ReferenceShape>(
        "reference.kind", "reference r(t)",
        {{"sine", ReferenceShape::Sine}, {"pulse", ReferenceShape::Pulse}, {"smooth_pulse", ReferenceShape::SmoothPulse}},
        [](Scenario& s) -> ReferenceShape& { return s.reference.kind; }));
    v.push_back(number("reference.amplitude", "m", "sine amplitude", C::Finite,
                       [](Scenario& s) -> double& { return s.reference.amplitude; }));
    v.push_back(number("reference.omega", "rad/s", "sine angular frequency", C::Positive,
                       [](Scenario& s) -> double& { return s.reference.omega; }));
    v.push_back(number("reference.level", "m", "pulse level", C::Finite,
                       [](Scenario& s) -> double& { return s.reference.level; }));
    v.push_back(number("reference.period", "s", "pulse period", C::Positive,
                       [](Scenario& s) -> double& { return s.reference.period; }));
    v.push_back(number("reference.rise", "s", "smooth pulse transition time", C::Positive,
                       [](Scenario& s) -> double& { return s.reference.rise; }));
    v.push_back(number("gains.kp1", "1/s^2", "outer gain kp1 of (35)", C::NonNegative,
                       [](Scenario& s) -> double& { return s.gains.kp1; }));
    v.push_back(number("gains.kd1", "1/s", "outer gain kd1 of (35)", C::NonNegative,
                       [](Scenario& s) -> double& { return s.gains.kd1; }));
    v.push_back(number("gains.kp2", "1/s^2", "inner gain kp2 of (36)", C::NonNegative,
                       [](Scenario& s) -> double& { return s.gains.kp2; }));
    v.push_back(number("gains.kd2", "1/s", "inner gain kd2 of (36)", C::NonNegative,
                       [](Scenario& s) -> double& { return s.gains.kd2; }));
    v.push_back(number("gains.u_limit", "V",
                       "commanded-voltage limit of (36) (u clamped, observer (27) fed the clamped u; 0 = none)",
                       C::NonNegative, [](Scenario& s) -> double& { return s.gains.u_limit; }));
    const P obs[8] = {{"c1", "1/s", "observer (27) gain c1", C::NonNegative},
                      {"c2", "1/s^2", "observer (27) gain c2", C::NonNegative},
                      {"c3", "m/s^2", "observer (27) switching gain c3", C::NonNegative},
                      {"c4", "1/s", "observer (28) gain c4", C::NonNegative},
                      {"c5", "1/s^2", "observer (28) gain c5", C::NonNegative},
                      {"c6", "m/s^2", "observer (28) switching gain c6", C::NonNegative},
                      {"lambda_e", "m^0.5/s", "super-twisting gain of (27); paper 0", C::NonNegative},
                      {"lambda_x", "m^0.5/s", "super-twisting gain of (28); paper 0", C::NonNegative}};
    for (const P& p : obs) {
      const std::string n = p.name;
      v.push_back(number("observer." + n, p.unit, p.help, p.c, [n](Scenario& s) -> double& {
        auto& g = s.observer;
        double* f[8] = {&g.c1, &g.c2, &g.c3, &g.c4, &g.c5, &g.c6, &g.lambda_e, &g.lambda_x};
        const char* names[8] = {"c1", "c2", "c3", "c4", "c5", "c6", "lambda_e", "lambda_x"};
        int i = 0;
        while (n != names[i]) ++i;
        return *f[i];
      }));
    }
    v.push_back(number("filter.omega_c", "rad/s", "Butterworth cut-off omega_c of (34)", C::Positive,
                       [](Scenario& s) -> double& { return s.filter.omega_c; }));
    v.push_back(integer("filter.order", "", "order of both filters (34): 2 = the paper's Butterworth, 1 = first-order omega_c/(s + omega_c)", 1, 2,
                        [](const Scenario& s) { return long(s.filter.order); },
                        [](Scenario& s, long x) { s.filter.order = static_cast<int>(x); }));
    v.push_back(number("filter.gamma_scale", "-",
                       "alpha: (35) feeds forward alpha*Gamma_hat, in [0, 1] (1 = the paper; the Gamma_hat filter's input is scaled)",
                       C::NonNegative, [](Scenario& s) -> double& { return s.gamma_scale; }));
    v.push_back(number("schedule.gamma_on", "s", "time Gamma~ compensation switches on", C::Finite,
                       [](Scenario& s) -> double& { return s.schedule.gamma_on; }));
    v.push_back(number("schedule.psi_on", "s", "time Psi~ compensation switches on", C::Finite,
                       [](Scenario& s) -> double& { return s.schedule.psi_on; }));
    v.push_back(choice<SolverKind>(
        "solver.kind", "cvode (BDF, regularized observers), euler (explicit, fixed step) or sampled (experiment emulation)",
        {{"cvode", SolverKind::Cvode}, {"euler", SolverKind::Euler}, {"sampled", SolverKind::Sampled}},
        [](Scenario& s) -> SolverKind& { return s.solver.kind; }));
    v.push_back(choice<Switching>(
        "solver.switching", "observers' switching function (cvode needs tanh or boundary_layer)",
        {{"sign", Switching::Sign}, {"tanh", Switching::Tanh}, {"boundary_layer", Switching::BoundaryLayer}},
        [](Scenario& s) -> Switching& { return s.solver.phi.kind; }));
    {
      ScenarioKey k = number("solver.epsilon", "m", "boundary layer of tanh/boundary_layer", C::NonNegative,
                             [](Scenario& s) -> double& { return s.solver.phi.epsilon; });
      k.applies = [](const Scenario& s) { return s.solver.phi.kind != Switching::Sign; };
      k.applies_to = "solver.switching = tanh or boundary_layer";
      v.push_back(k);
    }
    v.push_back(only_for(number("solver.rtol", "", "CVODE relative tolerance", C::Positive,
                       [](Scenario& s) -> double& { return s.solver.cvode.rtol; }), {SolverKind::Cvode}, "solver.kind = cvode"));
    v.push_back(only_for(number("solver.atol_scale", "", "CVODE absolute tolerance scale", C::Positive,
                       [](Scenario& s) -> double& { return s.solver.cvode.atol_scale; }), {SolverKind::Cvode}, "solver.kind = cvode"));
    v.push_back(only_for(number("solver.max_step", "s", "CVODE largest step, 0 = no limit", C::NonNegative,
                       [](Scenario& s) -> double& { return s.solver.cvode.max_step; }), {SolverKind::Cvode}, "solver.kind = cvode"));
    v.push_back(only_for(integer("solver.max_num_steps", "", "CVODE step limit between stops", 1, 1'000'000'000'000L,
                        [](const Scenario& s) { return s.solver.cvode.max_num_steps; },
                        [](Scenario& s, long x) { s.solver.cvode.max_num_steps = x; }), {SolverKind::Cvode}, "solver.kind = cvode"));
    v.push_back(only_for(integer("solver.max_err_test_fails", "", "CVODE error-test failures allowed per step", 1, 1000,
                        [](const Scenario& s) { return long(s.solver.cvode.max_err_test_fails); },
                        [](Scenario& s, long x) { s.solver.cvode.max_err_test_fails = static_cast<int>(x); }), {SolverKind::Cvode}, "solver.kind = cvode"));
    v.push_back(only_for(integer("solver.max_order", "", "CVODE BDF order limit", 1, 5,
                        [](const Scenario& s) { return long(s.solver.cvode.max_order); },
                        [](Scenario& s, long x) { s.solver.cvode.max_order = static_cast<int>(x); }), {SolverKind::Cvode}, "solver.kind = cvode"));
    {
      ScenarioKey k = number("solver.ts", "s", "step of euler and sample time of sampled", C::Positive,
                             [](Scenario& s) -> double& { return s.solver.euler_ts; });
      k.get = [](const Scenario& s) -> std::optional<ScenarioValue> {
        return s.solver.kind == SolverKind::Sampled ? s.solver.sampled.ts : s.solver.euler_ts;
      };
      k.set = [](Scenario& s, const ScenarioValue& x) {
        s.solver.euler_ts = s.solver.sampled.ts = std::get<double>(x);
      };
      v.push_back(only_for(k, {SolverKind::Euler, SolverKind::Sampled}, "solver.kind = euler or sampled"));
    }
    v.push_back(only_for(choice<SampledDiscretization>(
        "sampled.discretization",
        "euler: all explicit; zoh_filters: filters by ZOH; implicit: observers by backward Euler with the set-valued sign and the super-twisting term (closed form), filters by ZOH",
        {{"euler", SampledDiscretization::Euler}, {"zoh_filters", SampledDiscretization::ZohFilters},
         {"implicit", SampledDiscretization::Implicit}},
        [](Scenario& s) -> SampledDiscretization& { return s.solver.sampled.discretization; }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(number("sampled.plant_max_step", "s", "largest RK4 substep of the plant", C::Positive,
                       [](Scenario& s) -> double& { return s.solver.sampled.plant_max_step; }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(number("sampled.encoder_resolution", "m", "encoder resolution on x1, x3; 0 = off", C::NonNegative,
                       [](Scenario& s) -> double& { return s.solver.sampled.sensors.encoder_resolution; }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(number("sampled.noise_std", "m", "measurement noise standard deviation", C::NonNegative,
                       [](Scenario& s) -> double& { return s.solver.sampled.sensors.noise_std; }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(integer("sampled.noise_seed", "", "seed of the noise stream", 0, 1'000'000'000'000'000L,
                        [](const Scenario& s) { return static_cast<long>(s.solver.sampled.sensors.noise_seed); },
                        [](Scenario& s, long x) { s.solver.sampled.sensors.noise_seed = static_cast<std::uint64_t>(x); }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(number("sampled.u_max", "V", "amplifier limit; 0 = none", C::NonNegative,
                       [](Scenario& s) -> double& { return s.solver.sampled.actuator.u_max; }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(integer("sampled.dac_bits", "bit", "DAC resolution over [-u_max, u_max]; 0 = off", 0, 32,
                        [](const Scenario& s) { return long(s.solver.sampled.actuator.dac_bits); },
                        [](Scenario& s, long x) { s.solver.sampled.actuator.dac_bits = static_cast<int>(x); }), {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(only_for(boolean("sampled.delay", "one-sample computation delay",
                                 [](Scenario& s) -> bool& { return s.solver.sampled.actuator.one_sample_delay; }),
                         {SolverKind::Sampled}, "solver.kind = sampled"));
    v.push_back(choice<ControllerKind>(
        "controller.kind", "paper_adrc (observers (27)/(28), filters (34), cascade (35)/(36)), ladrc (cascaded linear ADRC), pid (cascaded PID: PID on x3, PD on x1), backlash_inverse (the cascade without Gamma_hat plus a smooth backlash inverse on x1r), play_inverse (the improved design: the cascade with a hysteresis-aware inverse on a play model of x3 - x1 instead of Gamma_hat) or ladrc_play_inverse (LADRC with the same play model and inverse, its outer ESO fed x3 - p_hat, from the Gamma_hat time)",
        {{"paper_adrc", ControllerKind::PaperAdrc}, {"ladrc", ControllerKind::Ladrc}, {"pid", ControllerKind::Pid},
         {"backlash_inverse", ControllerKind::BacklashInverse}, {"play_inverse", ControllerKind::PlayInverse},
         {"ladrc_play_inverse", ControllerKind::LadrcPlayInverse}},
        [](Scenario& s) -> ControllerKind& { return s.controller.kind; }));
    {
      const std::pair<const char*, const char*> ladrc[4] = {
          {"omega_c", "LADRC outer controller bandwidth"}, {"omega_o", "LADRC outer ESO bandwidth (>= omega_c)"},
          {"omega_ci", "LADRC inner controller bandwidth"}, {"omega_oi", "LADRC inner ESO bandwidth (>= omega_ci)"}};
      for (const auto& [n, help] : ladrc) {
        const std::string name = n;
        ScenarioKey k = number("ladrc." + name, "rad/s", help, C::Positive, [name](Scenario& s) -> double& {
          auto& l = s.controller.ladrc;
          return name == "omega_c" ? l.omega_c : name == "omega_o" ? l.omega_o : name == "omega_ci" ? l.omega_ci : l.omega_oi;
        });
        k.applies = [](const Scenario& s) { return is_ladrc(s.controller.kind); };
        k.applies_to = "controller.kind = ladrc or ladrc_play_inverse";
        v.push_back(k);
      }
    }
    {
      ScenarioKey k = number("ladrc.u_limit", "V", "actuator limit known to LADRC: u clamped, ESO fed the clamped u; 0 = none",
                             C::NonNegative, [](Scenario& s) -> double& { return s.controller.ladrc.u_limit; });
      k.applies = [](const Scenario& s) { return is_ladrc(s.controller.kind); };
      k.applies_to = "controller.kind = ladrc or ladrc_play_inverse";
      v.push_back(k);
    }
    {
      auto pid_key = [&](ScenarioKey k) {
        k.applies = [](const Scenario& s) { return s.controller.kind == ControllerKind::Pid; };
        k.applies_to = "controller.kind = pid";
        v.push_back(k);
      };
      pid_key(number("pid.omega_c", "rad/s", "PID outer stage's triple pole (pole-placement rule)", C::Positive,
                     [](Scenario& s) -> double& { return s.controller.pid.omega_c; }));
      pid_key(number("pid.omega_ci", "rad/s", "PD inner stage's double pole (pole-placement rule)", C::Positive,
                     [](Scenario& s) -> double& { return s.controller.pid.omega_ci; }));
      pid_key(number("pid.n_filter", "-", "derivative-filter pole N*omega of each stage, N >= 1", C::Positive,
                     [](Scenario& s) -> double& { return s.controller.pid.n_filter; }));
      pid_key(number("pid.u_limit", "V", "actuator limit known to the PID: u clamped, back-calculation anti-windup; 0 = none",
                     C::NonNegative, [](Scenario& s) -> double& { return s.controller.pid.u_limit; }));
    }
    {
      ScenarioKey k = number("backlash_inverse.width_ratio", "-", "smoothing width w/d of the backlash inverse (rule 0.1)",
                             C::Positive, [](Scenario& s) -> double& { return s.controller.inverse_width_ratio; });
      k.applies = [](const Scenario& s) { return s.controller.kind == ControllerKind::BacklashInverse; };
      k.applies_to = "controller.kind = backlash_inverse";
      v.push_back(k);
    }
    {
      auto play_key = [&](ScenarioKey k) {
        k.applies = [](const Scenario& s) { return s.controller.kind == ControllerKind::PlayInverse; };
        k.applies_to = "controller.kind = play_inverse";
        v.push_back(k);
      };
      // The play model's and the inverse's own keys, which LADRC with the inverse reads too.
      auto inverse_key = [&](ScenarioKey k) {
        k.applies = [](const Scenario& s) {
          return s.controller.kind == ControllerKind::PlayInverse || s.controller.kind == ControllerKind::LadrcPlayInverse;
        };
        k.applies_to = "controller.kind = play_inverse or ladrc_play_inverse";
        v.push_back(k);
      };
      inverse_key(number("play_inverse.width_ratio", "-", "smoothing width w/d of the hysteresis-aware inverse (rule 0.1)",
                      C::Positive, [](Scenario& s) -> double& { return s.controller.play_inverse.width_ratio; }));
      inverse_key(number("play_inverse.kappa", "1/s", "relaxation rate of the continuous play model of x3 - x1 (sampled: exact operator)",
                      C::Positive, [](Scenario& s) -> double& { return s.controller.play_inverse.kappa; }));
      inverse_key(number("play_inverse.gap_scale", "-", "the controller's gap model is gap_scale*d (play model, inverse amplitude and width); 1 = the nominal gap",
                      C::Positive, [](Scenario& s) -> double& { return s.controller.play_inverse.gap_scale; }));
      play_key(boolean("play_inverse.spring_model",
                       "feed the play model's spring-2 force -k2/m1*clamp(x3 - x1 - p_hat) forward with Psi_hat (from psi_on), and into observer (27)",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.spring_model; }));
      play_key(boolean("play_inverse.gamma_residual",
                       "observer (28) takes in the play model's k2/m2*clamp(x3 - x1 - p_hat) and its Gamma_hat (the rest) enters (35) from psi_on",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.gamma_residual; }));
      play_key(boolean("play_inverse.residual_at_rest",
                       "with gamma_residual: the rest enters (35) only while the reference is at rest (r' = r'' = 0); false = from psi_on always",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.residual_at_rest; }));
      play_key(boolean("play_inverse.residual_with_inverse",
                       "with gamma_residual: the rest enters (35) from gamma_on, with the inverse (the Gamma_hat stage), instead of from psi_on; false = from psi_on",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.residual_with_inverse; }));
      play_key(number("play_inverse.residual_filter_ratio", "-", "with gamma_residual: the Gamma_hat filter's cut-off over omega_c (rule 0.1); 1 = the Psi_hat filter's",
                      C::Positive, [](Scenario& s) -> double& { return s.controller.play_inverse.residual_filter_ratio; }));
      play_key(number("play_inverse.outer_gap_ref", "m", "gains.kp1 and gains.kd1 are the outer gains at this gap; the controller uses kp1*ref/d and kd1*sqrt(ref/d) at its nominal gap d (crossing-time scaling); 0 = off",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.outer_gap_ref; }));
      play_key(number("play_inverse.deflection_limit", "m", "bound L on the outer loop's deflection demand |x1r0 - x3| before the inverse (nested saturation; rule 5e-3 when on); 0 = none",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.deflection_limit; }));
      play_key(number("play_inverse.crossing_accel", "m/s^2", "the inverse's shift across the gap is slew-limited to the mean speed sqrt(a*gap_scale*d)/2 of a crossing at this acceleration (design 18; rule 3.6 when on); 0 = off",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.crossing_accel; }));
      play_key(number("play_inverse.crossing_time", "s", "with crossing_accel: the slew-limited shift's time constant for small differences (rule 0.01); sampled runs need solver.ts <= it",
                      C::Positive, [](Scenario& s) -> double& { return s.controller.play_inverse.crossing_time; }));
      play_key(number("play_inverse.gap_rate", "1/s", "adaptation rate of the online gap estimate from q = m2/k2*Gamma_hat + b2/k2*x4_hat; 0 = off (rule 1)",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.gap_rate; }));
      play_key(number("play_inverse.gap_bound", "-", "the gap estimate stays within (1 +- bound)*gap_scale*d (about d with gap_bound_nominal), in (0, 1) (rule 0.2)",
                      C::Positive, [](Scenario& s) -> double& { return s.controller.play_inverse.gap_bound; }));
      play_key(number("play_inverse.gap_filter", "1/s", "with gap_rate: the gap estimate reads the deflection filter q = F[dx + m2/k2*x3'' + b2/k2*x3'] of this bandwidth instead of Gamma_hat, and learns the upper envelope of |q| from (1 - gap_bound)*gap_scale*d (rule 50); needs crossing_accel > 0; 0 = off",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.gap_filter; }));
      play_key(number("play_inverse.gap_gate", "-", "with gap_filter: the gap estimate's envelope rises with the weight max(0, 1 - (p_f/(gap_gate*h))^2) of the filtered force deflection p_f = F[dx] - q, so that a parameter error times a large force does not bias it (rule 0.1); needs gap_filter > 0; 0 = off",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.gap_gate; }));
      play_key(boolean("play_inverse.gap_gate_split",
                       "with gap_gate: the gate reads the inertial and damping parts m2/k2*F[x3''] and b2/k2*F[x3'] separately, weight max(0, 1 - (inertial^2 + damping^2)/(gap_gate*h)^2), instead of their sum p_f; false = p_f",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.gap_gate_split; }));
      play_key(boolean("play_inverse.gap_bound_nominal",
                       "with gap_filter: the gap estimate starts at (1 - gap_bound)*d and is capped at (1 + gap_bound)*d about the nominal gap d instead of gap_scale*d; false = about gap_scale*d",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.gap_bound_nominal; }));
      play_key(number("play_inverse.rest_hold", "m", "while the reference is at rest (r' = r'' = 0) and the inverse is on, the outer demand beyond the held deflection is gated off when m2's predicted rest error |x3 + m2/b2*x4_hat - r| is within this band and fully on beyond twice it (design 25; rule 2e-5 when on); 0 = off",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.rest_hold; }));
      play_key(boolean("play_inverse.rest_point",
                       "while the reference is at rest (r' = r'' = 0) and the inverse is on, (35) uses kp1 = (b2*kd1 - k2)/m2 (nominal), so that its deflection demand is b2/k2*kd1*(e1 + m2/b2*x4_hat) and keeps its sign (design 26); false = gains.kp1",
                       [](Scenario& s) -> bool& { return s.controller.play_inverse.rest_point; }));
      play_key(number("play_inverse.side_hysteresis", "-", "while the reference is at rest, the inverse's argument gains theta*s/h, theta = side_hysteresis*w, s the slew-limited shift: a Schmitt trigger that holds the side of the gap (design 27; rule 4 when on); needs crossing_accel > 0; 0 = off",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.side_hysteresis; }));
      play_key(number("play_inverse.gap_until", "s", "the gap estimate adapts before this time and is held after it; 0 = always adapts",
                      C::NonNegative, [](Scenario& s) -> double& { return s.controller.play_inverse.gap_until; }));
    }
    // The paper controller's own parameters (which the backlash inverses share) have no effect
    // on LADRC or the PID; the play inverse never feeds Γ̃ forward.
    for (ScenarioKey& k : v) {
      const bool paper_only = k.key.rfind("gains.", 0) == 0 || k.key.rfind("observer.", 0) == 0 ||
                              k.key.rfind("filter.", 0) == 0 || k.key == "solver.switching" ||
                              k.key == "solver.epsilon" || k.key == "sampled.discretization";
      if (!paper_only) continue;
      const bool not_play = k.key == "filter.gamma_scale";
      auto before = k.applies;
      k.applies = [before, not_play](const Scenario& s) {
        return has_paper_cascade(s.controller.kind) &&
               !(not_play && s.controller.kind == ControllerKind::PlayInverse) && (!before || before(s));
      };
      k.applies_to = std::string(not_play ? "controller.kind = paper_adrc or backlash_inverse"
                                          : "controller.kind = paper_adrc, backlash_inverse or play_inverse") +
                     (k.applies_to.empty() ? std::string() : ", " + k.applies_to);
    }
    v.push_back(number("simulation.t_final", "s", "horizon", C::Positive,
                       [](Scenario& s) -> double& { return s.simulation.t_final; }));
    v.push_back(number("simulation.output_dt", "s", "output step (<= t_final)", C::Positive,
                       [](Scenario& s) -> double& { return s.simulation.output_dt; }));
    v.push_back(number("simulation.divergence_limit", "m, m/s", "bound on |plant state|", C::Positive,
                       [](Scenario& s) -> double& { return s.simulation.divergence_limit; }));
    return v;
  }();
  return keys;
}
#ifdef ADRC_EXTERN_RUNS
extern template const std::vector<ScenarioKey>& scenario_keys<0>();
#endif

inline const ScenarioKey* find_scenario_key(const std::string& key) {
  for (const auto& k : scenario_keys())
    if (k.key == key) return &k;
  return nullptr;
}

/// Sets key k to v (already type-checked) and records it in s.given.
inline void assign(Scenario& s, const ScenarioKey& k, const ScenarioValue& v) {
  k.set(s, v);
  s.given.insert(k.key);
}

/// Whether key k has an effect in scenario s.
inline bool key_applies(const ScenarioKey& k, const Scenario& s) { return !k.applies || k.applies(s); }

inline void Scenario::require_given_keys_apply() const {
  for (const std::string& name : given) {
    const ScenarioKey* k = find_scenario_key(name);
    if (!k || key_applies(*k, *this)) continue;
    const std::string solver_text = std::string("solver.kind = ") +
        (solver.kind == SolverKind::Cvode ? "cvode" : solver.kind == SolverKind::Euler ? "euler" : "sampled") +
        (solver.phi.kind == Switching::Sign ? ", solver.switching = sign" : "") +
        (controller.kind != ControllerKind::PaperAdrc ? std::string(", controller.kind = ") + to_string(controller.kind) : "");
    throw adrc::invalid_argument(name + " is set but has no effect with " + solver_text + ": it applies only with " +
                                 k->applies_to + "; remove the key or change the " +
                                 (k->applies_to.find("controller.kind") != std::string::npos ? "controller" : "solver"));
  }
}

/// The valid key closest to `key` by edit distance (for "did you mean").
inline std::string nearest_scenario_key(const std::string& key) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  std::size_t best_d = ~std::size_t(0);
  for (const auto& k : scenario_keys()) {
    // Compare with the whole key and, for a key given without its group, with the last part.
    std::size_t d = distance(key, k.key);
    const auto dot = k.key.find('.');
    if (key.find('.') == std::string::npos && dot != std::string::npos)
      d = std::min(d, distance(key, k.key.substr(dot + 1)) + 1);
    if (d < best_d) {
      best_d = d;
      best = k.key;
    }
  }
  return best;
}

}  // namespace adrc::sim
