// Tests of adrc/reference.hpp: derivatives by finite differences, pulse timing and edges.
#include "adrc/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

template <typename R>
void check_derivatives(const R& ref, double t, double tol) {
  const double h = 1e-5;
  const auto a = ref(t - h), b = ref(t + h), c = ref(t);
  EXPECT_NEAR(c.rd, (b.r - a.r) / (2 * h), tol) << "t=" << t;
  EXPECT_NEAR(c.rdd, (b.rd - a.rd) / (2 * h), tol) << "t=" << t;
  EXPECT_NEAR(c.rddd, (b.rdd - a.rdd) / (2 * h), tol * 10) << "t=" << t;
  EXPECT_NEAR(c.rdddd, (b.rddd - a.rddd) / (2 * h), tol * 100) << "t=" << t;
}

TEST(Reference, SineDerivatives) {
  const adrc::SineReference<double> s;  // 0.01 sin t
  EXPECT_NEAR(s(M_PI / 2).r, 0.01, 1e-15);
  for (double t : {0.0, 0.3, 1.7, 42.0}) check_derivatives(s, t, 1e-9);
  EXPECT_TRUE(s.edges(0, 60).empty());
}

TEST(Reference, PulseLevelsAndEdges) {
  const adrc::PulseReference<double> p;  // 0.01 m, 10 s period
  EXPECT_DOUBLE_EQ(p(0.0).r, 0.01);
  EXPECT_DOUBLE_EQ(p(4.999).r, 0.01);
  EXPECT_DOUBLE_EQ(p(5.0).r, 0.0);
  EXPECT_DOUBLE_EQ(p(9.99).r, 0.0);
  EXPECT_DOUBLE_EQ(p(10.0).r, 0.01);
  EXPECT_DOUBLE_EQ(p(7.0).rd, 0.0);
  const auto e = p.edges(0.0, 60.0);
  ASSERT_EQ(e.size(), 11u);  // 5, 10, ..., 55
  EXPECT_DOUBLE_EQ(e.front(), 5.0);
  EXPECT_DOUBLE_EQ(e.back(), 55.0);
}

TEST(Reference, SmoothPulseIsC3AndReachesLevels) {
  const adrc::SmoothPulseReference<double> p(0.01, 10.0, 0.5);
  EXPECT_DOUBLE_EQ(p(0.0).r, 0.0);
  EXPECT_DOUBLE_EQ(p(2.0).r, 0.01);
  EXPECT_DOUBLE_EQ(p(7.0).r, 0.0);
  for (double t : {0.1, 0.25, 0.4, 5.2, 10.3}) check_derivatives(p, t, 1e-6);
  // Continuity of r, ṙ, r̈, r⃛ across the transition ends.
  for (double te : {0.5, 5.0, 5.5, 10.0}) {
    const auto a = p(te - 1e-9), b = p(te + 1e-9);
    EXPECT_NEAR(a.r, b.r, 1e-10);
    EXPECT_NEAR(a.rd, b.rd, 1e-8);
    EXPECT_NEAR(a.rdd, b.rdd, 1e-6);
    EXPECT_NEAR(a.rddd, b.rddd, 1e-4);
  }
  const auto e = p.edges(0.0, 20.0);
  EXPECT_EQ(e, (std::vector<double>{0.5, 5.0, 5.5, 10.0, 10.5, 15.0, 15.5}));
}

TEST(Reference, RejectsBadParameters) {
  EXPECT_THROW(adrc::SineReference<double>(0.01, 0.0), adrc::invalid_argument);
  EXPECT_THROW(adrc::PulseReference<double>(NAN, 10.0), adrc::invalid_argument);
  try {
    adrc::SmoothPulseReference<double>(0.01, 10.0, 6.0);
    FAIL();
  } catch (const adrc::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "SmoothPulseReference.rise = 6: transition time [s] must be <= period/2");
  }
}

}  // namespace
