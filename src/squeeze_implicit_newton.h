/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the stable mode's coupled solve: Newton's method with guard rounds, the
   gradient, and the Newton step with its line search (the Newton systems' conjugate gradients:
   squeeze_implicit_cg.h).
   SPDX-License-Identifier: GPL-2.0-or-later

   Included by squeeze_implicit.h (the definitions of ImplicitSolver's Newton members).
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_NEWTON_H
#define SQUEEZE_IMPLICIT_NEWTON_H

namespace squeeze {

// the Newton iterations with guard rounds over the coupled pairs
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::solve_coupled(double *u, const ImplicitSettings &set,
                                                      ImplicitStats &st)
{
  const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
  // g, the CG vectors and the blocks are read only where a pass over the solve's atoms wrote
  // them (their ghosts: by the exchanges); p is zero outside them, since u moves along it
  Exec::fit(g, n3);
  Exec::assign(p, n3, 0.0);
  Exec::fit(pair_value, static_cast<std::size_t>(npairs));    // set by a line's first point
  find_coupled_atoms(u);
  sweep_lists_ready = false;
  // no pair coupled on any rank: every atom's u is -X dt / m, which solves Phi exactly
  if (pair_counts[1] == 0.0) {
    st.residual = 0.0;
    st.converged = true;
    st.guard_violations = 0;
    return;
  }
  // from here every exchange serves the coupled pairs' atoms alone: where they are a list,
  // only theirs travel (every other ghost's values are never read; p is zero there)
  if (!all_atoms) comm.restrict_to(Exec::data(atom_coupled));
  newton_rounds(u, set, st);
  comm.restrict_to(nullptr);
}

// Newton's iterations and the guard rounds from u
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::newton_rounds(double *u, const ImplicitSettings &set,
                                                      ImplicitStats &st)
{
  const int *A = Exec::data(active);
  // The first gradient, at the guess, also gives Phi(0) (v = v*): Newton starts from whichever
  // has the lower Phi. It also tells whether Phi is quadratic (every coupled damper linear,
  // n = 1; the guard is piecewise quadratic): the Newton system is Phi's own, and one CG solve
  // to the tolerance ends the solve, where inexact Newton steps (CG to sqrt of the residual)
  // would each pay a gradient and a line search more.
  last_residual = 1.0;
  StartTerms start;
  GradientAt at = gradient(u, nullptr, &start);
  const bool quadratic = start.nonlinear == 0.0;
  if (start.phi_zero < at.phi) {
    atoms_for_each(
        true, SQUEEZE_LAMBDA(const int a) {
          for (int c = 0; c < 3; c++) u[3 * a + c] = 0.0;
        });
    at = gradient(u);
  }
  for (int round = 0; round <= set.max_guard; ++round) {
    st.guard_rounds = round;
    if (round > 0) at = gradient(u);
    for (int it = 0; it < set.max_newton; ++it) {
      st.residual = last_residual = at.residual;
      if (st.residual <= set.tol) break;
      ++st.newton;
      // CG to the relative accuracy of the residual itself (the forcing term of quadratic
      // convergence; sqrt of it, superlinear, took more Newton iterations and as many CG ones),
      // never below what the tolerance needs (half of it, relative to the residual now)
      const double needed = 0.5 * set.tol / st.residual;
      const double eta = std::fmin(0.1, quadratic ? needed : std::fmax(needed, st.residual));
      st.cg += newton_direction(eta, set.max_cg);
      comm.forward(Exec::data(p), 3);
      at = newton_step(u, at);
    }
    st.residual = at.residual;
    st.converged = st.residual <= set.tol;
    // gap guard: raise the multipliers of the pairs that close too far; done when none does
    ImplicitPair *P = pairs;
    Sums<1> viol;
    exec.sum(
        nactive,
        SQUEEZE_LAMBDA(const int t, Sums<1> &acc) {
          const ImplicitPair &q = P[A[t]];
          if (q.v_max < INFINITY && q.speed > q.v_accept) acc.v[0] += 1.0;
        },
        viol);
    comm.sum(viol.v, 1);
    st.guard_violations = static_cast<int>(viol.v[0]);
    if (st.guard_violations == 0 || round == set.max_guard) break;
    exec.for_each(
        nactive, SQUEEZE_LAMBDA(const int t) {
          ImplicitPair &q = P[A[t]];
          if (q.v_max < INFINITY) q.lambda = guard_force(q, q.speed);
        });
  }
}

// gradient of Phi at u into g (owned), pair speeds, forces and Newton slopes; the relative
// residual |g| / (|m u / dt| + |sum of pair forces|) over the free degrees of freedom, Phi(u),
// and g . w where w is given (with ghosts)
template <class Exec, class Comm>
inline typename ImplicitSolver<Exec, Comm>::GradientAt
ImplicitSolver<Exec, Comm>::gradient(const double *u, const double *w, StartTerms *start)
{
  ++passes;
  double *G = Exec::data(g);
  ImplicitPair *P = pairs;
  // n < 1: dF/dV = n F / V diverges at V = 0, and Newton's steps for a pair whose speed is
  // near zero flip its sign from one iterate to the next (sqrt-like), or get trapped there.
  // Far from the solution (relative residual above 0.6; from 0.3 on, a solve took 1.4% more
  // Newton iterations, from 0.15 on 6%, and tangents from the start 3% more), and for a pair
  // whose speed changed sign since the last iterate, the Newton matrix takes the secant slope
  // F / V instead, which is larger than dF/dV for n < 1 and never reverses a pair's speed in the
  // model (a Picard step); otherwise dF/dV (quadratic convergence). Both with a floor on the
  // speed, 1e-3 of the RMS approach speed of all pairs times the residual.
  const double floor_now = speed_floor * (last_residual < 1.0 ? last_residual : 1.0);
  const bool far = last_residual > 0.6;
  const int *A = Exec::data(active);
  double *H = Exec::data(hot), *T = Exec::data(pair_vec);
  const bool at_start = start != nullptr;
  Sums<3> pair_phi;    // Phi's pair terms; at_start: those of Phi(0), the nonlinear dampers
  exec.sum(
      nactive,
      SQUEEZE_LAMBDA(const int t, Sums<3> &acc) {
        ImplicitPair &q = P[A[t]];
        const double V = q.vstar + pair_approach(q, u);
        q.speed = V;
        const double F = damper_force(q.law, V);
        q.force = F + guard_force(q, V);
        acc.v[0] += q.weight() * (damper_potential_from_force(q.law, V, F) + guard_potential(q, V));
        if (at_start) {
          const double V0 = q.vstar;
          acc.v[1] += q.weight() *
              (damper_potential_from_force(q.law, V0, damper_force(q.law, V0)) +
               guard_potential(q, V0));
          if (q.law.n != 1.0) acc.v[2] += 1.0;
        }
        double slope;
        if (q.law.n < 1.0) {
          // the secant also for a pair whose speed changed sign since the last iterate
          const bool secant = far || !(V * q.last_speed > 0.0);
          const bool floored = std::fabs(V) < floor_now;
          const double Vm = floored ? floor_now : V;
          const DamperSlopes k =
              damper_slopes_from_force(q.law, Vm, floored ? damper_force(q.law, Vm) : F);
          slope = secant ? k.secant : k.tangent;
        } else {
          slope = V != 0.0 ? damper_slopes_from_force(q.law, V, F).tangent : damper_slope(q.law, V);
        }
        q.last_speed = V;
        if (!(slope <= q.k_cap())) slope = q.k_cap();
        if (q.v_max < INFINITY && q.lambda + q.rho() * (V - q.v_max) > 0.0) slope += q.rho();
        H[4 * t + 3] = slope;
        for (int c = 0; c < 3; c++) T[3 * t + c] = q.force * q.e[c];
      },
      pair_phi);
  // -sum of the pair forces on each atom (+e on i, -e on j)
  const int *F = Exec::data(first), *I = Exec::data(incidence);
  atoms_for_each(
      true, SQUEEZE_LAMBDA(const int a) {
        double sum[3] = {0.0, 0.0, 0.0};
        for (int x = F[a]; x < F[a + 1]; x++) {
          const double *fe = T + 3 * (I[x] >> 1);
          if (I[x] & 1)
            for (int c = 0; c < 3; c++) sum[c] += fe[c];
          else
            for (int c = 0; c < 3; c++) sum[c] -= fe[c];
        }
        for (int c = 0; c < 3; c++) G[3 * a + c] = sum[c];
      });
  comm.reverse(G, 3);
  const double *m = mdt, *X = Exec::data(gext);
  const bool along = w != nullptr;
  // |g|^2, |m u / dt|^2, |pair forces|^2, Phi's terms of the degrees of freedom, g . w
  Sums<5> sums;
  dofs_sum(
      SQUEEZE_LAMBDA(const int k, Sums<5> &acc) {
        if (m[k] == 0.0) {
          G[k] = 0.0;
          return;
        }
        const double inertia = m[k] * u[k];
        const double pair_forces = G[k] + X[k];
        acc.v[1] += inertia * inertia;
        acc.v[2] += pair_forces * pair_forces;
        G[k] = pair_forces + inertia;
        acc.v[0] += G[k] * G[k];
        acc.v[3] += (0.5 * inertia + X[k]) * u[k];
        if (along) acc.v[4] += G[k] * w[k];
      },
      sums);
  sums.v[3] += pair_phi.v[0];
  comm.sum(sums.v, 5);
  if (at_start) {
    comm.sum(pair_phi.v + 1, 2);
    start->phi_zero = pair_phi.v[1];
    start->nonlinear = pair_phi.v[2];
  }
  // the other atoms: g = 0, m u / dt = -X, pair forces X
  sums.v[1] += uncoupled_sq;
  sums.v[2] += uncoupled_sq;
  GradientAt at;
  at.phi = sums.v[3];
  at.slope = sums.v[4];
  at.residual =
      sums.v[0] == 0.0 ? 0.0 : std::sqrt(sums.v[0]) / (std::sqrt(sums.v[1]) + std::sqrt(sums.v[2]));
  return at;
}

// The step along p from u, where the gradient is `at`; u moves, and the gradient at the new u is
// returned. Phi is convex along the line, so its derivative tells on which side of the minimum
// a point lies. The Newton step u + p is tried first, with the gradient there, which the next
// iteration needs anyway. It is taken where Phi still descends there (Phi fell all the way),
// unless it has hardly flattened (dPhi above FULL_STEP_SLOPE of its start: a step far too short),
// and where it passed the minimum but fell enough (Armijo). CG's step on a quadratic Phi ends
// at the minimum, so the full step is the rule and costs no pass over the pairs of its own.
// Taking short steps as they come costs fewer passes than stretching them: for n < 1 the Newton
// matrix overestimates dF/dV of a pair whose speed crosses zero, and a line search to the
// minimum along p (two passes or more) bought less than the next Newton iteration does
// (bench/lub-shear-bench.sh: 6% less wall time at n = 0.5, the same elsewhere). Otherwise a line
// search from u + p: a step far too short is stretched while Phi descends; where the step
// passed the minimum, secant steps on dPhi/dalpha go back. The derivative, a sum without
// cancellation, still decides where rounding hides Phi's decrease near the solution.
constexpr double FULL_STEP_SLOPE = 0.9;

template <class Exec, class Comm>
inline typename ImplicitSolver<Exec, Comm>::GradientAt
ImplicitSolver<Exec, Comm>::newton_step(double *u, const GradientAt &at)
{
  // the slope at 0 is grad Phi . p (g is the gradient at u)
  const double *G = Exec::data(g), *Pv = Exec::data(p);
  Sums<1> s0;
  dofs_sum(
      SQUEEZE_LAMBDA(const int k, Sums<1> &acc) { acc.v[0] += G[k] * Pv[k]; }, s0);
  comm.sum(s0.v, 1);
  const double d0 = s0.v[0];
  if (!(d0 < 0.0)) return at;    // no descent: u stays (the caller's Newton iterations end)
  move_along_p(u, 1.0);
  const GradientAt full = gradient(u, Pv);
  const bool taken = full.slope < 0.0 ? full.slope >= FULL_STEP_SLOPE * d0
                                      : full.slope == 0.0 || full.phi <= at.phi + 1e-4 * d0;
  if (taken) return full;
  // the line search, from u + p (the pairs' speeds are there): alpha along p from the old u
  const double alpha = line_search(u, at.phi, d0, full.phi, full.slope);
  if (alpha == 1.0) return full;
  move_along_p(u, alpha - 1.0);
  return gradient(u);
}

// u += by p (owned and ghost atoms)
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::move_along_p(double *u, double by)
{
  const double *Pv = Exec::data(p);
  exec.for_each(
      3 * nall, SQUEEZE_LAMBDA(const int k) { u[k] += by * Pv[k]; });
}

// Phi(u + (alpha - 1) w) and its derivative in alpha (u, w with ghosts): u is the Newton step's
// end, whose pair speeds gradient() left; the speeds' rates along w are computed by the first
// call of a line (fresh) and kept for its other points.
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::line_values(const double *u, const double *w, double alpha,
                                                    double &phi, double &dphi, bool fresh)
{
  ++passes;
  const ImplicitPair *P = pairs;
  const double *m = mdt, *X = Exec::data(gext);
  const int *A = Exec::data(active);
  double *L = Exec::data(pair_value);
  const double beyond = alpha - 1.0;
  Sums<2> sp, sd;
  exec.sum(
      nactive,
      SQUEEZE_LAMBDA(const int t, Sums<2> &acc) {
        const ImplicitPair &qq = P[A[t]];
        if (fresh) L[t] = pair_approach(qq, w);
        const double dV = L[t];
        const double V = qq.speed + beyond * dV;
        const double F = damper_force(qq.law, V);
        acc.v[0] +=
            qq.weight() * (damper_potential_from_force(qq.law, V, F) + guard_potential(qq, V));
        acc.v[1] += qq.weight() * (F + guard_force(qq, V)) * dV;
      },
      sp);
  dofs_sum(
      SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
        if (m[k] == 0.0) return;
        const double uk = u[k] + beyond * w[k];
        acc.v[0] += (0.5 * m[k] * uk + X[k]) * uk;    // with the explicit pairs' loads
        acc.v[1] += (m[k] * uk + X[k]) * w[k];
      },
      sd);
  double s[2] = {sp.v[0] + sd.v[0], sp.v[1] + sd.v[1]};
  comm.sum(s, 2);
  phi = s[0];
  dphi = s[1];
}

// the step length alpha along p from the Newton step's start (Phi phi0, slope d0 < 0), where
// the full step (Phi phi, slope dphi) was not taken; u is the full step's end (newton_step)
template <class Exec, class Comm>
inline double ImplicitSolver<Exec, Comm>::line_search(const double *u, double phi0, double d0,
                                                      double phi, double dphi)
{
  const double *Pv = Exec::data(p);
  double alpha = 1.0;
  bool fresh = true;
  const auto at = [&](double a) {
    line_values(u, Pv, a, phi, dphi, fresh);
    fresh = false;
  };
  if (dphi < 0.0) {
    // stretched to the root of the secant of dPhi through the last two points (from 0 and the
    // full step), 1.25x to 4x the step, until Phi has flattened or passed its minimum
    double lo = 0.0, dlo = d0;
    for (int k = 0; k < 12 && dphi < 0.0; ++k) {
      if (k > 0 && dphi >= FULL_STEP_SLOPE * d0) return alpha;
      double next = alpha + (alpha - lo) * dphi / (dlo - dphi);
      if (!(next >= 1.25 * alpha)) next = 1.25 * alpha;
      if (!(next <= 4.0 * alpha)) next = 4.0 * alpha;
      lo = alpha;
      dlo = dphi;
      alpha = next;
      at(alpha);
    }
    if (dphi < 0.0) return alpha;
    const double next = lo + (alpha - lo) * dlo / (dlo - dphi);    // secant root in (lo, alpha)
    at(next);
    return dphi <= 0.0 ? next : lo;
  }
  for (int k = 0; k < 60; ++k) {
    if (dphi <= 0.0 || phi <= phi0 + 1e-4 * alpha * d0) return alpha;
    double next = alpha * d0 / (d0 - dphi);    // root of the secant of dPhi on [0, alpha]
    if (!(next > 0.05 * alpha)) next = 0.05 * alpha;
    if (!(next < 0.95 * alpha)) next = 0.95 * alpha;
    alpha = next;
    at(alpha);
  }
  return 0.0;
}

}    // namespace squeeze

#endif
