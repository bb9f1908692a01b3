/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the passes over one atom's partners besides the force (squeeze_pair_loop.h):
   the smallest relaxation time, the paper forms' range count, vreg auto's partner count and the
   stable mode's pairs. Both pair styles and both stable-mode fixes run these bodies, the CPU
   classes in a loop over the list and the Kokkos classes in a kernel, each with an accessor of
   its own data (Atoms below).
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS. Atoms provides, for the neighbour list and the atoms:
     int numneigh(int i), neighbor(int i, int jj)   i's jj-th neighbour, NEIGHMASK applied
     double x(int i, int d), v(int i, int d), radius(int i), mass(int i)
     double share(int i)                            vreg auto's inverse mass share (shares exist
                                                    only where some pair has vreg auto)
     const PairParams &params(int i, int j)         the type pair of atoms i and j
     bool listed_twice(int i, int j)                a full list's entry of a pair that the list
                                                    also holds at j, skipped where a pair counts
                                                    once (false for a half list)
------------------------------------------------------------------------- */

#ifndef SQUEEZE_PARTNER_PASSES_H
#define SQUEEZE_PARTNER_PASSES_H

#include "squeeze_pair.h"

namespace squeeze {

// f(j, del, rsq, p) for every listed partner j of atom i within gapcut + extra of its surface;
// del = x_i - x_j, rsq = |del|^2, p the pair's parameters
template <class Atoms, class F>
SQUEEZE_FORCEINLINE_FUNCTION void for_partners_within(const Atoms &a, int i, double extra,
                                                      const F &f)
{
  const int jnum = a.numneigh(i);
  for (int jj = 0; jj < jnum; jj++) {
    const int j = a.neighbor(i, jj);
    double del[3], rsq = 0.0;
    for (int d = 0; d < 3; d++) {
      del[d] = a.x(i, d) - a.x(j, d);
      rsq += del[d] * del[d];
    }
    const PairParams &p = a.params(i, j);
    const double reach = a.radius(i) + a.radius(j) + p.gapcut + extra;
    if (rsq > reach * reach) continue;
    f(j, del, rsq, p);
  }
}

// (v_i - v_j) . del
template <class Atoms>
SQUEEZE_FORCEINLINE_FUNCTION double approach_of(const Atoms &a, int i, int j, const double *del)
{
  double dvdx = 0.0;
  for (int d = 0; d < 3; d++) dvdx += (a.v(i, d) - a.v(j, d)) * del[d];
  return dvdx;
}

// The smallest relaxation time tau = m_eff / (dF/dV) of atom i's pairs inside gapcut
// (pair_relaxation_time; INFINITY where none moves). capping: the law as the plain mode applies it,
// with vreg auto's cap; the stable mode has none.
template <FormKind KIND, class Atoms>
SQUEEZE_FUNCTION double atom_relaxation_time(const Atoms &a, int i, bool capping, double dt)
{
  double tau = INFINITY;
  for_partners_within(a, i, 0.0, [&](int j, const double *del, double rsq, const PairParams &p) {
    const double inv_stop =
        capping && p.vreg_auto ? inv_stop_rate_for(p, a.share(i), a.share(j), dt) : 0.0;
    const double t = pair_relaxation_time<KIND>(p, std::sqrt(rsq), a.radius(i), a.radius(j),
                                                approach_of(a, i, j, del), a.mass(i), a.mass(j),
                                                inv_stop, dt, capping);
    if (t < tau) tau = t;
  });
  return tau;
}

// The pair evaluations outside a paper form's fitted c range: their number, smallest and
// largest c. Plain data, so that it is a Kokkos reduction's value too.
struct OutsideTally {
  double count, cmin, cmax;
  SQUEEZE_FUNCTION static OutsideTally none() { return OutsideTally{0.0, INFINITY, 0.0}; }
};

// atom i's listed pairs inside gapcut whose c lies outside the form's range, into t
template <FormKind KIND, class Atoms>
SQUEEZE_FUNCTION void atom_outside_range(const Atoms &a, int i, OutsideTally &t)
{
  for_partners_within(a, i, 0.0, [&](int j, const double *del, double rsq, const PairParams &p) {
    const double c = pair_c_outside_range<KIND>(p, std::sqrt(rsq), a.radius(i), a.radius(j),
                                                approach_of(a, i, j, del));
    if (c == 0.0) return;
    t.count += 1.0;
    if (c < t.cmin) t.cmin = c;
    if (c > t.cmax) t.cmax = c;
  });
}

// vreg auto: tally(j) for each listed partner j of i that can come inside gapcut before the next
// neighbour-list build (within gapcut + skin now: no pair closes by more than the skin in between),
// the pairs that an atom's mass share is divided among (inv_stop_rate_for)
template <class Atoms, class Tally>
SQUEEZE_FUNCTION void atom_capped_partners(const Atoms &a, int i, double skin, const Tally &tally)
{
  for_partners_within(a, i, skin, [&](int j, const double *, double, const PairParams &p) {
    if (p.vreg_auto) tally(j);
  });
}

// What the stable mode's pairs take besides the atoms: per atom (owned and ghost) the velocities
// v* that the other forces give (x 3) and the held flag (accel[4 i + 3] != 0: infinite mass);
// owner_of (one rank, nullptr otherwise): the owned atom of each ghost, indexed by the ghost's
// index, whose unknowns the pair then takes (its position stays the ghost's, j_site)
struct ImplicitPairInputs {
  const double *vstar;
  const double *accel;
  const int *owner_of;
  int nlocal;
  bool newton;
  double dt;
};

// the number of stable-mode pairs at atom i: its partners inside gapcut, each pair once
template <class Atoms> SQUEEZE_FUNCTION int atom_implicit_pair_count(const Atoms &a, int i)
{
  int n = 0;
  for_partners_within(a, i, 0.0, [&](int j, const double *, double, const PairParams &) {
    if (!a.listed_twice(i, j)) n++;
  });
  return n;
}

// atom i's stable-mode pairs (implicit_pair: frozen geometry, damper law, v* approach speed, gap
// guard) into out, in list order; returns their number (atom_implicit_pair_count)
template <FormKind KIND, PowKind P, class Atoms>
SQUEEZE_FUNCTION int atom_implicit_pairs(const Atoms &a, int i, const ImplicitPairInputs &in,
                                         ImplicitPair *out)
{
  int k = 0;
  for_partners_within(a, i, 0.0, [&](int j, const double *del, double rsq, const PairParams &p) {
    if (a.listed_twice(i, j)) return;
    // guard and Newton cap scale with the pair's reduced mass; a held atom has infinite mass
    const double mu = implicit_reduced_mass(a.mass(i), a.mass(j), in.accel[4 * i + 3] != 0.0,
                                            in.accel[4 * j + 3] != 0.0);
    ImplicitPair &q = out[k++];
    implicit_pair<KIND, P>(q, p, del, std::sqrt(rsq), a.radius(i), a.radius(j), in.vstar + 3 * i,
                           in.vstar + 3 * j, mu, in.dt);
    q.i = i;
    q.j = (in.owner_of && j >= in.nlocal) ? in.owner_of[j] : j;
    q.j_site = j;
    q.to_j = (in.newton || j < in.nlocal) ? 1 : 0;
  });
  return k;
}

}    // namespace squeeze

#endif
