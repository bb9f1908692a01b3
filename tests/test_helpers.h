/* Shared helpers of the core tests. SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_TEST_HELPERS_H
#define SQUEEZE_TEST_HELPERS_H

#include "fit_forms.h"
#include "squeeze_coeffs.h"

#include <cmath>
#include <limits>
#include <vector>

namespace squeeze_test {

constexpr double EPS = std::numeric_limits<double>::epsilon();

inline double rel_err(double got, double want) { return std::fabs(got / want - 1.0); }

// log-spaced c values over [lo, hi] with an irrational offset (no fit nodes, no cell edges)
inline std::vector<double> log_grid(double lo, double hi, int count)
{
  std::vector<double> c;
  for (int i = 0; i < count; ++i) {
    const double frac = (i + 0.5 + 0.3819660112501051 * std::sin(i * 1.7)) / count;
    c.push_back(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * frac));
  }
  return c;
}

// OCTAVE form for n made by the fitter, as a pair style would get it from a file
inline squeeze::FilmFormStore octave_form(double n)
{
  squeeze::CoeffEntry e;
  e.n = n;
  double residual = 0.0;
  e.values = squeeze::fit::fit_octave_row(n, residual);
  return squeeze::make_film_form(squeeze::FormKind::OCTAVE, e);
}

// f(5/3, c): b = 2, B(x; a, 2) = x^a/a - x^(a+1)/(a+1), so f = (1+c)^-a (1/a - x/(a+1)) / 2
inline double film_integral_n5over3(double c)
{
  const double a = 7.0 / 3.0, x = c / (1.0 + c);
  return 0.5 * std::pow(1.0 + c, -a) * (1.0 / a - x / (a + 1.0));
}

}    // namespace squeeze_test

#endif
