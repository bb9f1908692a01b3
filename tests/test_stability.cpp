/* Stable mode of the core: the exact step of a damper at a frozen gap, and the gap guard.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace squeeze;
using squeeze_test::rel_err;

TEST(Stability, DampingCoefficient)
{
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 4.0, 0.5, 0.0, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 0.5, 0.5, 1.0, 0.0), 4.0);    // linear law: F / V
  EXPECT_DOUBLE_EQ(damping_coefficient(0.0, 0.0, 0.5, 1.0, 3.0), 3.0);    // V = 0: slope at vreg
  EXPECT_TRUE(std::isinf(damping_coefficient(0.0, 0.0, 0.5, 0.0, 0.0)));  // n < 1 unregularised
  EXPECT_EQ(damping_coefficient(0.0, 0.0, 1.5, 0.0, 0.0), 0.0);
}

TEST(Stability, ImplicitForceIsThePlainForceForSmallSteps)
{
  const double F = 3.0, V0 = 2.0, m = 1.0;
  for (double dt : {1e-6, 1e-9, 1e-12}) {
    const double z = dt * F / (V0 * m);
    EXPECT_LE(rel_err(implicit_squeeze_force(F, V0, 0.0, m, dt), F), 1.01 * z) << "dt=" << dt;
  }
}

TEST(Stability, ImplicitForceKeepsTheTerminalSpeedUnderALoad)
{
  // steady state: the load's acceleration a = F / m balances the damper at V0, for any dt
  const double F = 3.0, V0 = 2.0, m = 0.5;
  for (double dt : {1e-3, 1.0, 1e3}) EXPECT_LE(rel_err(implicit_squeeze_force(F, V0, F / m, m, dt), F), 1e-15);
}

TEST(Stability, ImplicitForceNeverReversesAFreeApproach)
{
  const double F = 3.0, V0 = 2.0, m = 0.5;
  double last = 0.0;
  for (double dt : {1e-3, 0.1, 1.0, 10.0, 1e3, 1e6}) {
    const double Fs = implicit_squeeze_force(F, V0, 0.0, m, dt);
    const double V1 = V0 - Fs * dt / m;
    EXPECT_GE(V1, 0.0) << "dt=" << dt;
    EXPECT_LE(V1, V0) << "dt=" << dt;
    EXPECT_LE(Fs, F * (1 + 1e-15));
    EXPECT_GE(Fs * dt, last);    // the impulse grows with dt towards m V0
    last = Fs * dt;
  }
  EXPECT_LE(rel_err(last, m * V0), 1e-5);
  // separation is damped the same way (attractive force, speed kept negative)
  EXPECT_EQ(implicit_squeeze_force(-F, -V0, 0.0, m, 1.0), -implicit_squeeze_force(F, V0, 0.0, m, 1.0));
}

TEST(Stability, GapGuardKeepsTheGapAndAddsNoEnergy)
{
  const double m = 1.0, dt = 1.0, gap = 0.1, keep = 0.01;
  for (double V0 : {0.01, 0.1, 1.0, 10.0})
    for (double a_ext : {0.0, 5.0})
      for (double F0 : {0.0, 0.5 * V0}) {
        const double F = gap_guard_force(F0, V0, a_ext, gap, keep, m, dt);
        const double V1 = V0 + dt * (a_ext - F / m);    // approach speed of the next drift
        EXPECT_GE(F, F0);
        EXPECT_GE(V1, -1e-15) << "V0=" << V0;    // never reversed: no kinetic energy added
        EXPECT_GE(gap - dt * V1, keep - 1e-12) << "V0=" << V0 << " a=" << a_ext;
      }
  // a slow approach, a separation and a gap at or below keep are left alone
  EXPECT_EQ(gap_guard_force(0.5, 0.01, 0.0, gap, keep, m, dt), 0.5);
  EXPECT_EQ(gap_guard_force(0.5, -1.0, 0.0, gap, keep, m, dt), 0.5);
  EXPECT_EQ(gap_guard_force(0.5, 1.0, 0.0, 0.005, keep, m, dt), 0.5);
}
