/* Fast forms of f(n,c): our OCTAVE form to 1e-12 everywhere, the papers' forms where they hold.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>

using namespace squeeze;
using squeeze_test::log_grid;
using squeeze_test::octave_form;
using squeeze_test::rel_err;

class OctaveAccuracy : public ::testing::TestWithParam<double> {};

TEST_P(OctaveAccuracy, MaxRelativeErrorBelow1e12)
{
  const double n = GetParam();
  const auto store = octave_form(n);
  double worst = 0.0, at = 0.0;
  for (double c : log_grid(1e-6, 1e12, 3000)) {
    const double err = rel_err(film_integral<FormKind::OCTAVE>(store.form, c), film_integral_reference(n, c));
    if (!(err <= worst)) worst = err, at = c;
  }
  EXPECT_LE(worst, 1e-12) << "n=" << n << " worst at c=" << at;
}

INSTANTIATE_TEST_SUITE_P(FlowIndices, OctaveAccuracy,
                         ::testing::Values(0.0, 0.05, 0.2, 0.3, 1.0 / 3.0, 1.0 / 3.0 + 1e-9, 0.35, 0.5, 0.8, 1.0,
                                           1.3, 5.0 / 3.0, 2.0, 2.55, 3.0));

TEST(Octave, ClosedForms)
{
  const auto f0 = octave_form(0.0), f1 = octave_form(1.0), f53 = octave_form(5.0 / 3.0);
  for (double c : log_grid(1e-6, 1e12, 2000)) {
    EXPECT_LE(rel_err(film_integral(f0.form, c), film_integral_n0(c)), 1e-13) << "c=" << c;
    EXPECT_LE(rel_err(film_integral(f1.form, c), film_integral_n1(c)), 1e-13) << "c=" << c;
    EXPECT_LE(rel_err(film_integral(f53.form, c), squeeze_test::film_integral_n5over3(c)), 1e-13) << "c=" << c;
  }
}

TEST(Octave, BeyondTheTableAndAtItsEdges)
{
  for (double n : {0.0, 1.0 / 3.0, 0.5, 3.0}) {
    const auto s = octave_form(n);
    // past the table's last cell the far field is evaluated directly
    for (double c : {octave::C_TABLE_END, 2e12, 1e14, 1e20, 1e100})
      EXPECT_LE(rel_err(film_integral(s.form, c), film_integral_reference(n, c)), 1e-13) << "n=" << n << " c=" << c;
    // cell edges (v = 1 + c a multiple of 2^k/32): the two neighbouring cells agree
    for (int k = 0; k < 40; ++k) {
      const double v = std::ldexp(1.0, k) * (1.0 + 17.0 / 32.0);
      const double lo = film_integral(s.form, std::nextafter(v, 0.0) - 1.0);
      const double hi = film_integral(s.form, v - 1.0);
      EXPECT_LE(rel_err(lo, hi), 1e-12) << "n=" << n << " v=" << v;
    }
    EXPECT_EQ(film_integral(s.form, INFINITY), 0.0);
    EXPECT_LE(rel_err(film_integral(s.form, 0.0), 1.0 / (n + 3.0)), 1e-13);
  }
}

TEST(PaperForms, ReproduceClosedFormsWhereTheyAreExact)
{
  // B3 contains f(1, c) exactly: B = 0.25, -0.5, 0.25 (eq. 13)
  double residual = 0.0;
  const auto b3 = fit::fit_paper_form(FormKind::B3, 1.0, fit::default_c_points(), residual);
  EXPECT_NEAR(b3[0], 0.25, 1e-10);
  EXPECT_NEAR(b3[1], -0.5, 1e-10);
  EXPECT_NEAR(b3[2], 0.25, 1e-10);
  FilmForm form;
  form.kind = FormKind::B3;
  form.n = 1.0;
  std::copy(b3.begin(), b3.end(), form.coeff);
  form.b3_power = 1.0;
  for (double c : {2.0, 50.0, 1e4})
    EXPECT_LE(rel_err(film_integral(form, c), film_integral_n1(c)), 1e-10) << "c=" << c;
}

TEST(PaperForms, A5IsFairOnlyOnItsRange)
{
  // the papers' A5 fit: a few 1e-4 relative on 2 <= c <= 400 at n = 0, and wrong outside it
  double residual = 0.0;
  const auto a5 = fit::fit_paper_form(FormKind::A5, 0.5, fit::default_c_points(), residual);
  FilmForm form;
  form.kind = FormKind::A5;
  form.n = 0.5;
  std::copy(a5.begin(), a5.end(), form.coeff);
  double inside = 0.0;
  for (double c : log_grid(20, 400, 200)) inside = std::fmax(inside, rel_err(film_integral(form, c), film_integral_reference(0.5, c)));
  EXPECT_LE(inside, 0.05);
  EXPECT_GE(rel_err(film_integral(form, 0.05), film_integral_reference(0.5, 0.05)), 10.0);
  EXPECT_GE(rel_err(film_integral(form, 1e8), film_integral_reference(0.5, 1e8)), 0.5);
}
