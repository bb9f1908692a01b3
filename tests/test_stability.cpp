/* Stable mode of the core: the exact step of a damper at a frozen gap, and the gap guard.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace squeeze;
using squeeze_test::rel_err;

namespace {
// speed law of the core: V^n, linear below vreg and matched there
double phi(double V, double n, double vreg) { return V < vreg ? V * std::pow(vreg, n - 1) : std::pow(V, n); }

// m dV/dt = -A phi(V) over dt by classical RK4 with many substeps (independent of the core)
double exact_speed(double V0, double A, double n, double vreg, double m, double dt)
{
  const int steps = 200000;
  const double h = dt / steps;
  double V = V0;
  for (int k = 0; k < steps && V > 0; ++k) {
    auto rhs = [&](double v) { return v > 0 ? -A * phi(v, n, vreg) / m : 0.0; };
    const double k1 = rhs(V), k2 = rhs(V + 0.5 * h * k1), k3 = rhs(V + 0.5 * h * k2), k4 = rhs(V + h * k3);
    V = std::fmax(0.0, V + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6);
  }
  return V;
}
}    // namespace

TEST(Stability, DampingCoefficient)
{
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 4.0, 0.5, 0.0, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 0.5, 0.5, 1.0, 0.0), 4.0);    // linear law: F / V
  EXPECT_DOUBLE_EQ(damping_coefficient(0.0, 0.0, 0.5, 1.0, 3.0), 3.0);    // V = 0: slope at vreg
  EXPECT_TRUE(std::isinf(damping_coefficient(0.0, 0.0, 0.5, 0.0, 0.0)));  // n < 1 unregularised
  EXPECT_EQ(damping_coefficient(0.0, 0.0, 1.5, 0.0, 0.0), 0.0);
}

TEST(Stability, StableForceIsThePlainForceForSmallSteps)
{
  for (double n : {0.0, 0.5, 1.0, 1.5, 3.0}) {
    const double V0 = 2.0, A = 3.0, m = 1.0, F = A * std::pow(V0, n);
    // the stable force differs from the plain one by n z / 2, z = dt F / (m V0) ~ dt / tau
    for (double dt : {1e-9, 1e-15}) {
      const double z = dt * F / (m * V0);
      EXPECT_LE(rel_err(stable_damping_force(F, V0, n, 0.0, m, dt), F), 0.5 * std::fmax(n, 1.0) * z * 1.01 + 1e-15)
          << "n=" << n << " dt=" << dt;
    }
  }
}

TEST(Stability, StableForceMatchesTheExactDamperOverTheStep)
{
  for (double n : {0.5, 1.0, 1.5})
    for (double vreg : {0.0, 0.3})
      for (double dt_over_tau : {0.01, 0.1, 1.0, 10.0, 100.0}) {
        const double V0 = 1.0, A = 2.0, m = 0.7;
        const double F = A * phi(V0, n, vreg);
        const double tau = m / (n * F / V0 + (n == 0 ? 1 : 0));
        const double dt = dt_over_tau * tau;
        const double V1 = exact_speed(V0, A, n, vreg, m, dt);
        const double Fs = stable_damping_force(F, V0, n, vreg, m, dt);
        EXPECT_NEAR(V0 - Fs * dt / m, V1, 1e-9) << "n=" << n << " vreg=" << vreg << " dt/tau=" << dt_over_tau;
        EXPECT_LE(Fs, F * (1 + 1e-15));             // never more than the plain force
        EXPECT_LE(Fs * dt / m, V0 * (1 + 1e-15));    // never reverses the approach
      }
}

TEST(Stability, GapGuardKeepsTheGapAndAddsNoEnergy)
{
  const double m = 1.0, dt = 1.0, gap = 0.1, keep = 0.01;
  for (double V0 : {0.01, 0.1, 1.0, 10.0})
    for (double F0 : {0.0, 0.5 * V0}) {
      const double F = gap_guard_force(F0, V0, gap, keep, m, dt);
      const double V1 = V0 - F * dt / m;    // approach speed of the next drift
      EXPECT_GE(F, F0);
      EXPECT_GE(V1, -1e-15) << "V0=" << V0;    // never reversed: no kinetic energy added
      EXPECT_GE(gap - dt * V1, keep - 1e-12) << "V0=" << V0;
    }
  // a slow approach is left alone
  EXPECT_EQ(gap_guard_force(0.5, 0.01, gap, keep, m, dt), 0.5);
  // separation and overlap are left alone
  EXPECT_EQ(gap_guard_force(0.5, -1.0, gap, keep, m, dt), 0.5);
  EXPECT_EQ(gap_guard_force(0.5, 1.0, -0.1, keep, m, dt), 0.5);
}
