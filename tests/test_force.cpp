/* The force of eq. (1): prefactor limits, the Reynolds limit, range safety, the low-speed law.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace squeeze;
using squeeze_test::EPS;
using squeeze_test::rel_err;

TEST(Force, Prefactor)
{
  EXPECT_LE(rel_err(force_prefactor(2.0, 1.0), 2 * PI * 2.0 * 3.0), EPS);
  EXPECT_LE(rel_err(force_prefactor(1.0, 0.5), 4 * PI), 2 * EPS);
  EXPECT_LE(rel_err(force_prefactor(1.0, 2.0), 2 * PI * 6.25), 4 * EPS);
  EXPECT_EQ(force_prefactor(1.5, 0.0), 2 * PI * 1.5);
  // ((2n+1)/n)^n -> 1 as n -> 0, with no overflow of 1/n
  for (double n : {1e-3, 1e-10, 1e-300}) {
    const double p = force_prefactor(1.0, n);
    EXPECT_LE(rel_err(p, 2 * PI * std::pow((2 * n + 1) / n, n)), 1e-13) << "n=" << n;
  }
  // the smallest subnormal n, where 1/n overflows
  EXPECT_LE(rel_err(force_prefactor(1.0, 5e-324), 2 * PI), 1e-15);
}

TEST(Force, ReynoldsLimitNewtonian)
{
  // n = 1, immersed (B = R): F -> (3/2) pi mu R^2 V / s0 as s0/R -> 0
  const double mu = 1.3, R = 2.0, V = 0.7;
  for (double s0 : {1e-4, 1e-6, 1e-9}) {
    const double c = film_parameter(R, R, s0);
    const double F = squeeze_force(force_prefactor(mu, 1.0), film_integral_n1(c), V, 0.0, 1.0, R, s0);
    const double reynolds = 1.5 * PI * mu * R * R * V / s0;
    EXPECT_LE(rel_err(F, reynolds), 3 * s0 / R) << "s0=" << s0;    // (c/(1+c))^2 = 1 - 2 s0/R + ...
    EXPECT_LE(rel_err(F, reynolds * std::pow(c / (1 + c), 2)), 1e-14) << "s0=" << s0;
  }
}

TEST(Force, MatchesEquationOne)
{
  // eq. (1) typed naively, where that is safe
  for (double n : {0.0, 0.3, 1.0 / 3.0, 0.5, 1.0, 1.5, 3.0}) {
    const double K = 0.8, V = 0.3, B = 1.7, R = 1.2, s0 = 0.05;
    const double f = film_integral_reference(n, film_parameter(B, R, s0));
    const double naive = 2 * PI * K * (n == 0 ? 1 : std::pow((2 * n + 1) / n, n)) * std::pow(V, n) *
        std::pow(B, n + 3) / std::pow(s0, 2 * n + 1) * f;
    EXPECT_LE(rel_err(squeeze_force(force_prefactor(K, n), f, V, 0.0, n, B, s0), naive), 1e-13) << "n=" << n;
  }
}

TEST(Force, SIMicronParticlesStayInRange)
{
  // B^(n+3) ~ 1e-36 and s0^(2n+1) ~ 1e-105: the naive quotient underflows, ours does not
  for (double n : {0.2, 1.0, 3.0}) {
    const double B = 1e-6, V = 1e-3, s0 = 1e-15;
    const double g = geometric_factor(V, 0.0, n, B, s0);
    const double logs = std::exp(n * std::log(V) + (n + 3) * std::log(B) - (2 * n + 1) * std::log(s0));
    EXPECT_TRUE(std::isfinite(g));
    EXPECT_LE(rel_err(g, logs), 1e-12) << "n=" << n;
  }
  // a wide dynamic range: w / s0 = 1e320 alone would overflow
  const double g = geometric_factor(1e-200, 0.0, 1.0, 1e-10, 1e-165);
  const double logs = std::exp(std::log(1e-200) + 4 * std::log(1e-10) - 3 * std::log(1e-165));
  EXPECT_LE(rel_err(g, logs), 1e-11);
}

TEST(Force, LowSpeedLawIsLinearAndContinuous)
{
  const double n = 0.5, vreg = 1e-3, B = 1.0, s0 = 0.01;
  const double at = geometric_factor(vreg, vreg, n, B, s0);
  EXPECT_LE(rel_err(geometric_factor(vreg * (1 + 1e-12), vreg, n, B, s0), at), 1e-11);
  EXPECT_LE(rel_err(geometric_factor(vreg * (1 - 1e-12), vreg, n, B, s0), at), 1e-11);
  // below vreg: proportional to V, so dF/dV stays finite at V -> 0
  EXPECT_LE(rel_err(geometric_factor(0.25 * vreg, vreg, n, B, s0), 0.25 * at), 1e-15);
  EXPECT_EQ(geometric_factor(0.0, vreg, n, B, s0), 0.0);
  // vreg = 0: the plain power law
  EXPECT_LE(rel_err(geometric_factor(0.25 * vreg, 0.0, n, B, s0), at * std::pow(0.25, n)), 1e-15);
}

// x^n from the per-n table (PowKind::TABLE, the default form's x^n for n other than 0.5, 1, 1.5)
// against x^n in long double: within 1e-15 relative wherever the loop can meet it. x = V B / s0^2
// spans speeds 1e-12..1e6 and gaps 1e-9 R..R (1e-12..1e24 for R = 1); tested on 1e-300..1e300,
// with the cell edges, powers of two and the values left to std::pow.
TEST(Force, TablePowerMatchesPowTo1e15)
{
  std::vector<double> table;
  for (double n : {0.0, 0.1, 0.35, 1.0 / 3.0, 0.5, 0.77, 1.0, 1.2, 1.5, 1.9, 2.0, 3.0}) {
    build_power_table(n, table);
    double worst = 0.0;
    auto check = [&](double x) {
      const long double ref = std::pow(static_cast<long double>(x), static_cast<long double>(n));
      // subnormal x, or x^n outside the double's normal range: not held, checked below
      // (x^n within 2^n of the smallest normal: the exponent entry alone may be subnormal)
      const double smallest = 8.0 * std::numeric_limits<double>::min();
      if (x < std::numeric_limits<double>::min() ||
          !(ref >= smallest && ref <= std::numeric_limits<double>::max()))
        return;
      const double y = power_n<PowKind::TABLE>(x, n, table.data());
      const double err = static_cast<double>(std::fabs((y - ref) / ref));
      if (err > worst) worst = err;
    };
    for (int k = 0; k <= 20000; ++k) check(std::pow(10.0, -300.0 + 600.0 * k / 20000.0));
    for (int k = 0; k <= 4 * power::CELLS; ++k) {
      const double m = 1.0 + k / (4.0 * power::CELLS);    // cell edges and quarter points
      for (int e : {-1022, -40, -1, 0, 1, 40, 1000}) {
        check(std::ldexp(m, e));
        check(std::nextafter(std::ldexp(m, e), 0.0));
      }
    }
    EXPECT_LE(worst, 1e-15) << "n=" << n;
    // what the table does not hold comes back as 0: zero, subnormals, infinity
    for (double x : {0.0, 4.9e-324, 1e-310, static_cast<double>(INFINITY)})
      EXPECT_EQ(power_n<PowKind::TABLE>(x, n, table.data()), 0.0) << "n=" << n << " x=" << x;
  }
  // so does a result below the normal range, not a subnormal product of the table's
  build_power_table(2.5, table);
  EXPECT_EQ(power_n<PowKind::TABLE>(1e-200, 2.5, table.data()), 0.0);
  EXPECT_EQ(power_n<PowKind::TABLE>(1e300, 2.5, table.data()), INFINITY);
}

// the force of the default form with the table's x^n is std::pow's to 1e-15, overflow guard
// included (SI micron particles and beyond: the product in logarithms)
TEST(Force, TablePowerForceMatchesPowForce)
{
  std::vector<double> table;
  for (double n : {0.35, 0.8, 1.25, 2.2}) {
    build_power_table(n, table);
    const double K = 0.7, B = 1.1, prefactor = force_prefactor(K, n);
    for (double V : {1e-12, 1e-6, 0.3, 1e6})
      for (double s0 : {1e-9, 1e-5, 1e-2, 0.6}) {
        const double want = squeeze_force<PowKind::GENERAL>(prefactor, 0.1, V, 0.0, n, B, s0);
        const double got = squeeze_force<PowKind::TABLE>(prefactor, 0.1, V, 0.0, n, B, s0, table.data());
        EXPECT_LE(rel_err(got, want), 1e-15) << "n=" << n << " V=" << V << " s0=" << s0;
      }
    // where x = V B / s0^2 is not held (it under- or overflows): the product in logarithms
    const double cases[3][3] = {{1e-3, 1e-6, 1e-15}, {1e200, 1e-10, 1e-100}, {1e-200, 1e10, 1e100}};
    for (const auto &vbs : cases) {
      const double V = vbs[0], Bc = vbs[1], s0 = vbs[2];
      const double logs =
          std::exp(n * std::log(V) + (n + 3) * std::log(Bc) - (2 * n + 1) * std::log(s0));
      if (!(logs > 0.0 && logs < INFINITY)) continue;    // the result itself is out of range
      const double at = geometric_factor<PowKind::TABLE>(V, 0.0, n, Bc, s0, table.data());
      EXPECT_LE(rel_err(at, logs), 1e-12) << "n=" << n << " V=" << V;
    }
  }
}
