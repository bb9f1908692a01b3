/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the force loop over one atom's partners, the body of both pair styles.
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS: the CPU style (pair_squeeze_powerlaw.cpp) and the Kokkos
   kernel (KOKKOS/pair_squeeze_powerlaw_kokkos.h) run partner_forces() with an accessor of their
   own data (Partners below), so the loop is written once.

   The partners go in blocks of BLOCK: first the in-range test of the whole block without a
   branch (in a dilute suspension it is a coin toss per pair), then stage 1 of the force
   (squeeze_pair.h) for the partners inside gapcut, then stage 2 with the scatter. A block lets
   the out-of-order core overlap the stages of many pairs; BLOCK = 1 is the plain loop, pair after
   pair, for GPU threads, whose registers would not hold a block.

   Partners provides, for atom i and its neighbour list:
     int j(int jj)                          the jj-th neighbour, NEIGHMASK applied
     double x(int j, int d), v(int j, int d), radius(int j)
     const PairParams &params(int j)        the type pair (i, j)
     double inv_stop_rate(const PairParams &, int j) vreg auto's cap (inv_stop_rate_for), else 0;
                                            called only where CAP (a run with vreg auto)
     void add(int j, const double *f, const double *del)
                                            force f on i from j at del = x_i - x_j: scatter -f
                                            on j where the style does, and tally
------------------------------------------------------------------------- */

#ifndef SQUEEZE_PAIR_LOOP_H
#define SQUEEZE_PAIR_LOOP_H

#include "squeeze_exec.h"
#include "squeeze_pair.h"

namespace squeeze {

// The parts of one pair that both loops below share
namespace partner {
  // del = x_i - x_j; returns |del|^2
  template <class Partners>
  SQUEEZE_FORCEINLINE_FUNCTION double offset(const Partners &partners, const double *xi, int j,
                                             double *del)
  {
    for (int d = 0; d < 3; d++) del[d] = xi[d] - partners.x(j, d);
    return del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
  }

  // (v_i - v_j) . del
  template <class Partners>
  SQUEEZE_FORCEINLINE_FUNCTION double approach(const Partners &partners, const double *vi, int j,
                                               const double *del)
  {
    double dvdx = 0.0;
    for (int d = 0; d < 3; d++) dvdx += (vi[d] - partners.v(j, d)) * del[d];
    return dvdx;
  }

  // the force fpair del on i: into sum, and to partners.add()
  template <class Partners>
  SQUEEZE_FORCEINLINE_FUNCTION void add(const Partners &partners, int j, const double *del,
                                        double fpair, double *sum)
  {
    const double f[3] = {del[0] * fpair, del[1] * fpair, del[2] * fpair};
    for (int d = 0; d < 3; d++) sum[d] += f[d];
    partners.add(j, f, del);
  }
}    // namespace partner

// Blocks of BLOCK partners (the host)
template <FormKind KIND, PowKind P, bool CAP, int BLOCK> struct PartnerLoop {
  template <class Partners>
  SQUEEZE_FORCEINLINE_FUNCTION static void run(const Partners &partners, const double *xi,
                                               const double *vi, double radi, int jnum, double *sum)
  {
    // local arrays, which no access through the atoms' pointers can alias; PairForceStage is
    // trivially constructible, so they cost nothing until written
    int near_j[BLOCK];
    double near_del[BLOCK][4];    // x_i - x_j, |x_i - x_j|^2
    PairForceStage near_stage[BLOCK];

    for (int block = 0; block < jnum; block += BLOCK) {
      const int block_end = block + BLOCK < jnum ? block + BLOCK : jnum;
      int near = 0;
      for (int jj = block; jj < block_end; jj++) {
        const int j = partners.j(jj);
        double *const del = near_del[near];
        del[3] = partner::offset(partners, xi, j, del);
        const double reach = radi + partners.radius(j) + partners.params(j).gapcut;
        near_j[near] = j;
        near += del[3] <= reach * reach;
      }

      for (int k = 0; k < near; k++) {
        const int j = near_j[k];
        const double *const del = near_del[k];
        const PairParams &p = partners.params(j);
        near_stage[k] = pair_fpair_stage<KIND, P, CAP>(
            p, std::sqrt(del[3]), radi, partners.radius(j), partner::approach(partners, vi, j, del),
            CAP ? partners.inv_stop_rate(p, j) : 0.0);
      }

      for (int k = 0; k < near; k++) {
        const int j = near_j[k];
        const double fpair = pair_force_finish<KIND, P, CAP>(partners.params(j), near_stage[k]);
        partner::add(partners, j, near_del[k], fpair, sum);
      }
    }
  }
};

// One partner at a time (GPU threads): no arrays, which would live in local memory
template <FormKind KIND, PowKind P, bool CAP> struct PartnerLoop<KIND, P, CAP, 1> {
  template <class Partners>
  SQUEEZE_FORCEINLINE_FUNCTION static void run(const Partners &partners, const double *xi,
                                               const double *vi, double radi, int jnum, double *sum)
  {
    for (int jj = 0; jj < jnum; jj++) {
      const int j = partners.j(jj);
      double del[3];
      const double rsq = partner::offset(partners, xi, j, del);
      const PairParams &p = partners.params(j);
      const double radj = partners.radius(j);
      const double reach = radi + radj + p.gapcut;
      if (rsq > reach * reach) continue;
      const double fpair = pair_fpair<KIND, P, CAP>(p, std::sqrt(rsq), radi, radj,
                                                    partner::approach(partners, vi, j, del),
                                                    CAP ? partners.inv_stop_rate(p, j) : 0.0);
      partner::add(partners, j, del, fpair, sum);
    }
  }
};

// The force on atom i (position xi, velocity vi, radius radi) from its jnum partners, added to
// fi; every pair's force goes to partners.add(). Partners, xi and vi are taken by value: local
// copies that no store of a force can alias, so that they stay in registers. CAP: the run has a
// pair with vreg auto, whose cap is then tested (squeeze_dispatch.h: with_cap).
template <FormKind KIND, PowKind P, bool CAP, int BLOCK, class Partners>
SQUEEZE_FORCEINLINE_FUNCTION void
partner_forces(const Partners partners, const double xi0, const double xi1, const double xi2,
               const double vi0, const double vi1, const double vi2, double radi, int jnum,
               double *fi)
{
  const double xi[3] = {xi0, xi1, xi2}, vi[3] = {vi0, vi1, vi2};
  double sum[3] = {0.0, 0.0, 0.0};
  PartnerLoop<KIND, P, CAP, BLOCK>::run(partners, xi, vi, radi, jnum, sum);
  for (int d = 0; d < 3; d++) fi[d] += sum[d];
}

}    // namespace squeeze

#endif
