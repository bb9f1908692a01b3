/* Stiffness functions of the core: the damping coefficient dF/dV.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace squeeze;

TEST(Stability, DampingCoefficient)
{
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 4.0, 0.5, 0.0, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 0.5, 0.5, 1.0, 0.0), 4.0);    // linear law: F / V
  EXPECT_DOUBLE_EQ(damping_coefficient(0.0, 0.0, 0.5, 1.0, 3.0), 3.0);    // V = 0: slope at vreg
  EXPECT_TRUE(std::isinf(damping_coefficient(0.0, 0.0, 0.5, 0.0, 0.0)));  // n < 1 unregularised
  EXPECT_EQ(damping_coefficient(0.0, 0.0, 1.5, 0.0, 0.0), 0.0);
}

// The per-pair implicit force and gap guard that were tested here were replaced by the coupled
// step of squeeze_implicit.h (issue 9): tests/test_implicit.cpp.
