/* The fitter: the papers' n = 0 row, list parsing, and the far-field series behind OCTAVE.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace squeeze;

TEST(Fitter, ReproducesThePapersA5RowAtN0)
{
  // Huang & Xu (2002), section 4: A5 fitted on X1 at n = 0 gives 1.0, -1.569, 0.993, -0.303, 0.105
  const std::vector<double> x1 = {2, 5, 10, 15, 20, 30, 40, 50, 60, 80, 100, 120, 150, 180, 200, 240, 280, 320, 360, 400};
  double residual = 0.0;
  const auto a = fit::fit_paper_form(FormKind::A5, 0.0, x1, residual);
  const double paper[5] = {1.0, -1.569, 0.993, -0.303, 0.105};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(a[k], paper[k], 0.01) << "A" << k + 1;
  EXPECT_LT(residual, 1e-4);
}

TEST(Fitter, ParsesLists)
{
  const auto r = fit::parse_list("0:3:0.05", "--n");
  ASSERT_EQ(r.size(), 61u);
  EXPECT_EQ(r[7], 0.35);
  EXPECT_EQ(r.back(), 3.0);
  const auto l = fit::parse_list("0.2,1/3,5/3", "--n");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1], 1.0 / 3.0);
  EXPECT_EQ(l[2], 5.0 / 3.0);
  EXPECT_THROW(fit::parse_list("0.2,x", "--n"), std::invalid_argument);
  EXPECT_THROW(fit::parse_list("1:0:0.1", "--n"), std::invalid_argument);
  EXPECT_THROW(fit::parse_list("0:1", "--n"), std::invalid_argument);
}

TEST(Fitter, FarFieldSeriesReproduceTheReference)
{
  // f = u^a [P + Q (u^b - 1)/b] for c >= 15, across n = 1/3 where P and Q stay finite
  for (double n : {0.0, 0.3, 1.0 / 3.0 - 1e-6, 1.0 / 3.0, 1.0 / 3.0 + 1e-6, 0.4, 1.0, 3.0})
    for (double c : {15.0, 100.0, 1e4, 1e8}) {
      const double u = 1.0 / c, a = exponent_a(n), b = exponent_b(n);
      const double l_b = (b == 0) ? std::log(u) : std::expm1(b * std::log(u)) / b;
      const double f = std::pow(u, a) * (fit::far_p_exact(n, u) + fit::far_q_exact(n, u) * l_b);
      EXPECT_LE(squeeze_test::rel_err(f, film_integral_reference(n, c)), 1e-13) << "n=" << n << " c=" << c;
    }
}

TEST(Fitter, OctaveRowTruncationIsBelowRounding)
{
  for (double n : {0.0, 1.0 / 3.0, 1.0, 3.0}) {
    double residual = 1.0;
    const auto row = fit::fit_octave_row(n, residual);
    EXPECT_EQ(row.size(), static_cast<std::size_t>(octave::ROW_LENGTH));
    EXPECT_LT(residual, 1e-14) << "n=" << n;
  }
}
