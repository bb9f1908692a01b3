/* squeeze-powerlaw fitter: how each form's coefficients are made.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "fit_forms.h"

#include <gsl/gsl_multifit.h>
#include <gsl/gsl_sf_psi.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace squeeze {
namespace fit {

std::vector<double> default_c_points()
{
  std::vector<double> c;
  for (int k = 1; k <= 20; ++k) c.push_back(20.0 * k);
  return c;
}

std::vector<double> paper_x1_points()
{
  return {2, 5, 10, 15, 20, 30, 40, 50, 60, 80, 100, 120, 150, 180, 200, 240, 280, 320, 360, 400};
}

// basis functions of the paper forms, eqs. (7), (8), (12) of Huang & Xu (2002)
static std::vector<double> paper_basis(FormKind kind, double n, double c)
{
  switch (kind) {
    case FormKind::A5:
      return {1 / c, std::pow(c, -1.5), std::pow(c, -2), std::pow(c, -3), std::pow(c, -4)};
    case FormKind::A4:
      return {1 / c, std::pow(c, -1.5), std::pow(c, -2), std::pow(c, -3)};
    case FormKind::B3:
      return {1 / (c * c), 1 / (c * c * std::pow(1 + c, 2 * n - 1)), 1 / (c * c * std::pow(1 + c, 2 * n))};
    default: break;
  }
  throw std::invalid_argument("not a least-squares form");
}

std::vector<double> fit_paper_form(FormKind kind, double n, const std::vector<double> &c_points,
                                   double &residual, bool relative)
{
  const std::size_t m = c_points.size();
  const std::size_t p = static_cast<std::size_t>(form_row_length(kind));
  if (m < p) throw std::invalid_argument("form needs at least " + std::to_string(p) + " c points");
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> X(gsl_matrix_alloc(m, p), gsl_matrix_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> y(gsl_vector_alloc(m), gsl_vector_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> w(gsl_vector_alloc(m), gsl_vector_free);
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> coef(gsl_vector_alloc(p), gsl_vector_free);
  std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)> cov(gsl_matrix_alloc(p, p), gsl_matrix_free);
  std::vector<double> f(m);
  for (std::size_t i = 0; i < m; ++i) {
    f[i] = film_integral_reference(n, c_points[i]);
    const auto row = paper_basis(kind, n, c_points[i]);
    for (std::size_t j = 0; j < p; ++j) gsl_matrix_set(X.get(), i, j, row[j]);
    gsl_vector_set(y.get(), i, f[i]);
    // absolute (the papers' method: reproduces their n = 0 row) or relative (weights 1/f^2:
    // f spans orders of magnitude over 2 <= c <= 400, and a force needs relative accuracy)
    gsl_vector_set(w.get(), i, relative ? 1.0 / (f[i] * f[i]) : 1.0);
  }
  std::unique_ptr<gsl_multifit_linear_workspace, decltype(&gsl_multifit_linear_free)> work(
      gsl_multifit_linear_alloc(m, p), gsl_multifit_linear_free);
  double chisq = 0.0;
  gsl_multifit_wlinear(X.get(), w.get(), y.get(), coef.get(), cov.get(), &chisq, work.get());
  std::vector<double> out(p);
  for (std::size_t j = 0; j < p; ++j) out[j] = gsl_vector_get(coef.get(), j);
  double sum = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const auto row = paper_basis(kind, n, c_points[i]);
    double model = 0.0;
    for (std::size_t j = 0; j < p; ++j) model += out[j] * row[j];
    sum += (model / f[i] - 1.0) * (model / f[i] - 1.0);
  }
  residual = std::sqrt(sum / m);
  return out;
}

/* ----------------------------------------------------------------------
   OCTAVE far field. With y = 1/(1+c) = u/(1+u),
     f = (1/2) c^-a [B(a,b) - y^b S(y)],  S(y) = sum_k (1-a)_k y^k / (k! (b+k)),
   so f = u^a [P + Q L_b] with L_b = (u^b - 1)/b and
     Q = b H = -(1/2) (1+u)^-b [1 + b S1(y)],          S1 = S - 1/b (terms k >= 1)
     P = B/2 + H = (1/2) [(E(b) - (1+u)^-b)/b - (1+u)^-b S1(y)],   B(a,b) = E(b)/b,
   E(b) = Gamma(a) Gamma(1+b) / Gamma(a+b). Both stay finite at b = 0 (n = 1/3), where
   (E - 1)/b -> psi(1) - psi(a) and (1 - (1+u)^-b)/b -> log1p(u); near b = 0 the log-gamma
   difference is summed as its Taylor series in b (polygamma values) to avoid cancellation.
------------------------------------------------------------------------- */

static double series_s1(double a, double b, double y)
{
  double term = 1.0, sum = 0.0;
  for (int k = 1; k < 200; ++k) {
    term *= (1.0 - a + k - 1) / k * y;    // (1-a)_k y^k / k!
    const double add = term / (b + k);
    sum += add;
    if (std::fabs(add) < 1e-18 * std::fabs(sum) || term == 0.0) break;
  }
  return sum;
}

// (E(b) - 1) / b with E(b) = Gamma(a) Gamma(1+b) / Gamma(a+b)
static double gamma_ratio_m1_over_b(double a, double b)
{
  if (std::fabs(b) < 0.05) {
    // Delta/b = sum_j b^(j-1)/j! [psi^(j-1)(1) - psi^(j-1)(a)]
    double delta_over_b = 0.0, bpow = 1.0, fact = 1.0;
    for (int j = 1; j <= 18; ++j) {
      fact *= j;
      const double d = (j == 1) ? gsl_sf_psi(1.0) - gsl_sf_psi(a) : gsl_sf_psi_n(j - 1, 1.0) - gsl_sf_psi_n(j - 1, a);
      delta_over_b += bpow / fact * d;
      bpow *= b;
    }
    const double delta = b * delta_over_b;
    const double expm1_ratio = (delta == 0.0) ? 1.0 : std::expm1(delta) / delta;
    return delta_over_b * expm1_ratio;
  }
  const double delta = std::lgamma(a) + std::lgamma(1.0 + b) - std::lgamma(a + b);
  return std::expm1(delta) / b;
}

double far_q_exact(double n, double u)
{
  const double a = exponent_a(n), b = exponent_b(n);
  const double y = u / (1.0 + u);
  return -0.5 * std::exp(-b * std::log1p(u)) * (1.0 + b * series_s1(a, b, y));
}

double far_p_exact(double n, double u)
{
  const double a = exponent_a(n), b = exponent_b(n);
  const double y = u / (1.0 + u);
  const double l1p = std::log1p(u);
  const double one_minus_pow_over_b = (b == 0.0) ? l1p : -std::expm1(-b * l1p) / b;
  return 0.5 * (gamma_ratio_m1_over_b(a, b) + one_minus_pow_over_b - std::exp(-b * l1p) * series_s1(a, b, y));
}

std::vector<double> fit_octave_row(double n, double &residual)
{
  using namespace octave;
  std::vector<double> row;
  row.reserve(ROW_LENGTH);
  residual = 0.0;
  // near field: reference values at 32 Chebyshev points per piece, series truncated to 16 terms
  for (int piece = 0; piece < NEAR_PIECES; ++piece) {
    double lo, hi;
    near_piece_bounds(piece, lo, hi);
    auto g = [&](double x) {
      const double v = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x;
      return film_integral_reference(n, v - 1.0);
    };
    const auto cheb = chebyshev_coefficients(g, 2 * NEAR_COEFFS);
    for (int k = 0; k < NEAR_COEFFS; ++k) row.push_back(cheb[k]);
    for (int k = NEAR_COEFFS; k < 2 * NEAR_COEFFS; ++k)
      residual = std::fmax(residual, std::fabs(cheb[k] / cheb[0]));
  }
  // far field: P and Q on u in [0, 1/15]
  for (int which = 0; which < 2; ++which) {
    auto g = [&](double x) {
      const double u = 0.5 * FAR_U_MAX * (x + 1.0);
      return which == 0 ? far_p_exact(n, u) : far_q_exact(n, u);
    };
    const auto cheb = chebyshev_coefficients(g, 2 * FAR_COEFFS);
    double scale = 0.0;
    for (int k = 0; k < 2 * FAR_COEFFS; ++k) scale = std::fmax(scale, std::fabs(cheb[k]));
    for (int k = 0; k < FAR_COEFFS; ++k) row.push_back(cheb[k]);
    for (int k = FAR_COEFFS; k < 2 * FAR_COEFFS; ++k)
      if (scale > 0) residual = std::fmax(residual, std::fabs(cheb[k]) / scale);
  }
  return row;
}

ErrorReport measure_error(const FilmForm &form, double c_lo, double c_hi, int points)
{
  ErrorReport rep;
  const double l0 = std::log(c_lo), l1 = std::log(c_hi);
  const double golden = 0.6180339887498949;    // irrational offset: no fit node, no cell edge
  for (int i = 0; i < points; ++i) {
    const double frac = (i + std::fmod(golden * (i + 1), 1.0)) / points;
    const double c = std::fmin(c_hi, std::exp(l0 + (l1 - l0) * frac));
    const double ref = film_integral_reference(form.n, c);
    const double got = film_integral(form, c);
    const double err = std::fabs(got / ref - 1.0);
    if (!(err <= rep.max_rel_error)) {
      rep.max_rel_error = std::isnan(err) ? INFINITY : err;
      rep.at_c = c;
      if (std::isnan(err)) return rep;
    }
  }
  return rep;
}

std::vector<double> parse_list(const std::string &text, const std::string &option)
{
  auto number = [&](const std::string &tok) {
    const auto slash = tok.find('/');
    if (slash != std::string::npos && tok.find(':') == std::string::npos) {
      // a fraction such as 1/3 or 5/3, for the flow indices where the large-c law changes
      char *e1 = nullptr, *e2 = nullptr;
      const std::string num = tok.substr(0, slash), den = tok.substr(slash + 1);
      const double p = std::strtod(num.c_str(), &e1), q = std::strtod(den.c_str(), &e2);
      if (!num.empty() && !den.empty() && *e1 == '\0' && *e2 == '\0' && q != 0.0) return p / q;
      throw std::invalid_argument(option + ": expected a number or a fraction P/Q, got '" + tok + "'");
    }
    char *end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(x))
      throw std::invalid_argument(option + ": expected a number, got '" + tok + "' in '" + text + "'");
    return x;
  };
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    const auto p1 = text.find(':'), p2 = text.find(':', p1 + 1);
    if (p2 == std::string::npos)
      throw std::invalid_argument(option + ": a range is FIRST:LAST:STEP, got '" + text + "'");
    const double first = number(text.substr(0, p1)), last = number(text.substr(p1 + 1, p2 - p1 - 1));
    const double step = number(text.substr(p2 + 1));
    if (!(step > 0) || last < first)
      throw std::invalid_argument(option + ": range '" + text + "' needs STEP > 0 and LAST >= FIRST");
    const int count = static_cast<int>(std::floor((last - first) / step + 1e-9)) + 1;
    for (int k = 0; k < count; ++k) {
      const double x = first + k * step;
      out.push_back(std::round(x * 1e12) / 1e12);    // 0.1*3 -> 0.3, as users typed it
    }
    return out;
  }
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const auto tok = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    out.push_back(number(tok));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}    // namespace fit
}    // namespace squeeze
