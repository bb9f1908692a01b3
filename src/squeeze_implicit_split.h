/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the stable mode's split of the pairs into those stepped explicitly and
   those of the coupled solve; the incidence lists and the coupled pairs' atoms.
   SPDX-License-Identifier: GPL-2.0-or-later

   Included by squeeze_implicit.h (the definitions of ImplicitSolver's split members). They are
   declared inline, as they were in the class: without it GCC inlines less of the split into the
   step (1.5% more time per stable step at 0.5 tau_min, bench/in.stable-cost).

   Split (stiff_only, the default). Most pairs of a suspension are not stiff at the step: their
   damping rate is far below m / dt. Those are stepped explicitly, as the plain mode steps them
   (F_p at the speed of the last drift), where a bound on their rates makes that step free of
   overshoot (partition() below); only the others are unknowns of (1), with the explicit forces
   as loads.
   The pair loops of Newton and CG then run over the stiff pairs alone, and the stiff clusters,
   not the whole packing, set the CG iterations. With stiff_only false every pair is coupled.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_SPLIT_H
#define SQUEEZE_IMPLICIT_SPLIT_H

namespace squeeze {

// The split. A pair whose damping the explicit step takes without overshoot is stepped as the
// plain mode steps it: its force is F(V) at the speed V of the last drift (u on entry), and it
// enters the coupled problem as a constant load (gext). With c_p its damping rate (below),
// the explicit pairs E together have (a a^T <= 2 (e e^T)_i + 2 (e e^T)_j for a pair's a)
//   lambda_max(M^-1 C_E) <= 2 max_i sum_{p in E at i} c_p / m_i
// so each atom's explicit pairs may spend a budget B_i = m_i / (2 dt): then dt lambda_max <= 1,
// the explicit update (1 - dt M^-1 C_E) has no growing or oscillating mode, and it composes
// with the coupled backward-Euler step (M + dt C_coupled)^-1 M, a contraction in the
// kinetic-energy norm, into a contraction. An atom spends its budget on its softest pairs: it
// admits the pairs below the largest threshold B_i 2^-l (l < SPLIT_LEVELS) whose rates sum
// to at most B_i; a pair is explicit where both atoms admit it (ghosts: their owner's sums,
// by reverse and forward communication). The rate is the larger of the secant F / V (the
// kinetic-energy bound) and the slope dF/dV (no overshoot about a quasi-static state), at
// the last drift's speed and at v*'s: a pair at rest that the loads set moving is stiff for
// n > 1, one that they stop for n < 1. The speed of the force is the last drift's, not v*'s:
// F(V*) would bias every quasi-static pair, whose speed the loads hold, by dt / tau, where the
// explicit and the backward-Euler step both keep it. Pairs the guard must hold (speed above
// v_max) and pinned pairs are coupled. The unknowns stay every atom's; only the pair loops
// shrink.
constexpr int SPLIT_LEVELS = 8;

// a pair's rate c into an atom's level sums: levels l with c <= budget 2^-l (the first few,
// since the thresholds fall), added as 0 to the others: a fixed count, unrolled
SQUEEZE_FUNCTION void add_to_levels(double *sum, double c, double budget)
{
  double threshold = budget;
  for (int l = 0; l < SPLIT_LEVELS; l++, threshold *= 0.5) sum[l] += c <= threshold ? c : 0.0;
}

// a damper's rate for the explicit step at speed V: the larger of the secant F / V and the
// slope dF/dV (n times the secant for n > 1; the slope at V = 0)
SQUEEZE_FUNCTION double explicit_rate(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return L.lin;    // the linear law: secant = slope
  if (!(s > 0.0)) return damper_slope(L, V);
  // the larger of A s^n / s and n A s^n / s, with one power (as damper_force and damper_slope
  // round them)
  const double power = damper_pow(s, L.n);
  return L.n > 1.0 ? L.n * L.A * power / s : L.A * power / s;
}

// of two speeds, the one with the larger explicit rate: the rate grows with |V| for n > 1 and
// falls for n < 1 (through vreg too, where it is the linear law's slope), so one power serves
SQUEEZE_FUNCTION double rate_speed(const DamperLaw &L, double V1, double V2)
{
  const double s1 = std::fabs(V1), s2 = std::fabs(V2);
  if (L.n > 1.0) return s1 > s2 ? s1 : s2;
  return s1 < s2 ? s1 : s2;
}

SQUEEZE_FUNCTION double fmax_(double a, double b)
{
  return a > b ? a : b;
}

// the split, at u on entry (the last drift's speeds), with the pairs' counts
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::partition(const double *u, bool stiff_only)
{
  ImplicitPair *P = pairs;
  Exec::fit(active, static_cast<std::size_t>(npairs));    // every entry set below
  int *A = Exec::data(active);
  Sums<2> counts;    // pairs and coupled pairs (weighted)
  // the speed scale of the scene for the Newton matrix's floor (speed_floor): RMS over the pairs
  // of the approach speeds that v* and the last drift give
  Sums<2> speeds;    // their squares, their number
  if (!stiff_only) {
    exec.sum(
        npairs,
        SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
          ImplicitPair &q = P[k];
          q.coupled = 1;
          q.pinned = 0;
          A[k] = k;
          const double V = q.vstar + pair_approach(q, u);
          acc.v[0] += q.weight() * (q.vstar * q.vstar + V * V);
          acc.v[1] += 2.0 * q.weight();
        },
        speeds);
    comm.sum(speeds.v, 2);
    set_speed_floor(speeds);
    pair_counts[0] = pair_counts[1] = 0.5 * speeds.v[1];
    Exec::assign(gext, 3 * static_cast<std::size_t>(nall), 0.0);
    nactive = npairs;
    build_incidence(true);
    return;
  }
  // the pairs' speeds of the last drift and their rates, and the budget m / (2 dt) per atom
  // (INFINITY: no degree of freedom free)
  Exec::fit(pair_value, static_cast<std::size_t>(npairs));    // every entry set below
  Exec::assign(share, static_cast<std::size_t>(nall), 0.0);
  // in order: the pairs add into the level sums; else every entry is set by a gather
  if (Exec::in_order)
    Exec::assign(levels, SPLIT_LEVELS * static_cast<std::size_t>(nall), 0.0);
  else
    Exec::fit(levels, SPLIT_LEVELS * static_cast<std::size_t>(nall));
  double *Rt = Exec::data(pair_value), *Bu = Exec::data(share), *Lv = Exec::data(levels);
  const double *m = mdt;
  exec.sum(
      npairs,
      SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
        ImplicitPair &q = P[k];
        q.coupled = 1;
        q.pinned = 0;
        A[k] = k;
        const double V = q.vstar + pair_approach(q, u);
        q.speed = V;
        Rt[k] = explicit_rate(q.law, rate_speed(q.law, V, q.vstar));
        acc.v[0] += q.weight() * (q.vstar * q.vstar + V * V);
        acc.v[1] += 2.0 * q.weight();
      },
      speeds);
  comm.sum(speeds.v, 2);
  set_speed_floor(speeds);
  nactive = npairs;
  if (!Exec::in_order) build_incidence(false);
  exec.for_each(
      nlocal, SQUEEZE_LAMBDA(const int i) {
        const double mi = fmax_(fmax_(m[3 * i], m[3 * i + 1]), m[3 * i + 2]);
        Bu[i] = mi == 0.0 ? INFINITY : 0.5 * mi;
      });
  comm.forward(Bu, 1);
  // per atom and level: the sum of its pairs' rates at or below B 2^-l, in pair order
  if (Exec::in_order) {
    exec.for_each(
        npairs, SQUEEZE_LAMBDA(const int k) {
          const ImplicitPair &q = P[k];
          add_to_levels(Lv + SPLIT_LEVELS * q.i, Rt[k], Bu[q.i]);
          if (q.to_j) add_to_levels(Lv + SPLIT_LEVELS * q.j, Rt[k], Bu[q.j]);
        });
  } else {
    // every pair is active here, so the incidence lists' t is the pair index k
    const int *F = Exec::data(first), *I = Exec::data(incidence);
    exec.for_each(
        nall, SQUEEZE_LAMBDA(const int a) {
          double sum[SPLIT_LEVELS];
          for (int l = 0; l < SPLIT_LEVELS; l++) sum[l] = 0.0;
          for (int x = F[a]; x < F[a + 1]; x++) add_to_levels(sum, Rt[I[x] >> 1], Bu[a]);
          for (int l = 0; l < SPLIT_LEVELS; l++) Lv[SPLIT_LEVELS * a + l] = sum[l];
        });
  }
  comm.reverse(Lv, SPLIT_LEVELS);
  // each owned atom's threshold, the largest whose sum fits its budget (0: none), to its ghosts
  exec.for_each(
      nlocal, SQUEEZE_LAMBDA(const int i) {
        const double budget = Bu[i];
        double threshold = 0.0, level = budget;
        if (!(budget < INFINITY)) threshold = INFINITY;
        for (int l = 0; l < SPLIT_LEVELS && threshold == 0.0; l++, level *= 0.5)
          if (Lv[SPLIT_LEVELS * i + l] <= budget) threshold = level;
        Bu[i] = threshold;
      });
  comm.forward(Bu, 1);
  exec.sum(
      npairs,
      SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
        ImplicitPair &q = P[k];
        const double V = q.speed;
        const bool explicit_ok =
            Rt[k] <= Bu[q.i] && Rt[k] <= Bu[q.j] && !(V > q.v_max) && !(q.vstar > q.v_max);
        const double w = q.weight();
        acc.v[0] += w;
        if (explicit_ok) {
          q.coupled = 0;
          q.force = damper_force(q.law, V);
        } else {
          acc.v[1] += w;
        }
      },
      counts);
  comm.sum(counts.v, 2);
  pair_counts[0] = counts.v[0];
  pair_counts[1] = counts.v[1];
  collect_coupled();
}

// the explicit pairs' loads and the list of the coupled pairs, with their incidence lists and
// CG's pair data
template <class Exec, class Comm> inline void ImplicitSolver<Exec, Comm>::collect_coupled()
{
  ImplicitPair *P = pairs;
  int *A = Exec::data(active);
  // their loads, -sum of their forces on each atom (+e on i, -e on j), as the gradient adds,
  // in pair order
  double *X;
  if (Exec::in_order) {
    Exec::assign(gext, 3 * static_cast<std::size_t>(nall), 0.0);
    X = Exec::data(gext);
    exec.for_each(
        npairs, SQUEEZE_LAMBDA(const int k) {
          const ImplicitPair &q = P[k];
          if (q.coupled) return;
          for (int c = 0; c < 3; c++) X[3 * q.i + c] += -q.force * q.e[c];
          if (q.to_j)
            for (int c = 0; c < 3; c++) X[3 * q.j + c] += q.force * q.e[c];
        });
  } else {
    // the incidence lists are every pair's here (t = k)
    const int *F = Exec::data(first), *I = Exec::data(incidence);
    Exec::fit(gext, 3 * static_cast<std::size_t>(nall));    // every entry set below
    X = Exec::data(gext);
    exec.for_each(
        nall, SQUEEZE_LAMBDA(const int a) {
          double sum[3] = {0.0, 0.0, 0.0};
          for (int x = F[a]; x < F[a + 1]; x++) {
            const ImplicitPair &q = P[I[x] >> 1];
            if (q.coupled) continue;
            const double w = (I[x] & 1) ? q.force : -q.force;
            for (int c = 0; c < 3; c++) sum[c] += w * q.e[c];
          }
          for (int c = 0; c < 3; c++) X[3 * a + c] = sum[c];
        });
  }
  comm.reverse(X, 3);
  nactive = exec.scan(
      npairs, SQUEEZE_LAMBDA(const int k, int &partial, const bool final) {
        if (!P[k].coupled) return;
        if (final) A[partial] = k;
        partial += 1;
      });
  // all coupled: the lists are those built for the split, without CG's pair data yet
  if (nactive < npairs || Exec::in_order)
    build_incidence(true);
  else
    pack_pair_data();
}

// the incidence lists of the active pairs, and (with_pair_data) CG's packed pair data
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::build_incidence(bool with_pair_data)
{
  Exec::assign(first, static_cast<std::size_t>(nall) + 1, 0);
  Exec::assign(incidence, 2 * static_cast<std::size_t>(nactive), 0);
  int *F = Exec::data(first), *I = Exec::data(incidence);
  const int *A = Exec::data(active);
  const ImplicitPair *P = pairs;
  const int n = nall;
  exec.for_each(
      nactive, SQUEEZE_LAMBDA(const int t) {
        const int k = A[t];
        Exec::fetch_add(F[P[k].i], 1);
        if (P[k].to_j) Exec::fetch_add(F[P[k].j], 1);
      });
  exec.scan(
      n, SQUEEZE_LAMBDA(const int a, int &partial, const bool final) {
        const int count = F[a];
        if (final) {
          F[a] = partial;
          if (a == n - 1) F[n] = partial + count;
        }
        partial += count;
      });
  // fill (C: entries so far per atom), then sort each list
  Exec::assign(cursor, static_cast<std::size_t>(nall), 0);
  int *C = Exec::data(cursor);
  exec.for_each(
      nactive, SQUEEZE_LAMBDA(const int t) {
        const int k = A[t];
        I[F[P[k].i] + Exec::fetch_add(C[P[k].i], 1)] = 2 * t;
        if (P[k].to_j) I[F[P[k].j] + Exec::fetch_add(C[P[k].j], 1)] = 2 * t + 1;
      });
  exec.for_each(
      n, SQUEEZE_LAMBDA(const int a) {
        // insertion sort: the gathers add in pair order (t follows k), whatever order the
        // fill ran in
        for (int x = F[a] + 1; x < F[a + 1]; x++) {
          const int e = I[x];
          int y = x - 1;
          while (y >= F[a] && I[y] > e) {
            I[y + 1] = I[y];
            --y;
          }
          I[y + 1] = e;
        }
      });
  if (with_pair_data) pack_pair_data();
}

template <class Exec, class Comm> inline void ImplicitSolver<Exec, Comm>::pack_pair_data()
{
  const int *A = Exec::data(active);
  const ImplicitPair *P = pairs;
  // every entry is written: the normals and atoms here, the slopes and pair vectors by the
  // gradient before anything reads them
  Exec::fit(hot, 4 * static_cast<std::size_t>(nactive));
  Exec::fit(hot_atoms, 2 * static_cast<std::size_t>(nactive));
  Exec::fit(pair_vec, 3 * static_cast<std::size_t>(nactive));
  double *H = Exec::data(hot);
  int *IJ = Exec::data(hot_atoms);
  exec.for_each(
      nactive, SQUEEZE_LAMBDA(const int t) {
        const ImplicitPair &q = P[A[t]];
        for (int c = 0; c < 3; c++) H[4 * t + c] = q.e[c];
        IJ[2 * t] = q.i;
        IJ[2 * t + 1] = q.j;
      });
}

// the atoms of the coupled pairs, and every other atom's u; u's ghosts forwarded. Where most
// pairs are coupled, nearly every atom is one of theirs, and the loops run over all atoms
// (without the three communications that finding them costs).
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::find_coupled_atoms(double *u)
{
  uncoupled_sq = 0.0;
  all_atoms = pair_counts[1] > 0.5 * pair_counts[0];
  if (all_atoms) {
    ncoupled_own = nlocal;
    ncoupled_all = nall;
    return;
  }
  Exec::assign(coupled_atoms, static_cast<std::size_t>(nall), 0);
  int *CA = Exec::data(coupled_atoms);
  Exec::assign(atom_coupled, static_cast<std::size_t>(nall), 0.0);
  double *Fl = Exec::data(atom_coupled);
  const int *F = Exec::data(first);
  // an atom's own lists, then its ghosts' on every rank (newton off: its owner holds all of
  // its pairs, also those with a ghost)
  exec.for_each(
      nall, SQUEEZE_LAMBDA(const int a) { Fl[a] = F[a + 1] > F[a] ? 1.0 : 0.0; });
  if (pair_counts[1] > 0.0) {    // (none coupled on any rank: every flag is 0 already)
    comm.reverse(Fl, 1);
    comm.forward(Fl, 1);
  }
  ncoupled_own = exec.scan(
      nlocal, SQUEEZE_LAMBDA(const int i, int &partial, const bool final) {
        if (!(Fl[i] > 0.0)) return;
        if (final) CA[partial] = i;
        partial += 1;
      });
  const int own = ncoupled_own, nl = nlocal;
  const int ghosts = exec.scan(
      nall - nlocal, SQUEEZE_LAMBDA(const int h, int &partial, const bool final) {
        if (!(Fl[nl + h] > 0.0)) return;
        if (final) CA[own + partial] = nl + h;
        partial += 1;
      });
  ncoupled_all = own + ghosts;
  const double *m = mdt, *X = Exec::data(gext);
  Sums<1> sq;
  exec.sum(
      nlocal,
      SQUEEZE_LAMBDA(const int i, Sums<1> &acc) {
        if (Fl[i] > 0.0) return;
        for (int c = 0; c < 3; c++) {
          const int k = 3 * i + c;
          if (m[k] == 0.0) continue;
          u[k] = -X[k] / m[k];
          acc.v[0] += X[k] * X[k];
        }
      },
      sq);
  comm.sum(sq.v, 1);
  uncoupled_sq = sq.v[0];
  comm.forward(u, 3);
}

}    // namespace squeeze

#endif
