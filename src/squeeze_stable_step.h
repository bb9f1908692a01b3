/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: one step of the stable mode over the atoms, the driver of both stable-mode
   fixes (fix_squeeze_stable.cpp, KOKKOS/fix_squeeze_stable_kokkos.cpp), written once over an
   execution policy (squeeze_exec.h: in order on the host; squeeze_implicit_kokkos.h: Kokkos
   kernels).
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS. After every other force of the step:
     1. each owned atom's acceleration from those forces and its held flag (held_acceleration),
        sent to the ghosts; v* = v + dt a; the solve's masses and start (held_dof_start);
     2. the pairs inside gapcut at their frozen geometry (atom_implicit_pairs);
     3. one backward-Euler step of all pairs' dampers together (the fix's solve);
     4. the pair forces of that step into f (held components keep what their fix set) and the
        pair virial: global (returned) and per atom (into the arrays' vimpl, 6 per atom).
   Atoms is the accessor of squeeze_partner_passes.h, with f(i, d) (a reference) and the list's
   atoms atom(ii), ii < inum. Side is the fix:
     const int *held_flags()          per owned atom, in Exec's memory (find_held_atoms)
     const int *image_owners()        one rank: the owned atom of each ghost, indexed by the
                                      ghost's index (nullptr: the solve exchanges its ghosts)
     void exchange(double *data, int width, bool forward)   a per-atom array's ghost exchange
     void restrict_exchange(const double *atom_flags)       the solver's restriction of them
     void sum(double *data, int count)                       a sum over the ranks
     template <class F> void with_form(const F &f)          f(FormTag, PowTag) of the pair style
     template <class Exec, class Comm> ImplicitStats solve(const Exec &, ImplicitPair *,
                                               int npairs, int nall, const double *mdt,
                                               double *u, const double *start, Comm &comm)
------------------------------------------------------------------------- */

#ifndef SQUEEZE_STABLE_STEP_H
#define SQUEEZE_STABLE_STEP_H

#include "squeeze_implicit.h"
#include "squeeze_partner_passes.h"

#include <utility>

namespace squeeze {

// The step's per-atom and per-pair arrays, kept from step to step (sized by fit: they only grow)
template <class Exec> struct StableStepArrays {
  typename Exec::Vec accel;           // per atom x 4: acceleration, held flag
  typename Exec::Vec vstar, usol;     // per atom x 3: v*, the solve's unknowns
  typename Exec::Vec mdt;             // per owned atom x 3: m / dt per degree of freedom (0: held)
  typename Exec::Vec fimpl;           // per atom x 3: the pair forces of the step
  typename Exec::Vec fimpl_before;    // per atom x 3: those of the step before (prior_forces)
  bool prior_forces = false;          // fimpl_before is of the same atoms as fimpl
  typename Exec::Vec start;           // per owned atom x 3: the solve's start (last step's forces)
  typename Exec::Vec vimpl;           // per atom x 6: the pair virial, where per-atom is asked for
  typename Exec::IVec pair_offset;    // per list atom: its first pair
  typename Exec::template Array<ImplicitPair> pairs;
  int npairs = 0;
};

struct StableStepRequest {
  int nlocal, nall, inum;
  double dt;
  bool newton;
  bool warm_start;    // the atoms are the last step's (no reneighbouring since), and so are fimpl
  bool virial_global;    // the global virial (StableStepResult::virial; otherwise left at 0)
  bool virial_atom;      // per-atom virial (vimpl)
};

// The start's extrapolation of the pair forces from the last two steps: half the linear one.
// On the n = 0.5 deck of bench/lub-shear-bench.sh at dt 1e-3 (93 tau_min, stable_tol 1e-4),
// Newton / CG iterations per solve: 3.66 / 16.36 from f(n-1) alone, 3.55 / 15.84 at 0.3,
// 3.52 / 15.52 at 0.5, 3.55 / 15.43 at 0.7, 3.58 / 15.69 at 1 (linear); n = 1: CG 16.28 ->
// 15.67, n = 1.5: 14.46 -> 14.19 at 0.5.
constexpr double START_EXTRAPOLATION = 0.5;

// The solver's communication (squeeze_implicit.h's Comm) through the fix: no exchange where the
// solve has no ghosts (one rank), none in reverse with newton off (no ghost terms)
template <class Side> struct StableStepComm {
  Side *side;
  bool newton, ghosts;
  void forward(double *data, int width)
  {
    if (ghosts) side->exchange(data, width, true);
  }
  void reverse(double *data, int width)
  {
    if (ghosts && newton) side->exchange(data, width, false);
  }
  void sum(double *data, int count) { side->sum(data, count); }
  void restrict_to(const double *atom_flags)
  {
    if (ghosts) side->restrict_exchange(atom_flags);
  }
};

struct StableStepResult {
  ImplicitStats stats;
  Sums<6> virial;    // xx yy zz xy xz yz of the step's pair forces
};

// The pairs of the list's atoms into arrays.pairs (step 2). In order, one pass into room for every
// listed neighbour; in parallel, a count per atom, its prefix sum, then the pairs at their offsets.
template <FormKind KIND, PowKind P, class Exec, class Atoms>
void build_stable_pairs(const Exec &exec, const Atoms &atoms,
                        StableStepArrays<typename Exec::Storage> &arrays, int inum,
                        const ImplicitPairInputs &in)
{
  if (Exec::in_order) {
    int bound = 0;
    for (int ii = 0; ii < inum; ii++) bound += atoms.numneigh(atoms.atom(ii));
    Exec::fit(arrays.pairs, static_cast<std::size_t>(bound) + bound / 8);
    ImplicitPair *const pairs = Exec::data(arrays.pairs);
    // through exec (in order), whose loops may be compiled for this CPU (SerialExecFma)
    int count = 0;
    int *const k = &count;
    exec.for_each(
        inum, SQUEEZE_LAMBDA(const int ii) {
          *k += atom_implicit_pairs<KIND, P>(atoms, atoms.atom(ii), in, pairs + *k);
        });
    arrays.npairs = count;
    return;
  }
  Exec::fit(arrays.pair_offset, inum);
  int *const offset = Exec::data(arrays.pair_offset);
  exec.for_each(
      inum, SQUEEZE_LAMBDA(const int ii) {
        offset[ii] = atom_implicit_pair_count(atoms, atoms.atom(ii));
      });
  arrays.npairs = exec.scan(
      inum, SQUEEZE_LAMBDA(const int ii, int &partial, const bool final) {
        const int count = offset[ii];
        if (final) offset[ii] = partial;
        partial += count;
      });
  Exec::fit(arrays.pairs, arrays.npairs);
  ImplicitPair *const pairs = Exec::data(arrays.pairs);
  exec.for_each(
      inum, SQUEEZE_LAMBDA(const int ii) {
        atom_implicit_pairs<KIND, P>(atoms, atoms.atom(ii), in, pairs + offset[ii]);
      });
}

template <class Exec, class Atoms, class Side>
StableStepResult stable_step(const Exec &exec, const Atoms &atoms, Side &side,
                             StableStepArrays<typename Exec::Storage> &arrays,
                             const StableStepRequest &req)
{
  const int nlocal = req.nlocal, nall = req.nall;
  const double dt = req.dt;
  const int *const held = side.held_flags();

  // 1. accelerations from everything but lubrication and held flags of the owned atoms, sent to
  // the ghosts (an atom that nothing moves keeps its velocity); v*; masses per degree of freedom
  // (0: held) and the guess v(n-1/2) - v*
  Exec::assign(arrays.accel, 4 * static_cast<std::size_t>(nall), 0.0);
  Exec::assign(arrays.usol, 3 * static_cast<std::size_t>(nall), 0.0);
  Exec::fit(arrays.vstar, 3 * static_cast<std::size_t>(nall));
  Exec::fit(arrays.mdt, 3 * static_cast<std::size_t>(nlocal));
  double *const accel = Exec::data(arrays.accel);
  double *const vstar = Exec::data(arrays.vstar);
  double *const usol = Exec::data(arrays.usol);
  double *const mdt = Exec::data(arrays.mdt);
  exec.for_each(
      nlocal, SQUEEZE_LAMBDA(const int i) {
        const double fi[3] = {atoms.f(i, 0), atoms.f(i, 1), atoms.f(i, 2)};
        held_acceleration(held[i], atoms.mass(i), fi, accel + 4 * i);
      });
  side.exchange(accel, 4, true);
  exec.for_each(
      nall, SQUEEZE_LAMBDA(const int i) {
        for (int d = 0; d < 3; d++) vstar[3 * i + d] = atoms.v(i, d) + dt * accel[4 * i + d];
      });
  exec.for_each(
      nlocal, SQUEEZE_LAMBDA(const int i) {
        const double m = atoms.mass(i);
        for (int d = 0; d < 3; d++)
          held_dof_start(held[i], d, m, dt, accel[4 * i + d], mdt[3 * i + d], usol[3 * i + d]);
      });

  // the solve's start where the last step's pair forces are at hand: v = v* + dt f / m, the
  // explicit step of f = f(n-1) + START_EXTRAPOLATION (f(n-1) - f(n-2)) where the step before's
  // are at hand too, else of f(n-1). Where the stiff pairs balance slowly changing loads, it
  // starts the solve a Newton iteration closer than the last drift's velocities (v = v(n-1/2)).
  double *start = nullptr;
  if (req.warm_start) {
    Exec::fit(arrays.start, 3 * static_cast<std::size_t>(nlocal));
    start = Exec::data(arrays.start);
    const double *const f_last = Exec::data(arrays.fimpl);
    const double *const f_before = arrays.prior_forces ? Exec::data(arrays.fimpl_before) : f_last;
    exec.for_each(
        3 * nlocal, SQUEEZE_LAMBDA(const int k) {
          const double f = f_last[k] + START_EXTRAPOLATION * (f_last[k] - f_before[k]);
          start[k] = mdt[k] == 0.0 ? 0.0 : f / mdt[k];
        });
  }

  // 2. the pairs; one rank: they take the owned atoms of their ghosts, and the solve has none
  const int *const owner_of = side.image_owners();
  const ImplicitPairInputs in{vstar, accel, owner_of, nlocal, req.newton, dt};
  side.with_form([&](auto form, auto pow) {
    build_stable_pairs<decltype(form)::value, decltype(pow)::value>(exec, atoms, arrays, req.inum,
                                                                    in);
  });

  // 3. the coupled step
  const bool ghosts = owner_of == nullptr;
  ImplicitPair *const pairs = Exec::data(arrays.pairs);
  StableStepResult result;
  StableStepComm<Side> comm{&side, req.newton, ghosts};
  result.stats =
      side.solve(exec, pairs, arrays.npairs, ghosts ? nall : nlocal, mdt, usol, start, comm);

  // 4. the pair forces and their virial; the last step's become the step before's
  std::swap(arrays.fimpl, arrays.fimpl_before);
  arrays.prior_forces = req.warm_start;
  Exec::assign(arrays.fimpl, 3 * static_cast<std::size_t>(nall), 0.0);
  const bool per_atom = req.virial_atom, virial = req.virial_global || per_atom;
  if (per_atom) Exec::assign(arrays.vimpl, 6 * static_cast<std::size_t>(nall), 0.0);
  double *const fimpl = Exec::data(arrays.fimpl);
  double *const vimpl = per_atom ? Exec::data(arrays.vimpl) : nullptr;
  exec.sum(
      arrays.npairs,
      SQUEEZE_LAMBDA(const int k, Sums<6> &vir) {
        const ImplicitPair &q = pairs[k];
        for (int d = 0; d < 3; d++) {
          const double fc = q.force * q.e[d];
          Exec::add(fimpl[3 * q.i + d], fc);
          if (q.to_j) Exec::add(fimpl[3 * q.j + d], -fc);
        }
        if (!virial) return;
        double del[3], w6[6];
        for (int d = 0; d < 3; d++) del[d] = atoms.x(q.i, d) - atoms.x(q.j_site, d);
        implicit_pair_virial(q, del, w6);
        for (int c = 0; c < 6; c++) vir.v[c] += q.weight() * w6[c];
        if (per_atom)
          for (int c = 0; c < 6; c++) {
            Exec::add(vimpl[6 * q.i + c], 0.5 * w6[c]);
            if (q.to_j) Exec::add(vimpl[6 * q.j + c], 0.5 * w6[c]);
          }
      },
      result.virial);
  comm.reverse(fimpl, 3);
  exec.for_each(
      nlocal, SQUEEZE_LAMBDA(const int i) {
        for (int d = 0; d < 3; d++)
          if (held_takes_force(held[i], d)) atoms.f(i, d) += fimpl[3 * i + d];
      });
  return result;
}

}    // namespace squeeze

#endif
