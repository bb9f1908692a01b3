/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: a pair's damper in the stable mode: its law at the frozen gap, its record in the coupled
   solve, the gap guard and the low-speed law (squeeze_implicit.h solves with them).
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS, like squeeze_core.h.

   Gap guard: while a gap is above the floor, no step may close it below half the floor. The
   constraint V_p <= (gap - keep) / dt is added to (1) by an augmented Lagrangian,
     + (1 / (2 rho)) [max(0, lambda + rho (V - V_max))^2 - lambda^2],
   whose multiplier lambda is raised until every guarded pair keeps its gap (target
   V_max = (gap - 0.75 floor) / dt, accepted at (gap - 0.5 floor) / dt). Its force
   max(0, lambda + rho (V - V_max)) only opposes an approach, so it adds no kinetic energy.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_DAMPER_H
#define SQUEEZE_DAMPER_H

#include "squeeze_core.h"

#include <cmath>

namespace squeeze {

/* ----------------------------------------------------------------------
   A pair's damper at its frozen gap: F(V) = sign(V) A phi(|V|), phi(s) = s^n for s >= vreg and
   s vreg^(n-1) below (matched at vreg), with its potential D and slope dF/dV
------------------------------------------------------------------------- */

struct DamperLaw {
  double A = 0.0;       // force per unit speed^n (prefactor f(n, c) B^(n+3) / s0^(2n+1))
  double n = 1.0;       // flow index
  double vreg = 0.0;    // linear law below this speed
  double lin = 0.0;     // A vreg^(n-1): slope of the linear law
};

// vreg^(n-1), the linear law's slope per unit A (0 for vreg = 0)
SQUEEZE_FUNCTION double vreg_power_for(double vreg, double n)
{
  return vreg > 0.0 ? std::pow(vreg, n - 1.0) : 0.0;
}

// vreg_power = vreg_power_for(vreg, n), the same for every pair of a type pair
// (PairParams::vreg_power)
SQUEEZE_FUNCTION DamperLaw damper_law(double A, double n, double vreg, double vreg_power)
{
  DamperLaw L;
  L.A = A;
  L.n = n;
  L.vreg = vreg;
  if (vreg > 0.0) L.lin = A * vreg_power;
  return L;
}

SQUEEZE_FUNCTION DamperLaw damper_law(double A, double n, double vreg)
{
  return damper_law(A, n, vreg, vreg_power_for(vreg, n));
}

// s^n with the flow indices a scene is likely to use done without std::pow
SQUEEZE_FUNCTION double damper_pow(double s, double n)
{
  if (n == 1.0) return s;
  if (n == 0.5) return std::sqrt(s);
  if (n == 1.5) return s * std::sqrt(s);
  return std::pow(s, n);
}

// F(V), signed: > 0 on approach (V > 0)
SQUEEZE_FUNCTION double damper_force(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  const double F = s < L.vreg ? L.lin * s : L.A * damper_pow(s, L.n);
  return V >= 0.0 ? F : -F;
}

// dF/dV >= 0 (INFINITY at V = 0 for n < 1 without vreg)
SQUEEZE_FUNCTION double damper_slope(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return L.lin;
  if (s > 0.0) return L.n * L.A * damper_pow(s, L.n) / s;
  return L.n < 1.0 ? INFINITY : (L.n == 1.0 ? L.A : 0.0);
}

// A vreg^(n+1) (1/2 - 1/(n+1)), which makes D continuous at vreg (computed where needed: the
// pair records that the solver streams stay small)
SQUEEZE_FUNCTION double damper_offset(const DamperLaw &L)
{
  return L.vreg > 0.0 ? L.lin * L.vreg * L.vreg * (0.5 - 1.0 / (L.n + 1.0)) : 0.0;
}

// D(V) = integral_0^|V| F, convex and even
SQUEEZE_FUNCTION double damper_potential(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return 0.5 * L.lin * s * s;
  return L.A * damper_pow(s, L.n) * s / (L.n + 1.0) + damper_offset(L);
}

// 1 / (n + 1), the flow indices of damper_pow as constants: a division's latency held up the
// gradient's pass over the pairs (a fifth of its samples waited on it at n = 0.5)
SQUEEZE_FUNCTION double damper_inv_n1(double n)
{
  if (n == 1.0) return 0.5;
  if (n == 0.5) return 2.0 / 3.0;
  if (n == 1.5) return 0.4;
  return 1.0 / (n + 1.0);
}

// D(V) from F = damper_force(L, V), without a second power: |F| |V| / (n+1) + offset above vreg
// (the solver's passes take it for every pair)
SQUEEZE_FUNCTION double damper_potential_from_force(const DamperLaw &L, double V, double F)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return 0.5 * L.lin * s * s;
  const double offset_times_n1 = L.vreg > 0.0 ? 0.5 * (L.n - 1.0) * L.lin * L.vreg * L.vreg : 0.0;
  return (std::fabs(F) * s + offset_times_n1) * damper_inv_n1(L.n);
}

// F / V and dF/dV at V != 0 from F = damper_force(L, V), without a second power: the two slopes
// the Newton matrix takes (the linear law's below vreg), with one division
struct DamperSlopes {
  double secant, tangent;
};

SQUEEZE_FUNCTION DamperSlopes damper_slopes_from_force(const DamperLaw &L, double V, double F)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return {L.lin, L.lin};
  const double secant = std::fabs(F) / s;
  return {secant, L.n * secant};
}

/* ----------------------------------------------------------------------
   The coupled solve
------------------------------------------------------------------------- */

// One pair of the coupled step: 136 bytes, which every pass over the pairs streams (near
// tau_min the split's passes over all pairs are most of a step's cost); what follows from other
// members (the pair's weight, the guard's penalty, the Newton cap) is not stored.
struct ImplicitPair {
  int i = 0, j = 0;           // local atom indices; j may be a ghost
  signed char to_j = 1;       // 1: this rank adds the pair's terms to j (j owned, or newton on)
  signed char coupled = 1;    // 1: an unknown of the coupled solve; 0: stepped explicitly
  signed char pinned = 0;     // 1: kept in the coupled solve (its explicit step broke the guard)
  int j_site = 0;    // the atom at j's position: j, or the ghost image where j is its owned atom
  double e[3] = {0, 0, 0};    // unit normal (x_i - x_j) / r
  DamperLaw law;
  double vstar = 0.0;            // approach speed that the other forces alone give
  double v_max = INFINITY;       // gap guard: target bound on V (INFINITY: no guard)
  double v_accept = INFINITY;    // gap guard: accepted bound on V
  double lambda = 0.0;           // gap guard: multiplier
  double mu_dt = INFINITY;       // reduced mass / dt: scales the guard's penalty and the cap
  // per iterate; an explicit pair's speed is that of the last drift, and its force F there
  double speed = 0.0;         // V at the current iterate
  double last_speed = 0.0;    // V at the iterate before (n < 1: sign changes)
  double force = 0.0;         // F(V) + guard force: > 0 repulsive; the result

  // the pair's share in global sums: 1/2 where two ranks hold it (newton off, j a ghost)
  SQUEEZE_FUNCTION double weight() const { return to_j ? 1.0 : 0.5; }
  // the guard's penalty, 100 mu / dt: stiff against the pair's inertia, mild for CG
  SQUEEZE_FUNCTION double rho() const { return 100.0 * mu_dt; }
  // the largest slope the Newton matrix takes, 1e12 mu / dt: far above any that changes the step
  SQUEEZE_FUNCTION double k_cap() const { return 1e12 * mu_dt; }
};

struct ImplicitSettings {
  double tol = 1e-10;        // relative residual |grad Phi| / (|m u / dt| + |sum of pair forces|)
  int max_newton = 50;       // Newton iterations per guard round
  int max_cg = 2000;         // CG iterations per Newton system
  int max_guard = 30;        // guard rounds (multiplier updates)
  bool stiff_only = true;    // only the pairs that the explicit step cannot take are coupled
};

struct ImplicitStats {
  int newton = 0, cg = 0, guard_rounds = 0;
  double residual = 0.0;
  bool converged = true;
  int guard_violations = 0;    // pairs that still close below half the floor (0 when converged)
  double pairs = 0.0, coupled_pairs = 0.0;    // all pairs, and those in the coupled solve
  int passes = 0;    // passes over the coupled pairs (gradients, products, line points): the cost
};

// Guard terms of a pair at approach speed V: its force and slope
SQUEEZE_FUNCTION double guard_force(const ImplicitPair &p, double V)
{
  if (!(p.v_max < INFINITY)) return 0.0;
  const double t = p.lambda + p.rho() * (V - p.v_max);
  return t > 0.0 ? t : 0.0;
}

SQUEEZE_FUNCTION double guard_potential(const ImplicitPair &p, double V)
{
  if (!(p.v_max < INFINITY)) return 0.0;
  const double t = guard_force(p, V);
  // most guards are idle (t = lambda = 0): no division for them
  return t == p.lambda ? 0.0 : (t * t - p.lambda * p.lambda) / (2.0 * p.rho());
}

// The stiffest damping that the stable mode takes for n < 1: below the speed at which the power
// law's secant rate F / V reaches STOP_RATIO mu / dt (the pair would relax in dt / 1e4, and one
// backward-Euler step takes 1e4 off its speed either way) the law is linear at that rate.
// Without it the rate A |V|^(n-1) is unbounded as pairs stop, Newton's steps no longer reduce
// the force residual, and the forces of the unconverged iterate can raise the kinetic energy. A
// 19-sphere cluster (n = 0.5, vreg 0, no load) moving at random at 100 tau_min of its start
// (ImplicitTrajectory.ShearThinningClusterComesToRestConverged) left 64 of 200 solves
// unconverged, and its kinetic energy rose in a step; with a ratio of 1e8 75, 1e6 40, 1e4
// none (11 Newton iterations per solve). A 1000-sphere suspension coming to rest at 100 tau_min
// (bench/in.stable-cost) left 37 of 60 unconverged (residuals up to 0.96) and its kinetic
// energy rose 20x between two reports; 1e4: none. The price: a loaded pair whose quasi-static
// speed is below that speed, at dt above n 1e4 of its tau, moves at the linear law's speed.
constexpr double STOP_RATIO = 1e4;

// A pair's damping dF/dV as the stable mode takes it (reduced mass mu): for n < 1 at most the
// linear law's STOP_RATIO mu / dt; the relaxation time that both styles report
SQUEEZE_FUNCTION double implicit_damping(double damping, double n, double mu, double dt)
{
  const double most = STOP_RATIO * mu / dt;
  return n < 1.0 && damping > most ? most : damping;
}

// The solve's settings of a pair (its law set) with surface gap `gap`, gap floor `floor` and
// reduced mass mu (the free atom's mass where the other is held): the gap guard while the gap is
// above the floor (penalty ImplicitPair::rho()), the scale of the Newton matrix's cap (k_cap()),
// and for n < 1 the linear law below the speed of STOP_RATIO (where it exceeds vreg).
SQUEEZE_FUNCTION void implicit_pair_settings(ImplicitPair &p, double gap, double floor, double mu,
                                             double dt)
{
  // one division (hoisted out of a loop over pairs with the same dt), not three per pair
  const double per_dt = 1.0 / dt;
  p.mu_dt = mu * per_dt;
  if (gap > floor) {
    p.v_max = (gap - 0.75 * floor) * per_dt;
    p.v_accept = (gap - 0.5 * floor) * per_dt;
  }
  if (p.law.n < 1.0 && p.law.A > 0.0) {
    // A v^(n-1) = STOP_RATIO mu / dt
    const double rate = STOP_RATIO * p.mu_dt, ratio = p.law.A / rate;
    const double v = p.law.n == 0.5 ? ratio * ratio : std::pow(ratio, 1.0 / (1.0 - p.law.n));
    if (v > p.law.vreg) {
      p.law.vreg = v;
      p.law.lin = rate;
    }
  }
}

// Held atoms of the stable step, per atom: bits 0-2 the force components that a fix sets, HELD_STILL
// an atom that no integrator moves (then all of bits 0-2 too). The rules both styles apply:
constexpr int HELD_STILL = 8;

// a4[0..2]: the acceleration the other forces give (none for an atom that does not move); a4[3]:
// 1 where every component is held (infinite mass in the pairs' reduced mass)
SQUEEZE_FUNCTION void held_acceleration(int held, double m, const double *f, double *a4)
{
  const bool still = held & HELD_STILL;
  for (int d = 0; d < 3; d++) a4[d] = still ? 0.0 : f[d] / m;
  a4[3] = (held & 7) == 7 ? 1.0 : 0.0;
}

// component d's m / dt for the solve (0: held) and its start, the last drift's velocity minus v*
// (-dt a, a the component's acceleration from held_acceleration)
SQUEEZE_FUNCTION void held_dof_start(int held, int d, double m, double dt, double a, double &mdt,
                                     double &u)
{
  const bool h = held & (1 << d);
  mdt = h ? 0.0 : m / dt;
  u = h ? 0.0 : -dt * a;
}

// whether component d takes the lubrication force (a set component keeps what its fix set)
SQUEEZE_FUNCTION bool held_takes_force(int held, int d)
{
  return !(held & (1 << d)) || (held & HELD_STILL);
}

// Approach speed -(w_i - w_j) . e that the per-atom velocities w give the pair
SQUEEZE_FUNCTION double pair_approach(const ImplicitPair &q, const double *w)
{
  const double *wi = w + 3 * q.i, *wj = w + 3 * q.j;
  return -((wi[0] - wj[0]) * q.e[0] + (wi[1] - wj[1]) * q.e[1] + (wi[2] - wj[2]) * q.e[2]);
}

}    // namespace squeeze

#endif
