/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the squeeze force between one pair of spheres, as the pair styles evaluate it.
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS, like squeeze_core.h: the CPU style (pair_squeeze_powerlaw.cpp)
   and the Kokkos style call the same pair_fpair<KIND>() on the same PairParams, so the geometry
   (effective radius, film radius, gap floor, sign) is written once, next to the physics core.

   For spheres i, j with radii R1, R2 at distance r, relative position del = x_i - x_j and
   relative velocity dv = v_i - v_j:
     R   = 2 R1 R2 / (R1 + R2)                  (1/R = 1/(2 R1) + 1/(2 R2), core eq. 4)
     s   = r - (R1 + R2)                        surface gap; no force for s > gapcut
     s0  = max(s, smin, SMIN_FLOOR * R)         gap the film is evaluated at (overlap included)
     B   = film_abs + film_rel * R              film radius: immersed (0, 1), radius B (B, 0),
                                                ratio x (0, x)
     V   = -(dv . del) / r                      approach speed, > 0 when the gap closes
     |F| = squeeze_force(prefactor, f(n, c), |V|, vreg, n, B, s0),  c = B^2 / (R s0)
   The force on i is F_i = fpair * del with fpair = sign(V) |F| / r: repulsive on approach,
   attractive on separation, zero at V = 0; F_j = -F_i exactly.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_PAIR_H
#define SQUEEZE_PAIR_H

#include "squeeze_core.h"

namespace squeeze {

// Gaps are never evaluated below this fraction of R, so that smin = 0 with overlapping spheres
// still gives a finite force (c = 1e9 for an immersed film: inside the OCTAVE table).
static constexpr double SMIN_FLOOR = 1e-9;

enum class FilmMode : int { IMMERSED = 0, RADIUS = 1, RATIO = 2 };

// Every per-type-pair constant of the hot loop, filled once in init_one(). Plain data, so that
// the Kokkos style can copy it into a device view (form.cells must then point to device memory).
struct PairParams {
  double prefactor = 0.0;    // 2 pi K ((2n+1)/n)^n
  double n = 0.0;            // flow index
  double gapcut = 0.0;       // no force for surface gaps above this
  double smin = 0.0;         // gaps below are evaluated at smin (the SMIN_FLOOR R floor applies too)
  double vreg = 0.0;         // approach speeds below follow the linear law matched at vreg
  double film_abs = 0.0;     // film radius B = film_abs + film_rel * R
  double film_rel = 1.0;
  FilmForm form;             // f(n, c) evaluator for this n
};

// f(n, c) for the form chosen at compile time; EXACT is the host-only reference evaluator.
template <FormKind KIND> SQUEEZE_FUNCTION double pair_film_integral(const FilmForm &form, double c)
{
  if (KIND == FormKind::EXACT) return film_integral_reference(form.n, c);
  return film_integral<KIND>(form, c);
}

// Effective radius R = 2 R1 R2 / (R1 + R2)
SQUEEZE_FUNCTION double effective_radius(double radi, double radj) { return 2.0 * radi * radj / (radi + radj); }

// x^n for the flow indices a scene is likely to use, chosen once per compute(): std::pow costs
// more than the rest of a pair's force together; sqrt and products do not.
enum class PowKind : int { GENERAL = 0, HALF = 1, ONE = 2, THREE_HALVES = 3 };

template <PowKind P> SQUEEZE_FUNCTION double power_n(double x, double n)
{
  if (P == PowKind::HALF) return std::sqrt(x);
  if (P == PowKind::ONE) return x;
  if (P == PowKind::THREE_HALVES) return x * std::sqrt(x);
  return std::pow(x, n);
}

// the PowKind that evaluates x^n exactly as written for this n (GENERAL: any n)
inline PowKind pow_kind_for(double n)
{
  if (n == 0.5) return PowKind::HALF;
  if (n == 1.0) return PowKind::ONE;
  if (n == 1.5) return PowKind::THREE_HALVES;
  return PowKind::GENERAL;
}

// fpair such that the force on i is fpair * (x_i - x_j), for a pair already known to be inside
// gapcut; r: centre distance, dvdx = (v_i - v_j) . (x_i - x_j). P must match p.n (or GENERAL).
// The product is squeeze_force() of the core with its divisions shared (1/s0 once): four
// independent divisions per pair instead of seven (merging them into fewer reciprocals lengthens
// the dependency chain and measured slower); where an intermediate over- or underflows, the
// core's geometric_factor() (logarithms) decides.
template <FormKind KIND, PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double pair_fpair(const PairParams &p, double r, double radi, double radj, double dvdx)
{
  const double rinv = 1.0 / r;
  const double vn = -dvdx * rinv;    // approach speed
  if (vn == 0.0) return 0.0;
  const double rsum = radi + radj;
  const double R = 2.0 * radi * radj / rsum;
  const double gap = r - rsum;
  const double floor = p.smin > SMIN_FLOOR * R ? p.smin : SMIN_FLOOR * R;
  const double s0 = gap > floor ? gap : floor;
  const double B = p.film_abs + p.film_rel * R;
  const double inv_s0 = 1.0 / s0;
  const double w = B * inv_s0;       // B / s0
  const double c = w * (B / R);      // film_parameter(B, R, s0)
  const double f = pair_film_integral<KIND>(p.form, c);
  const double speed = vn > 0.0 ? vn : -vn;
  const bool linear = speed < p.vreg;
  // geometric_factor(speed, vreg, n, B, s0) = (V w / s0)^n w B^2, linear below vreg
  double g = power_n<P>((linear ? p.vreg : speed) * w * inv_s0, p.n) * w * (B * B);
  if (!(g < INFINITY) || g == 0.0) g = geometric_factor(speed, p.vreg, p.n, B, s0);
  else if (linear) g *= speed / p.vreg;
  const double F = p.prefactor * f * g;
  return (vn > 0.0 ? F : -F) * rinv;
}

}    // namespace squeeze

#endif
