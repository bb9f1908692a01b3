/* squeeze_pair.h against eq. (1) typed out here from the papers, not from the core: geometry
   (R1 != R2), film radius and ratio, gap floor, overlap, sign; damping at V = 0 for every n.
   SPDX-License-Identifier: GPL-2.0-or-later */
#include "test_helpers.h"
#include "squeeze_dispatch.h"
#include "squeeze_pair.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace squeeze;
using squeeze_test::rel_err;

namespace {

constexpr double MY_PI = 3.141592653589793;

struct Case {
  double R1, R2, r, n, K, smin, vrel;    // vrel: (v_i - v_j) along x_i - x_j (> 0: separating)
  FilmMode mode;
  double film;    // B for RADIUS, x for RATIO
};

// Eq. (1) of Huang & Xu (2002) for two spheres at centre distance r: everything typed from the
// paper, with std::pow and f by the reference quadrature. Returns the force on sphere i along
// the unit vector from j to i (> 0 pushes i away from j).
double eq1_force_on_i(const Case &k, double vreg = 0.0)
{
  const double R = 1.0 / (1.0 / (2.0 * k.R1) + 1.0 / (2.0 * k.R2));
  const double s = k.r - k.R1 - k.R2;
  double s0 = s;
  if (s0 < k.smin) s0 = k.smin;
  if (s0 < 1e-9 * R) s0 = 1e-9 * R;
  const double B =
      k.mode == FilmMode::IMMERSED ? R : (k.mode == FilmMode::RADIUS ? k.film : k.film * R);
  const double c = B * B / (R * s0);
  const double V = -k.vrel;    // approach speed
  const double speed = std::fabs(V);
  const double law = speed < vreg ? speed * std::pow(vreg, k.n - 1.0) : std::pow(speed, k.n);
  const double pre = k.n == 0.0 ? 1.0 : std::pow((2.0 * k.n + 1.0) / k.n, k.n);
  const double F = 2.0 * MY_PI * k.K * pre * law * std::pow(B, k.n + 3.0) /
      std::pow(s0, 2.0 * k.n + 1.0) * film_integral_reference(k.n, c);
  return V > 0 ? F : -F;
}

PairParams params_for(const Case &k, const FilmForm &form, double vreg = 0.0)
{
  PairParams p;
  p.n = k.n;
  p.prefactor = force_prefactor(k.K, k.n);
  p.gapcut = 10.0;
  p.smin = k.smin;
  p.set_vreg(vreg);
  p.film_abs = k.mode == FilmMode::RADIUS ? k.film : 0.0;
  p.film_rel = k.mode == FilmMode::IMMERSED ? 1.0 : (k.mode == FilmMode::RATIO ? k.film : 0.0);
  p.form = form;
  return p;
}

// force on i along del / r, from pair_fpair along a line of centres that is not an axis
double pair_force_on_i(const Case &k, const PairParams &p, double tangential = 0.7)
{
  const double dir[3] = {0.48, -0.6, 0.64};    // unit vector
  double del[3], dv[3];
  for (int d = 0; d < 3; ++d) {
    del[d] = k.r * dir[d];
    dv[d] = k.vrel * dir[d];
  }
  // a tangential relative velocity, which must not change the force
  const double tang[3] = {0.8, 0.64, 0.0};    // orthogonal to dir
  for (int d = 0; d < 3; ++d) dv[d] += tangential * tang[d];
  double dvdx = 0.0;
  for (int d = 0; d < 3; ++d) dvdx += dv[d] * del[d];
  const double fpair = pair_fpair<FormKind::EXACT>(p, k.r, k.R1, k.R2, dvdx);
  // F_i = fpair * del; its component along dir
  double along = 0.0;
  for (int d = 0; d < 3; ++d) along += fpair * del[d] * dir[d];
  return along;
}

}    // namespace

TEST(Pair, MatchesEquationOneTypedOut)
{
  const FilmForm exact = make_exact_form(0.0).form;
  const Case cases[] = {
      // unequal radii, immersed film, approaching and separating
      {1.0, 3.0, 4.05, 0.5, 1.3, 0.0, -0.2, FilmMode::IMMERSED, 0.0},
      {1.0, 3.0, 4.05, 0.5, 1.3, 0.0, +0.2, FilmMode::IMMERSED, 0.0},
      {0.4, 2.5, 2.93, 1.0, 0.7, 0.0, -1.5, FilmMode::IMMERSED, 0.0},
      {2.0, 0.5, 2.6, 1.5, 2.0, 0.0, -0.05, FilmMode::IMMERSED, 0.0},
      {1.0, 1.0, 2.001, 0.0, 1.0, 0.0, -0.3, FilmMode::IMMERSED, 0.0},
      {1.0, 1.0, 2.3, 3.0, 1.0, 0.0, -0.3, FilmMode::IMMERSED, 0.0},
      // fixed film radius, film ratio
      {1.0, 2.0, 3.01, 0.7, 1.1, 0.0, -0.4, FilmMode::RADIUS, 0.5},
      {1.0, 2.0, 3.01, 1.0 / 3.0, 1.1, 0.0, -0.4, FilmMode::RATIO, 0.3},
      {1.5, 0.5, 2.0004, 1.2, 0.9, 0.0, 0.6, FilmMode::RATIO, 2.0},
      // gap below smin: evaluated at smin; overlap likewise
      {1.0, 3.0, 4.0 + 1e-5, 0.5, 1.0, 1e-3, -0.2, FilmMode::IMMERSED, 0.0},
      {1.0, 3.0, 4.0 - 0.01, 0.5, 1.0, 1e-3, -0.2, FilmMode::IMMERSED, 0.0},
      // smin = 0: the floor 1e-9 R, also on overlap
      {1.0, 3.0, 4.0 - 0.01, 1.0, 1.0, 0.0, -0.2, FilmMode::IMMERSED, 0.0},
      {1.0, 3.0, 4.0 + 1e-12, 0.8, 1.0, 0.0, 0.2, FilmMode::RADIUS, 0.2},
  };
  for (const Case &k : cases) {
    FilmForm form = exact;
    form.n = k.n;
    const PairParams p = params_for(k, form);
    const double want = eq1_force_on_i(k);
    const double got = pair_force_on_i(k, p);
    EXPECT_LE(rel_err(got, want), 1e-13)
        << "R1=" << k.R1 << " R2=" << k.R2 << " r=" << k.r << " n=" << k.n << " vrel=" << k.vrel
        << " got " << got << " want " << want;
    // repulsive on approach, attractive on separation
    EXPECT_EQ(got > 0, k.vrel < 0);
  }
}

TEST(Pair, LowSpeedLawAndRestAndSymmetry)
{
  const FilmForm exact = make_exact_form(0.5).form;
  Case k{1.0, 2.0, 3.02, 0.5, 1.0, 0.0, -1e-4, FilmMode::IMMERSED, 0.0};
  const PairParams p = params_for(k, exact, 1e-2);
  EXPECT_LE(rel_err(pair_force_on_i(k, p), eq1_force_on_i(k, 1e-2)), 1e-12);
  // no normal motion: no force; tangential motion alone gives none beyond its rounding
  const double moving = std::fabs(pair_force_on_i(k, p));
  k.vrel = 0.0;
  EXPECT_EQ(pair_force_on_i(k, p, 0.0), 0.0);
  EXPECT_LE(std::fabs(pair_force_on_i(k, p)), 1e-9 * moving);
  // swapping i and j gives the opposite force on the same pair (F_j = -F_i)
  const double fij = pair_fpair<FormKind::EXACT>(p, 3.02, 1.0, 2.0, -0.01 * 3.02);
  const double fji = pair_fpair<FormKind::EXACT>(p, 3.02, 2.0, 1.0, -0.01 * 3.02);
  EXPECT_EQ(fij, fji);
}

TEST(Pair, OctaveKernelAgreesWithTheTypedOutForce)
{
  // the kernel path the styles run (OCTAVE table), at gaps from c = 15 to 1e9
  for (double n : {0.25, 1.0, 1.7}) {
    const auto store = squeeze_test::octave_form(n);
    for (double s : {0.1, 1e-3, 1e-6, 2e-9}) {
      const Case k{1.0, 3.0, 4.0 + s, n, 1.0, 0.0, -0.3, FilmMode::IMMERSED, 0.0};
      PairParams p = params_for(k, store.form);
      const double fpair = pair_fpair<FormKind::OCTAVE>(p, k.r, k.R1, k.R2, k.vrel * k.r);
      EXPECT_LE(rel_err(fpair * k.r, eq1_force_on_i(k)), 1e-12) << "n=" << n << " s=" << s;
    }
  }
}

// The loop's two stages with the power each n takes (stage 2: sqrt, x sqrt x, the per-n table),
// against eq. (1) in logarithms, typed out here: speeds 1e-12 to 1e6, gaps from the 1e-9 R floor
// to 0.5 R, micron spheres in SI units, and spheres of 1e140 whose x^n is below the double range
// while the force is not (stage 2's logarithms)
TEST(Pair, EveryPowerAgreesWithEquationOneInLogarithms)
{
  auto logs_force = [](const Case &k, double R, double s0) {
    const double V = std::fabs(k.vrel), c = R / s0;    // immersed: B = R
    const double pre = std::pow((2.0 * k.n + 1.0) / k.n, k.n);
    return std::exp(std::log(2.0 * MY_PI * k.K * pre) + k.n * std::log(V) +
                    (k.n + 3.0) * std::log(R) - (2.0 * k.n + 1.0) * std::log(s0) +
                    std::log(film_integral_reference(k.n, c)));
  };
  auto check = [&](double n, auto pow_tag) {
    constexpr PowKind P = decltype(pow_tag)::value;
    const auto store = squeeze_test::octave_form(n);
    auto one = [&](double a, double gap, double V, double K) {
      const Case k{a, a, 2.0 * a + gap, n, K, 0.0, -V, FilmMode::IMMERSED, 0.0};
      PairParams p = params_for(k, store.form);
      p.gapcut = INFINITY;
      const double fpair = pair_fpair<FormKind::OCTAVE, P>(p, k.r, a, a, k.vrel * k.r);
      const double s = k.r - 2.0 * a;    // the gap the pair sees (exact: Sterbenz)
      const double s0 = s > 1e-9 * a ? s : 1e-9 * a;
      EXPECT_LE(rel_err(fpair * k.r, logs_force(k, a, s0)), 2e-12)
          << "n=" << n << " a=" << a << " gap=" << gap << " V=" << V;
    };
    for (double V : {1e-12, 1e-6, 0.3, 1e6})
      for (double gap_over_a : {0.0, 1e-9, 1e-5, 1e-2, 0.5}) {
        one(1.0, gap_over_a, V, 1.3);             // reduced units
        one(1e-6, 1e-6 * gap_over_a, V, 1e-3);    // micron spheres in water-like SI units
      }
    // x^n = (V / (1e-9)^2 / 1e140)^n under 1e-308 for n = 2.2, the force about 1e-70
    if (n > 2.0) one(1e140, 0.0, 1e-30, 1.0);
  };
  check(0.35, PowTag<PowKind::TABLE>());
  check(0.5, PowTag<PowKind::HALF>());
  check(1.0, PowTag<PowKind::ONE>());
  check(1.5, PowTag<PowKind::THREE_HALVES>());
  check(2.2, PowTag<PowKind::TABLE>());
}

TEST(Pair, DampingCoefficientAtRestForEveryN)
{
  // dF/dV at V = 0 against the slope of F = A V^n (linear below vreg) from one side
  const double A = 2.5;
  for (int k = 0; k <= 60; ++k) {
    const double n = 0.05 * k;
    for (double vreg : {0.0, 1e-2}) {
      const double got = damping_coefficient(0.0, 0.0, n, vreg, A);
      auto force = [&](double V) {
        return V < vreg ? A * V * std::pow(vreg, n - 1.0) : A * std::pow(V, n);
      };
      if (vreg > 0.0) {
        const double h = 1e-9;
        EXPECT_LE(rel_err(got, force(h) / h), 1e-12) << "n=" << n << " vreg=" << vreg;
      } else if (n < 1.0) {
        EXPECT_TRUE(std::isinf(got)) << "n=" << n;    // V^n has a vertical tangent
      } else {
        // the difference quotient converges like h^(n-1): compare at two h
        const double slope = force(1e-12) / 1e-12;
        if (n == 1.0)
          EXPECT_DOUBLE_EQ(got, A) << "finite at n = 1";
        else
          EXPECT_LE(std::fabs(got - slope),
                    std::fmax(1e-12 * A, 2.0 * A * std::pow(1e-12, n - 1.0)))
              << "n=" << n;
        EXPECT_TRUE(std::isfinite(got));
      }
    }
  }
  // above rest: n F / V on the power law, F / V on the linear law
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 4.0, 0.5, 0.0, 0.0), 0.25);
  EXPECT_DOUBLE_EQ(damping_coefficient(2.0, 0.5, 0.5, 1.0, 0.0), 4.0);
}
