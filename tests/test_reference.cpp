/* Reference evaluator of f(n,c) against closed forms, the hypergeometric series, GSL adaptive
   quadrature and analytic limits. SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"

#include <gtest/gtest.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_psi.h>

using namespace squeeze;
using squeeze_test::EPS;
using squeeze_test::log_grid;
using squeeze_test::rel_err;

TEST(Reference, ClosedFormN0)
{
  for (double c : log_grid(1e-6, 1e12, 400))
    EXPECT_LE(rel_err(film_integral_reference(0.0, c), film_integral_n0(c)), 32 * EPS) << "c=" << c;
}

TEST(Reference, ClosedFormN1)
{
  for (double c : log_grid(1e-6, 1e12, 400))
    EXPECT_LE(rel_err(film_integral_reference(1.0, c), film_integral_n1(c)), 16 * EPS) << "c=" << c;
}

TEST(Reference, ClosedFormN5over3)
{
  // n = 5/3: the second exponent b = 2 is an integer and the incomplete beta is elementary
  for (double c : log_grid(1e-6, 1e12, 400))
    EXPECT_LE(rel_err(film_integral_reference(5.0 / 3.0, c), squeeze_test::film_integral_n5over3(c)), 32 * EPS)
        << "c=" << c;
}

// f = 2F1(2n+1, a; a+1; -c) / (n+3), summed directly (long double) where it converges fast
static double hypergeometric_f(double n, double c)
{
  const long double alpha = 2 * n + 1, a = 0.5L * (n + 3);
  long double term = 1, sum = 1;
  for (int k = 0; k < 400; ++k) {
    term *= (alpha + k) * (a + k) / ((a + 1 + k) * (k + 1)) * (-(long double) c);
    sum += term;
    if (std::fabs((double) term) < 1e-22) break;
  }
  return (double) (sum / (n + 3));
}

TEST(Reference, HypergeometricIdentity)
{
  for (double n = 0.0; n <= 3.0001; n += 0.125)
    for (double c : {1e-6, 1e-3, 0.01, 0.1, 0.2, 0.3})
      EXPECT_LE(rel_err(film_integral_reference(n, c), hypergeometric_f(n, c)), 32 * EPS) << "n=" << n << " c=" << c;
  for (double c : {0.05, 0.25})
    EXPECT_LE(rel_err(film_integral_reference(1.0 / 3.0, c), hypergeometric_f(1.0 / 3.0, c)), 32 * EPS);
}

// GSL adaptive quadrature in the original variable t, with the peak at t = 1/sqrt(c) as a break
static double gsl_quadrature(double n, double c)
{
  struct P {
    double n, c;
  } p{n, c};
  gsl_function fn;
  fn.function = [](double t, void *v) {
    auto *q = static_cast<P *>(v);
    return std::pow(t, q->n + 2) * std::pow(1 + q->c * t * t, -(2 * q->n + 1));
  };
  fn.params = &p;
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  double pts[3] = {0.0, std::fmin(0.5, 1.0 / std::sqrt(c)), 1.0};
  double result = 0, abserr = 0;
  gsl_integration_qagp(&fn, pts, 3, 0.0, 1e-13, 1000, w, &result, &abserr);
  gsl_integration_workspace_free(w);
  return result;
}

TEST(Reference, AgainstGslAdaptiveQuadrature)
{
  for (double n : {0.05, 0.2, 0.3, 1.0 / 3.0, 0.35, 0.5, 0.75, 1.25, 1.5, 2.0, 2.5, 3.0})
    for (double c : {1e-4, 0.5, 3.0, 40.0, 1e3, 1e5})
      EXPECT_LE(rel_err(film_integral_reference(n, c), gsl_quadrature(n, c)), 1e-11) << "n=" << n << " c=" << c;
}

TEST(Reference, SmallCLimit)
{
  // f = 1/(n+3) - (2n+1) c/(n+5) + (2n+1)(2n+2)/2 c^2/(n+7) - ...
  for (double n = 0.0; n <= 3.0001; n += 0.25) {
    const double c = 1e-6;
    const double series = 1 / (n + 3) - (2 * n + 1) * c / (n + 5) + (2 * n + 1) * (2 * n + 2) / 2 * c * c / (n + 7);
    EXPECT_LE(rel_err(film_integral_reference(n, c), series), 8 * EPS) << "n=" << n;
    EXPECT_LE(rel_err(film_integral_reference(n, 0.0), 1 / (n + 3)), EPS) << "n=" << n;
  }
}

TEST(Reference, LargeCLimits)
{
  const double c = 1e12;
  // n > 1/3: f c^a -> B(a,b)/2, correction relative c^-b
  for (double n : {1.0, 1.5, 2.0, 3.0}) {
    const double a = exponent_a(n), b = exponent_b(n);
    const double beta = std::exp(std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
    EXPECT_LE(rel_err(film_integral_reference(n, c) * std::pow(c, a), beta / 2), 2 * std::pow(c, -b) + 1e-14) << "n=" << n;
  }
  // n < 1/3: f c^(2n+1) -> 1/(1-3n), correction relative c^b
  for (double n : {0.0, 0.1, 0.2}) {
    const double b = exponent_b(n);
    EXPECT_LE(rel_err(film_integral_reference(n, c) * std::pow(c, 2 * n + 1), 1 / (1 - 3 * n)), 4 * std::pow(c, b) + 1e-14)
        << "n=" << n;
  }
  // n = 1/3: f = c^(-5/3) [(ln c)/2 + (psi(1) - psi(5/3))/2] + O(c^(-8/3) ln c): the log term
  const double n = 1.0 / 3.0;
  const double expected = std::pow(c, -5.0 / 3.0) * 0.5 * (std::log(c) + gsl_sf_psi(1.0) - gsl_sf_psi(5.0 / 3.0));
  EXPECT_LE(rel_err(film_integral_reference(n, c), expected), 1e-11);
}

TEST(Reference, ContinuousAcrossOneThird)
{
  // the large-c law changes at n = 1/3, but f is smooth in n there
  for (double c : {1.0, 100.0, 1e6, 1e12}) {
    const double f0 = film_integral_reference(1.0 / 3.0, c);
    const double fm = film_integral_reference(1.0 / 3.0 - 1e-7, c);
    const double fp = film_integral_reference(1.0 / 3.0 + 1e-7, c);
    // no kink: the two first differences agree to O(delta^2 (ln c)^2); the slope d ln f/dn is at
    // most ~2 ln c
    EXPECT_LE(std::fabs((fp - f0) - (f0 - fm)) / f0, 1e-13 + 4e-14 * std::pow(1 + std::log(c), 2)) << "c=" << c;
    EXPECT_LE(std::fabs(fp - fm) / f0, 1e-7 * 4 * (1 + std::log(c))) << "c=" << c;
  }
}
