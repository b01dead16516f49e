// Tests of adrc/sim/tuner.hpp on problems with known optima: a constrained quadratic (optimum on
// the constraint, by hand), the same box problem with every algorithm, and two gains of a linear
// plant placed by their closed-loop poles (eigenvalues, not formulas); bad candidates, the
// budget, reproducibility, and the named errors.
#include "adrc/sim/tuner.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

namespace tuner_test {

using adrc::sim::TuneAlgorithm;
using adrc::sim::TuneOptions;
using adrc::sim::TuneParameter;
using adrc::sim::TuneValue;

const std::vector<TuneParameter> kBox = {{"a", 0.0, 10.0, 8.0}, {"b", -5.0, 5.0, 4.0}};

TuneValue quadratic(const std::vector<double>& p) {
  return {(p[0] - 3) * (p[0] - 3) + 10 * (p[1] + 1) * (p[1] + 1), {}};
}
// The same with the constraint a + b ≤ 1 (g = a + b − 1).
TuneValue quadratic_c(const std::vector<double>& p) {
  TuneValue v = quadratic(p);
  v.constraints = {p[0] + p[1] - 1};
  return v;
}

// min (a − 3)² + 10(b + 1)² s.t. a + b ≤ 1: on the line b = 1 − a, 2(a − 3) = 20(2 − a), so
// a = 46/22 = 23/11, b = −12/11 (the unconstrained optimum (3, −1) violates it by 1).
TEST(Tune, CobylaFindsTheConstrainedOptimumOnTheConstraint) {
  TuneOptions o;
  o.constraints = 1;
  o.budget = 400;
  o.xtol_rel = 1e-8;
  const auto r = adrc::sim::tune(kBox, quadratic_c, o);
  ASSERT_TRUE(r.best_feasible);
  EXPECT_NEAR(r.best_p[0], 23.0 / 11.0, 2e-3);
  EXPECT_NEAR(r.best_p[1], -12.0 / 11.0, 2e-3);
  EXPECT_LE(r.best.constraints.at(0), 1e-9);
  EXPECT_LE(r.evaluations, 400);
  EXPECT_EQ(r.history.size(), static_cast<std::size_t>(r.evaluations));
  EXPECT_DOUBLE_EQ(r.history.front().p[0], 8.0);  // starts at the given start
}

TEST(Tune, EveryAlgorithmFindsTheBoxOptimum) {
  for (TuneAlgorithm a : {TuneAlgorithm::Cobyla, TuneAlgorithm::Bobyqa, TuneAlgorithm::NelderMead, TuneAlgorithm::Sbplx,
                          TuneAlgorithm::DirectL}) {
    TuneOptions o;
    o.algorithm = a;
    o.budget = 600;
    o.xtol_rel = 1e-8;
    const auto r = adrc::sim::tune(kBox, quadratic, o);
    EXPECT_NEAR(r.best_p[0], 3.0, 2e-3) << adrc::sim::to_string(a);
    EXPECT_NEAR(r.best_p[1], -1.0, 2e-3) << adrc::sim::to_string(a);
  }
  // A box-only algorithm with the constraint goes through the augmented Lagrangian.
  TuneOptions o;
  o.algorithm = TuneAlgorithm::Bobyqa;
  o.constraints = 1;
  o.budget = 2000;
  o.xtol_rel = 1e-8;
  const auto r = adrc::sim::tune(kBox, quadratic_c, o);
  ASSERT_TRUE(r.best_feasible);
  EXPECT_NEAR(r.best_p[0], 23.0 / 11.0, 1e-2);
}

// Two basins: f = min((a − 2)² + (b + 1)², (a − 8)² + (b + 1)² + 0.5), global minimum 0 at
// (2, −1), a local one of 0.5 at (8, −1). From the start a = 8 a local algorithm stays in the
// local basin (checked, so that the problem does have two); DIRECT-L searches the whole box and
// finds the global one. With the constraint a ≥ 5 (g = 5 − a) the global one is infeasible and
// DIRECT-L, through the augmented Lagrangian, returns the local one instead.
TuneValue two_basins(const std::vector<double>& p) {
  const double a = p[0], b = p[1];
  return {std::min((a - 2) * (a - 2) + (b + 1) * (b + 1), (a - 8) * (a - 8) + (b + 1) * (b + 1) + 0.5), {}};
}
TuneValue two_basins_c(const std::vector<double>& p) {
  TuneValue v = two_basins(p);
  v.constraints = {5 - p[0]};
  return v;
}

TEST(Tune, DirectSearchesTheWholeBoxWhereALocalAlgorithmStopsInItsBasin) {
  TuneOptions local;
  local.budget = 300;
  local.xtol_rel = 1e-8;
  const auto l = adrc::sim::tune(kBox, two_basins, local);
  EXPECT_NEAR(l.best_p[0], 8.0, 1e-2);  // COBYLA from a = 8: the local minimum
  EXPECT_NEAR(l.best.objective, 0.5, 1e-3);

  TuneOptions global = local;
  global.algorithm = TuneAlgorithm::DirectL;
  const auto g = adrc::sim::tune(kBox, two_basins, global);
  EXPECT_NEAR(g.best_p[0], 2.0, 1e-2);
  EXPECT_NEAR(g.best_p[1], -1.0, 1e-2);
  EXPECT_LT(g.best.objective, 1e-3);
  EXPECT_LE(g.evaluations, 300);
  EXPECT_DOUBLE_EQ(g.history.front().p[0], 5.0);  // DIRECT starts at the box's centre, not at the start
  EXPECT_DOUBLE_EQ(g.history.front().p[1], 0.0);

  global.constraints = 1;
  global.budget = 3000;
  const auto c = adrc::sim::tune(kBox, two_basins_c, global);
  ASSERT_TRUE(c.best_feasible);
  EXPECT_NEAR(c.best_p[0], 8.0, 2e-2);
  EXPECT_NEAR(c.best.objective, 0.5, 1e-2);
}

// Two gains of a linear plant: a PD on the double integrator ÿ = u, u = −kp·y − kd·ẏ. The
// objective is measured on the closed loop's eigenvalues (ωn = |λ|, ζ = −Re λ/|λ|), targeting
// ωn = 10 rad/s and ζ = 0.7; its optimum is kp = ωn² = 100, kd = 2ζωn = 14.
TEST(Tune, PlacesTwoGainsOfALinearPlantByTheirPoles) {
  auto f = [](const std::vector<double>& p) {
    Eigen::Matrix2d A;
    A << 0, 1, -p[0], -p[1];
    const Eigen::Vector2cd l = Eigen::EigenSolver<Eigen::Matrix2d>(A).eigenvalues();
    const double wn = std::sqrt(std::abs(l(0) * l(1)));  // |λ1 λ2| = ωn²
    const double zeta = -(l(0) + l(1)).real() / (2 * wn);
    return TuneValue{(wn - 10) * (wn - 10) + 100 * (zeta - 0.7) * (zeta - 0.7), {}};
  };
  TuneOptions o;
  o.algorithm = TuneAlgorithm::Bobyqa;
  o.budget = 500;
  o.xtol_rel = 1e-9;
  const auto r = adrc::sim::tune({{"kp", 1.0, 400.0, 30.0}, {"kd", 0.5, 60.0, 3.0}}, f, o);
  EXPECT_NEAR(r.best_p[0], 100.0, 0.1);
  EXPECT_NEAR(r.best_p[1], 14.0, 0.02);
}

// A diverging or invalid candidate is a bad candidate: recorded, penalized, and the search goes
// on to the optimum. From (5.5, 2.5) the first steps (a quarter of the box) reach both failing
// regions, a > 6 and b > 3.
TEST(Tune, DivergedAndInvalidCandidatesAreRecordedNotFatal) {
  auto f = [](const std::vector<double>& p) {
    if (p[0] > 6) throw adrc::solver_error("simulate", "DIVERGED", 1.5, "plant state beyond the limit");
    if (p[1] > 3) throw adrc::invalid_argument("LadrcParameters.omega_o = 1: must be >= omega_c");
    return quadratic(p);
  };
  TuneOptions o;
  o.budget = 300;
  o.xtol_rel = 1e-8;
  o.failure_objective = 1e4;  // above every value of the quadratic on the box (≤ 385)
  auto box = kBox;
  box[0].start = 5.5;
  box[1].start = 2.5;
  const auto r = adrc::sim::tune(box, f, o);
  EXPECT_TRUE(r.history.front().failure.empty());
  long diverged = 0, invalid = 0;
  for (const auto& e : r.history) {
    if (e.failure.empty()) continue;
    EXPECT_FALSE(e.feasible);
    EXPECT_DOUBLE_EQ(e.value.objective, o.failure_objective);
    diverged += e.failure.rfind("diverged: ", 0) == 0;
    invalid += e.failure.rfind("invalid: ", 0) == 0;
  }
  EXPECT_GE(diverged, 1);
  EXPECT_GE(invalid, 1);
  ASSERT_TRUE(r.best_feasible);
  EXPECT_NEAR(r.best_p[0], 3.0, 2e-3);
  EXPECT_NEAR(r.best_p[1], -1.0, 2e-3);
  // A search that starts inside a failing region sees a plateau and cannot leave it: it ends
  // with no feasible candidate, which the result says.
  box[0].start = 8.0;
  const auto stuck = adrc::sim::tune(box, f, o);
  EXPECT_FALSE(stuck.best_feasible);
  // Any other exception is not a bad candidate: it propagates.
  auto g = [](const std::vector<double>&) -> TuneValue { throw std::logic_error("bug"); };
  EXPECT_THROW(adrc::sim::tune(kBox, g, o), std::logic_error);
}

// Two constraints, both active at the optimum: min (a − 3)² + 10(b + 1)² s.t. a ≤ 2 (g1 = a − 2)
// and b ≥ −0.5 (g2 = −0.5 − b). f is separable, so the optimum is (2, −0.5), f = 3.5 (by hand;
// the multipliers 2 and 10 are positive). Either constraint alone gives another optimum, (2, −1)
// or (3, −0.5), so the result shows that both are enforced. An evaluation that returns the wrong
// number of constraint values is a bug of the caller, not a bad candidate.
TEST(Tune, TwoConstraintsAreBothEnforced) {
  auto f = [](const std::vector<double>& p) {
    TuneValue v = quadratic(p);
    v.constraints = {p[0] - 2, -0.5 - p[1]};
    return v;
  };
  for (TuneAlgorithm a : {TuneAlgorithm::Cobyla, TuneAlgorithm::Bobyqa}) {
    TuneOptions o;
    o.algorithm = a;
    o.constraints = 2;
    o.budget = a == TuneAlgorithm::Cobyla ? 400 : 3000;
    o.xtol_rel = 1e-8;
    const auto r = adrc::sim::tune(kBox, f, o);
    ASSERT_TRUE(r.best_feasible) << adrc::sim::to_string(a);
    EXPECT_NEAR(r.best_p[0], 2.0, 1e-2) << adrc::sim::to_string(a);
    EXPECT_NEAR(r.best_p[1], -0.5, 1e-2) << adrc::sim::to_string(a);
    EXPECT_NEAR(r.best.objective, 3.5, 2e-2) << adrc::sim::to_string(a);
    ASSERT_EQ(r.best.constraints.size(), 2u);
    EXPECT_LE(r.best.max_violation(), 0.0);
  }
  TuneOptions o;
  o.constraints = 2;
  EXPECT_THROW(adrc::sim::tune(kBox, quadratic_c, o), std::logic_error);
  o.constraints = -1;
  EXPECT_THROW(adrc::sim::tune(kBox, quadratic, o), adrc::invalid_argument);
}

TEST(Tune, TheSameProblemAndSeedGiveTheSameHistoryAndTheBudgetHolds) {
  TuneOptions o;
  o.algorithm = TuneAlgorithm::NelderMead;
  o.budget = 37;
  o.seed = 5;
  const auto a = adrc::sim::tune(kBox, quadratic, o), b = adrc::sim::tune(kBox, quadratic, o);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].p, b.history[i].p) << i;
  EXPECT_EQ(a.evaluations, 37);
  EXPECT_EQ(a.stop_reason, "MAXEVAL_REACHED");
  // The budget is a hard limit for every algorithm, with and without the constraint (the
  // augmented Lagrangian's outer and inner loops each have NLopt's maxeval).
  for (TuneAlgorithm alg : {TuneAlgorithm::Cobyla, TuneAlgorithm::Bobyqa, TuneAlgorithm::NelderMead, TuneAlgorithm::Sbplx,
                            TuneAlgorithm::DirectL})
    for (const bool constrained : {false, true}) {
      TuneOptions q;
      q.algorithm = alg;
      q.constraints = constrained ? 1 : 0;
      q.xtol_rel = 1e-12;
      for (const long budget : {1L, 5L, 23L}) {
        q.budget = budget;
        const auto r = adrc::sim::tune(kBox, constrained ? quadratic_c : quadratic, q);
        // Never more; fewer only under the augmented Lagrangian, whose counts include the
        // repeated x that the tuner does not evaluate twice.
        if (constrained && alg != TuneAlgorithm::Cobyla)
          EXPECT_LE(r.evaluations, budget) << adrc::sim::to_string(alg) << " constrained";
        else
          EXPECT_EQ(r.evaluations, budget) << adrc::sim::to_string(alg);
        EXPECT_EQ(r.stop_reason, "MAXEVAL_REACHED") << adrc::sim::to_string(alg) << " budget " << budget;
      }
    }
}

TEST(Tune, BadProblemsAreNamed) {
  auto expect_error = [](const std::vector<TuneParameter>& ps, const TuneOptions& o, const std::string& text) {
    try {
      (void)adrc::sim::tune(ps, quadratic, o);
      ADD_FAILURE() << text << ": accepted";
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  const TuneOptions ok;
  expect_error({}, ok, "no parameter to tune");
  expect_error({{"a", 2.0, 1.0, 1.5}}, ok, "TuneParameter a: empty or inverted bounds [2, 1]");
  expect_error({{"a", 1.0, 1.0, 1.0}}, ok, "TuneParameter a: empty or inverted bounds [1, 1]");
  expect_error({{"a", 0.0, 1.0, 3.0}}, ok, "TuneParameter.start = 3: start of a must be within its bounds");
  expect_error({{"a", 0.0, std::nan(""), 0.0}}, ok, "bounds must be finite");
  TuneOptions o;
  o.budget = 0;
  expect_error(kBox, o, "TuneOptions.budget = 0");
  EXPECT_THROW(adrc::sim::tune_algorithm("lbfgs"), adrc::invalid_argument);
  EXPECT_EQ(adrc::sim::tune_algorithm("sbplx"), TuneAlgorithm::Sbplx);
}

// recheck(): the copies are the best times 1 + s·δ, s = +1, −1, +2, −2 (hand-computed here), a
// parameter at 0 moves by s·δ times its box width, one at a bound is clamped to it; a smooth
// objective keeps its value, one that jumps at the best's last digit shows the jump.
TEST(Tune, RecheckPerturbsTheBestInItsLastDigits) {
  const std::vector<TuneParameter> box = {{"a", 0.0, 10.0, 8.0}, {"b", -5.0, 5.0, 4.0}, {"c", -2.0, 2.0, 1.0}, {"d", 0.0, 5.0, 1.0}};
  adrc::sim::TuneResult best;
  best.best_p = {3.0, -1.0, 0.0, 5.0};  // (a, b) the quadratic's optimum; c at 0; d at its upper bound
  TuneOptions o;
  o.failure_objective = 100;
  const double d = 1e-9;
  // A step of 1 at a = 3 exactly (a > 3 only for the copies with s > 0), and a failure below
  // a = 3 − 5e-9 (only s = −2: 3·(1 − 2e-9) = 3 − 6e-9).
  auto jumpy = [](const std::vector<double>& p) {
    if (p[0] < 3.0 - 5e-9) throw adrc::solver_error("test", "DIVERGED", 0.0, "below the cliff");
    return TuneValue{quadratic(p).objective + (p[0] > 3.0 ? 1.0 : 0.0), {}};
  };
  const auto r = adrc::sim::recheck(box, jumpy, best, o, 4, d);
  ASSERT_EQ(r.copies.size(), 4u);
  EXPECT_EQ(r.multipliers, (std::vector<double>{1, -1, 2, -2}));
  const double s[4] = {1, -1, 2, -2};
  for (int k = 0; k < 4; ++k) {
    const auto& e = r.copies[static_cast<std::size_t>(k)];
    EXPECT_EQ(e.index, k + 1);
    EXPECT_DOUBLE_EQ(e.p[0], 3.0 + 3.0 * s[k] * d);
    EXPECT_DOUBLE_EQ(e.p[1], -1.0 + s[k] * d);
    EXPECT_DOUBLE_EQ(e.p[2], 4.0 * s[k] * d);                 // box width 4
    EXPECT_DOUBLE_EQ(e.p[3], s[k] > 0 ? 5.0 : 5.0 - 5.0 * -s[k] * d);  // clamped at the upper bound
  }
  EXPECT_NEAR(r.copies[0].value.objective, 1.0, 1e-12);
  EXPECT_NEAR(r.copies[1].value.objective, 0.0, 1e-12);
  EXPECT_NEAR(r.copies[2].value.objective, 1.0, 1e-12);
  EXPECT_EQ(r.copies[3].value.objective, 100.0);  // the failed copy, at the failure value
  EXPECT_FALSE(r.copies[3].feasible);
  EXPECT_NE(r.copies[3].failure.find("below the cliff"), std::string::npos) << r.copies[3].failure;
  EXPECT_EQ(r.feasible, 3);
  EXPECT_NEAR(r.min_objective, 0.0, 1e-12);
  EXPECT_EQ(r.max_objective, 100.0);
  // The smooth quadratic at the optimum the search found: every copy within 1e-12 of the best.
  o.budget = 400;
  o.xtol_rel = 1e-8;
  const auto t = adrc::sim::tune(kBox, quadratic, o);
  const auto q = adrc::sim::recheck(kBox, quadratic, t, o, 3);
  EXPECT_EQ(q.relative_step, 1e-9);
  EXPECT_EQ(q.feasible, 3);
  EXPECT_NEAR(q.min_objective, t.best.objective, 1e-12);
  EXPECT_NEAR(q.max_objective, t.best.objective, 1e-12);
}

TEST(Tune, BadRechecksAreNamed) {
  adrc::sim::TuneResult best;
  best.best_p = {3.0, -1.0};
  const TuneOptions o;
  auto expect_error = [&](long copies, double step, const adrc::sim::TuneResult& r, const std::string& text) {
    try {
      (void)adrc::sim::recheck(kBox, quadratic, r, o, copies, step);
      ADD_FAILURE() << text << ": accepted";
    } catch (const adrc::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expect_error(0, 1e-9, best, "recheck.copies = 0");
  expect_error(2, 0.0, best, "recheck.relative_step = 0");
  expect_error(2, 0.01, best, "recheck.relative_step = 0.01");
  expect_error(2, std::nan(""), best, "recheck.relative_step");
  adrc::sim::TuneResult empty;
  expect_error(2, 1e-9, empty, "recheck: the result has 0 best parameters, the problem 2");
}

}  // namespace tuner_test
