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
   attractive on separation, zero at V = 0; F_j = -F_i exactly. The stable mode replaces F by one
   coupled implicit step over all pairs once all other forces are known (squeeze_implicit.h; its
   per-pair input: pair_damper_coefficient).
------------------------------------------------------------------------- */

#ifndef SQUEEZE_PAIR_H
#define SQUEEZE_PAIR_H

#include "squeeze_core.h"
#include "squeeze_damper.h"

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
  double smin = 0.0;    // gaps below are evaluated at smin (the SMIN_FLOOR R floor applies too)
  double vreg = 0.0;    // approach speeds below follow the linear law matched at vreg
  double vreg_power = 0.0;    // vreg^(n-1) (0 for vreg = 0): the linear law's slope per unit A,
                              // which the stable mode's pair build would otherwise take per pair
  int vreg_auto = 0;          // 1: linear law below the speed at which the pair would stop within
                              // one step (the n < 1 default; see pair_force)
  double film_abs = 0.0;      // film radius B = film_abs + film_rel * R
  double film_rel = 1.0;
  FilmForm form;    // f(n, c) evaluator for this n

  // vreg with its power (n set first)
  void set_vreg(double v)
  {
    vreg = v;
    vreg_power = vreg_power_for(v, n);
  }
};

// f(n, c) for the form chosen at compile time. EXACT, the host-only reference evaluator, is a
// specialisation of its own, so that a device build never sees a call to host code.
template <FormKind KIND> struct PairFilmIntegral {
  SQUEEZE_FUNCTION static double eval(const FilmForm &form, double c)
  {
    return film_integral<KIND>(form, c);
  }
};
template <> struct PairFilmIntegral<FormKind::EXACT> {
  static double eval(const FilmForm &form, double c) { return film_integral_reference(form.n, c); }
};
template <FormKind KIND> SQUEEZE_FUNCTION double pair_film_integral(const FilmForm &form, double c)
{
  return PairFilmIntegral<KIND>::eval(form, c);
}

// What a pair's force depends on besides the parameters; filled by pair_film() and pair_force()
struct PairGeometry {
  double rinv = 0.0;      // 1 / r
  double vn = 0.0;        // approach speed, > 0 when the gap closes
  double gap = 0.0;       // surface gap r - R1 - R2 (negative on overlap)
  double floor = 0.0;     // gaps are evaluated at no less than this: max(smin, SMIN_FLOOR R)
  double s0 = 0.0;        // the gap the film is evaluated at: max(gap, floor)
  double inv_s0 = 0.0;    // 1 / s0
  double B = 0.0;         // film radius
  double c = 0.0;         // film parameter B^2 / (R s0) (pair_force: 0 where V = 0, not evaluated)
  int capped = 0;         // 1: vreg auto capped the force at |V| / inv_stop_rate (the linear law)
};

// The pair's film at centre distance r: every field of geo but vn and capped. The latency of this
// chain counts more than its number of operations: 1/r and 1/s0 are two divisions that run side
// by side, not one shared reciprocal that would wait for s0.
SQUEEZE_FUNCTION void pair_film(const PairParams &p, double r, double radi, double radj,
                                PairGeometry &geo)
{
  geo.rinv = 1.0 / r;
  const double rsum = radi + radj;
  const double R = 2.0 * radi * radj / rsum;    // 1/R = 1/(2 R1) + 1/(2 R2)
  geo.gap = r - rsum;
  geo.floor = p.smin > SMIN_FLOOR * R ? p.smin : SMIN_FLOOR * R;
  geo.s0 = geo.gap > geo.floor ? geo.gap : geo.floor;
  geo.inv_s0 = 1.0 / geo.s0;
  geo.B = p.film_abs + p.film_rel * R;
  // film_parameter(B, R, s0) = (B / s0) (B / R); B / R = film_rel for an immersed or ratio film
  geo.c = (geo.B * geo.inv_s0) * (p.film_abs == 0.0 ? p.film_rel : geo.B / R);
}

// A pair's force in two stages. The first does everything but the polynomials of f(n, c)'s table
// cell and of x^n; the second evaluates them and applies sign and cap. pair_force() runs both; the
// CPU loop runs the first for all of an atom's partners inside gapcut and the second with the
// forces' scatter, so that the table loads and polynomials of many pairs overlap: both stages one
// after the other are a chain of about 90 cycles per pair, longer than an out-of-order core can
// cover with the next pairs' work.
// Plain data without initializers (pair_force_stage() sets every field), so that the loop's
// block of them costs nothing to declare. CAP (template parameter of both stages): whether the cap
// of vreg auto is tested at all; a loop over a run without vreg auto leaves it out (false), which
// saves 6% of a pair's time (two stores and loads, a multiply and a compare per pair).
struct PairForceStage {
  const double *cell;    // f = estrin7(cell, t); nullptr: f is in scale already
  double t;
  double scale;            // the force is scale x^n f, signed: > 0 repulsive (on approach)
  double cap_speed;        // vreg auto: its magnitude is at most cap_speed / inv_stop_rate
  double inv_stop_rate;    // (0: no cap), tested as F inv_stop_rate > cap_speed: no division;
                           // both 0 where CAP is false
  double x;                // the power's argument (geometric_terms) where pow_in_stage_2(P)
};

// Where stage 2 takes the power: not for ONE (no power) nor GENERAL (std::pow, for comparisons)
SQUEEZE_FUNCTION constexpr bool pow_in_stage_2(PowKind P)
{
  return P == PowKind::HALF || P == PowKind::THREE_HALVES || P == PowKind::TABLE;
}

// Stage 1 for a pair already known to be inside gapcut; r: centre distance, dvdx = (v_i - v_j) .
// (x_i - x_j); fills geo. P must match p.n (or GENERAL).
// inv_stop_rate = dt / m_eff (inv_stop_rate_for: m_eff of the atoms' mass shares in a packing; 0:
// no cap), used where p.vreg_auto is set: there the force is at most |V| / inv_stop_rate =
// m_eff |V| / dt, the force that stops the pair's relative motion within one step (alone; in a
// packing its share of it). That is the
// linear law below the speed V* = (A dt / m_eff)^(1/(1-n)) at which A V^n = m_eff V / dt (A: the
// force per unit V^n at this gap), found without a power: for n < 1, dF/dV = n F / V would
// otherwise grow without bound as V -> 0 and the plain mode would chatter. V* -> 0 as dt -> 0.
template <FormKind KIND, PowKind P = PowKind::GENERAL, bool CAP = true>
SQUEEZE_FUNCTION PairForceStage pair_force_stage(const PairParams &p, double r, double radi,
                                                 double radj, double dvdx, PairGeometry &geo,
                                                 double inv_stop_rate = 0.0)
{
  pair_film(p, r, radi, radj, geo);
  geo.vn = -dvdx * geo.rinv;
  geo.capped = 0;
  PairForceStage stage = {nullptr, 0.0, 0.0, 0.0, 0.0, 1.0};
  if (geo.vn == 0.0) {
    geo.c = 0.0;
    return stage;
  }
  const double speed = std::fabs(geo.vn);
  // (1) as squeeze_force(): prefactor f(n, c) V^n B^(n+3) / s0^(2n+1); the sign without a branch,
  // since approach and separation alternate at random from pair to pair
  double g;
  if (pow_in_stage_2(P)) {
    const GeometricTerms terms = geometric_terms(speed, p.vreg, geo.B, geo.inv_s0);
    g = terms.rest;
    stage.x = terms.x;
  } else {
    g = geometric_factor<P>(speed, p.vreg, p.n, geo.B, geo.s0, geo.inv_s0, p.form.power);
  }
  stage.scale = std::copysign(p.prefactor * g, geo.vn);
  if (CAP) {
    stage.cap_speed = speed;    // no cap where inv_stop_rate = 0 (inv_stop_rate_for: not vreg auto)
    stage.inv_stop_rate = inv_stop_rate;
  }
  if (KIND == FormKind::OCTAVE) {
    stage.cell = octave_cell(p.form, geo.c, stage.t);
    if (stage.cell) return stage;
  }
  stage.scale *= pair_film_integral<KIND>(p.form, geo.c);
  return stage;
}

// Stage 2: the signed force; capped: 1 where vreg auto capped it
template <FormKind KIND, PowKind P = PowKind::GENERAL, bool CAP = true>
SQUEEZE_FUNCTION double pair_force_finish(const PairParams &p, const PairForceStage &stage,
                                          int &capped)
{
  const double f = (KIND == FormKind::OCTAVE && stage.cell) ? estrin7(stage.cell, stage.t) : 1.0;
  double F = std::fabs(stage.scale) * f;
  if (pow_in_stage_2(P)) {
    F *= power_n<P>(stage.x, p.n, p.form.power);
    // over- or underflow of the product (TABLE: or of x^n), as geometric_factor() has it
    if (!positive_finite(F) && stage.scale != 0.0)
      F = std::exp(p.n * std::log(stage.x) + std::log(std::fabs(stage.scale)) + std::log(f));
  }
  capped = CAP && F * stage.inv_stop_rate > stage.cap_speed;
  if (capped) F = stage.cap_speed / stage.inv_stop_rate;
  return std::copysign(F, stage.scale);
}

template <FormKind KIND, PowKind P = PowKind::GENERAL, bool CAP = true>
SQUEEZE_FUNCTION double pair_force_finish(const PairParams &p, const PairForceStage &stage)
{
  int capped;
  return pair_force_finish<KIND, P, CAP>(p, stage, capped);
}

// Stage 1 of pair_fpair(): force and cap divided by r
template <FormKind KIND, PowKind P = PowKind::GENERAL, bool CAP = true>
SQUEEZE_FUNCTION PairForceStage pair_fpair_stage(const PairParams &p, double r, double radi,
                                                 double radj, double dvdx,
                                                 double inv_stop_rate = 0.0)
{
  PairGeometry geo;
  PairForceStage stage = pair_force_stage<KIND, P, CAP>(p, r, radi, radj, dvdx, geo, inv_stop_rate);
  stage.scale *= geo.rinv;
  if (CAP) stage.cap_speed *= geo.rinv;
  return stage;
}

// Signed force magnitude (> 0 repulsive: on approach); see pair_force_stage()
template <FormKind KIND, PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double pair_force(const PairParams &p, double r, double radi, double radj,
                                   double dvdx, PairGeometry &geo, double inv_stop_rate = 0.0)
{
  const PairForceStage stage =
      pair_force_stage<KIND, P>(p, r, radi, radj, dvdx, geo, inv_stop_rate);
  return pair_force_finish<KIND, P>(p, stage, geo.capped);
}

// fpair such that the force on i is fpair * (x_i - x_j): the plain force
template <FormKind KIND, PowKind P = PowKind::GENERAL, bool CAP = true>
SQUEEZE_FUNCTION double pair_fpair(const PairParams &p, double r, double radi, double radj,
                                   double dvdx, double inv_stop_rate = 0.0)
{
  return pair_force_finish<KIND, P, CAP>(
      p, pair_fpair_stage<KIND, P, CAP>(p, r, radi, radj, dvdx, inv_stop_rate));
}

// The cap of vreg auto for pair_force(), as its inverse, computed only where the pair's parameters
// ask for it: dt / m_eff = (wi + wj) dt with m_eff = si sj / (si + sj) of the atoms' mass shares
// s = m / z, z an atom's number of capped pairs (the pair alone: its reduced mass), held as the
// inverse shares w = 1 / s, so that the pair loop divides only where the cap acts. Why shares:
// the explicit step of all capped dampers C = sum_p c_p a_p a_p^T (a_p: +e on i, -e on j)
// together has
//   dt lambda_max(M^-1 C) <= 2 dt max_i sum_{p at i} c_p / m_i
//                         <= 2 max_i sum_{p at i} s_i / m_i = 2
// (m_eff <= s_i), so no mode grows; with s = m a crystal's modes grow (dt lambda = 4 for fcc).
SQUEEZE_FUNCTION double inv_stop_rate_for(const PairParams &p, double wi, double wj, double dt)
{
  return p.vreg_auto ? (wi + wj) * dt : 0.0;
}

// an atom's inverse mass share for inv_stop_rate_for(): z / m for z capped pairs (none: 1 / m)
SQUEEZE_FUNCTION double inverse_mass_share(double m, double z)
{
  return (z > 1.0 ? z : 1.0) / m;
}

// The pair's relaxation time mu / (dF/dV) at its state, the law as the run's mode applies it
// (INFINITY at V = 0): the plain mode (capping) with the cap of vreg auto (inv_stop: see
// inv_stop_rate_for; 0: none), the stable mode (no cap) with its low-speed law for n < 1
// (implicit_damping). The body of tau_min in both styles.
template <FormKind KIND>
SQUEEZE_FUNCTION double pair_relaxation_time(const PairParams &p, double r, double radi,
                                             double radj, double dvdx, double mi, double mj,
                                             double inv_stop, double dt, bool capping)
{
  PairGeometry geo;
  double F = pair_force<KIND>(p, r, radi, radj, dvdx, geo, inv_stop);
  const double speed = geo.vn > 0.0 ? geo.vn : -geo.vn;
  if (speed == 0.0) return INFINITY;
  if (F < 0.0) F = -F;
  // a pair capped by vreg auto follows the linear law F = |V| / inv_stop: that is its slope
  double damping = geo.capped ? 1.0 / inv_stop : damping_coefficient(F, speed, p.n, p.vreg, 0.0);
  const double mu = mi * mj / (mi + mj);
  if (!capping) damping = implicit_damping(damping, p.n, mu, dt);
  return relaxation_time(mu, damping);
}

// The film parameter c at which the pair's f is evaluated where that lies outside the form's
// fitted range [c_lo, c_hi] (a paper form's file), else 0: the body of the range count
template <FormKind KIND>
SQUEEZE_FUNCTION double pair_c_outside_range(const PairParams &p, double r, double radi,
                                             double radj, double dvdx)
{
  PairGeometry geo;
  pair_force<KIND>(p, r, radi, radj, dvdx, geo);
  if (geo.c == 0.0 || (geo.c >= p.form.c_lo && geo.c <= p.form.c_hi)) return 0.0;
  return geo.c;
}

// Stable mode (squeeze_damper.h; squeeze_implicit.h solves with it): the pair's damper at its
// frozen gap, F = A |V|^n above vreg. A is the force at unit approach speed of the plain power
// law; geo gets the geometry. P must match p.n (or GENERAL).
template <FormKind KIND, PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION double pair_damper_coefficient(const PairParams &p, double r, double radi,
                                                double radj, PairGeometry &geo)
{
  pair_film(p, r, radi, radj, geo);
  geo.vn = 0.0;
  const double f = pair_film_integral<KIND>(p.form, geo.c);
  return squeeze_force<P>(p.prefactor, f, 1.0, 0.0, p.n, geo.B, geo.s0, geo.inv_s0, p.form.power);
}

// Stable mode: the reduced mass that scales a pair's guard and Newton cap; a held atom (infinite
// mass) leaves the free one's
SQUEEZE_FUNCTION double implicit_reduced_mass(double mi, double mj, bool held_i, bool held_j)
{
  return held_i ? mj : (held_j ? mi : mi * mj / (mi + mj));
}

// Stable mode: the coupled step's pair at its frozen geometry, for both pair styles; del = x_i -
// x_j at centre distance r, vstar_i/j the atoms' velocities that the other forces alone give.
// The caller sets i, j and to_j, which depend on its neighbour list. No cap of vreg auto, which
// depends on dt and would bias the force by O(dt): for n < 1 the implicit step's own low-speed
// law (STOP_RATIO, implicit_pair_settings) binds only where a pair would relax in dt / 1e4; an
// explicit vreg is kept where it is larger. q is reset and filled where it lies (in the pair
// array: a pair built on the stack and copied there costs a stalled load per 16 bytes, the copy
// reading what the 8-byte stores of its fields have not yet written back).
template <FormKind KIND, PowKind P = PowKind::GENERAL>
SQUEEZE_FUNCTION void implicit_pair(ImplicitPair &q, const PairParams &p, const double *del,
                                    double r, double radi, double radj, const double *vstar_i,
                                    const double *vstar_j, double mu, double dt)
{
  q = ImplicitPair();
  PairGeometry geo;
  const double A = pair_damper_coefficient<KIND, P>(p, r, radi, radj, geo);
  for (int d = 0; d < 3; d++) q.e[d] = del[d] * geo.rinv;
  q.law = damper_law(A, p.n, p.vreg, p.vreg_power);
  q.vstar = 0.0;
  for (int d = 0; d < 3; d++) q.vstar -= (vstar_i[d] - vstar_j[d]) * q.e[d];
  implicit_pair_settings(q, geo.gap, geo.floor, mu, dt);
}

// Stable mode: the pair virial (xx yy zz xy xz yz) of the force `force` (> 0 repulsive) along
// the pair's normal at separation del; the force on i is force * e
SQUEEZE_FUNCTION void implicit_pair_virial(const ImplicitPair &q, const double *del, double *w6)
{
  const double f[3] = {q.force * q.e[0], q.force * q.e[1], q.force * q.e[2]};
  w6[0] = del[0] * f[0];
  w6[1] = del[1] * f[1];
  w6[2] = del[2] * f[2];
  w6[3] = del[0] * f[1];
  w6[4] = del[0] * f[2];
  w6[5] = del[1] * f[2];
}

}    // namespace squeeze

#endif
