/* ----------------------------------------------------------------------
   squeeze-powerlaw: the stable mode's fix (see fix_squeeze_stable.h).
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "fix_squeeze_stable.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "pair_squeeze_powerlaw.h"
#include "squeeze_compat.h"
#include "squeeze_dispatch.h"
#include "update.h"
#include "utils.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;
using squeeze::FormKind;

FixSqueezeStable::FixSqueezeStable(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pair(nullptr)
{
  comm_forward = 4;                        // accelerations and held flags, solver vectors
  comm_reverse = squeeze::SPLIT_LEVELS;    // solver vectors, split level sums
}

int FixSqueezeStable::setmask()
{
  return POST_FORCE;
}

void FixSqueezeStable::init()
{
  if (!pair)
    error->all(FLERR,
               "fix SQUEEZE_STABLE is internal to pair_style squeeze/powerlaw ... stable yes: the "
               "pair style creates it");
  find_holding_fixes();
  warned_unconverged = 0;
  unconverged_run = 0.0;
}

void FixSqueezeStable::setup(int vflag)
{
  post_force(vflag);
}

void FixSqueezeStable::post_force(int vflag)
{
  if (implicit_now()) stable_step(vflag);
}

bool FixSqueezeStable::implicit_now() const
{
  return update->whichflag == 1;
}

double FixSqueezeStable::mass_of(int i) const
{
  return atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
}

/* ----------------------------------------------------------------------
   ghost exchanges: the pack functions of GhostExchange
------------------------------------------------------------------------- */

int FixSqueezeStable::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  return ghosts.pack_forward(n, list, buf);
}

void FixSqueezeStable::unpack_forward_comm(int n, int first, double *buf)
{
  ghosts.unpack_forward(n, first, buf);
}

int FixSqueezeStable::pack_reverse_comm(int n, int first, double *buf)
{
  return ghosts.pack_reverse(n, first, buf);
}

void FixSqueezeStable::unpack_reverse_comm(int n, int *list, double *buf)
{
  ghosts.unpack_reverse(n, list, buf);
}

/* ----------------------------------------------------------------------
   held atoms
------------------------------------------------------------------------- */

// Fixes that hold atoms in the solve (infinite mass): an atom outside every time-integration
// fix's group does not move; fix move prescribes its atoms' motion; fix setforce and fix freeze
// set the force of the components they name (their groups; a setforce region is not looked at).
void FixSqueezeStable::find_holding_fixes()
{
  integrate_groups = move_groups = 0;
  set_groups.clear();
  for (int k = 0; k < modify->nfix; k++) {
    Fix *fix = modify->fix[k];
    if (utils::strmatch(fix->style, "^move"))
      move_groups |= fix->groupbit;
    else if (fix->time_integrate)
      integrate_groups |= fix->groupbit;
    if (utils::strmatch(fix->style, "^freeze")) set_groups.emplace_back(fix->groupbit, 7);
    const int comps = squeeze_compat::setforce_components(fix);
    if (comps) set_groups.emplace_back(fix->groupbit, comps);
  }
}

void FixSqueezeStable::find_held_atoms()
{
  const int nlocal = atom->nlocal;
  const int *const mask = atom->mask;
  held.assign(nlocal, 0);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & integrate_groups) || (mask[i] & move_groups)) held[i] = squeeze::HELD_STILL | 7;
    for (const auto &g : set_groups)
      if (mask[i] & g.first) held[i] |= g.second;
  }
}

/* ----------------------------------------------------------------------
   the step
------------------------------------------------------------------------- */

namespace {
// the solver's communication: the fix's exchanges and MPI sums
// (none where the solve has no ghosts: one rank)
struct FixComm {
  FixSqueezeStable *fix;
  MPI_Comm world;
  bool newton, ghosts;
  void forward(double *data, int width)
  {
    if (ghosts) fix->exchange(data, width, true);
  }
  void reverse(double *data, int width)
  {
    if (ghosts && newton) fix->exchange(data, width, false);    // newton off: no ghost terms
  }
  void sum(double *data, int count)
  {
    MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_DOUBLE, MPI_SUM, world);
  }
  void restrict_to(const double *atom_flags)
  {
    if (ghosts) fix->restrict_exchange(atom_flags);
  }
};
}    // namespace

// The solver's pairs from the neighbour list (squeeze::implicit_pair: frozen geometry, damper
// law, v* approach speed, gap guard), written into an array that only grows (its length is the
// list's, an upper bound), through local pointers: a store into a std::vector member would make
// the compiler reload every member array of the loop after it. owner_of (one rank): the owned
// atom of each ghost, indexed by the ghost's index; a pair's j is then that atom (its position
// stays the ghost's, j_site), and the solve has no ghosts.
template <FormKind KIND, squeeze::PowKind P>
void FixSqueezeStable::build_implicit_pairs(const int *owner_of)
{
  const NeighList *const list = pair->list;
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  std::size_t bound = 0;
  for (int ii = 0; ii < inum; ii++) bound += list->numneigh[ilist[ii]];
  if (ipairs.size() < bound) ipairs.resize(bound + bound / 8);
  squeeze::ImplicitPair *const pairs = ipairs.data();
  const PairSqueezePowerlaw::HostAtoms atoms = pair->host_atoms();
  const squeeze::ImplicitPairInputs in{
      vstar.data(), accel.data(), owner_of, atom->nlocal, force->newton_pair != 0, update->dt};
  int k = 0;
  for (int ii = 0; ii < inum; ii++)
    k += squeeze::atom_implicit_pairs<KIND, P>(atoms, ilist[ii], in, pairs + k);
  n_ipairs = k;
}

// After every other force (and at set-up): the new velocities of the next drift solve one
// backward-Euler step of all pairs' dampers together; the lubrication forces that produce them
// through the integrator go into f and the pair virial.
void FixSqueezeStable::stable_step(int vflag)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const double dt = update->dt;
  double **f = atom->f;
  double **v = atom->v;
  find_held_atoms();
  // accelerations from everything but lubrication (the pair's compute() added none) and held
  // flags of the owned atoms, sent to the ghosts; an atom that nothing moves keeps its velocity
  accel.resize(4 * static_cast<std::size_t>(nall));    // owned set here, ghosts by the exchange
  for (int i = 0; i < nlocal; i++)
    squeeze::held_acceleration(held[i], mass_of(i), f[i], &accel[4 * i]);
  exchange(accel.data(), 4, true);
  const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
  vstar.resize(n3);
  for (int i = 0; i < nall; i++)
    for (int d = 0; d < 3; d++) vstar[3 * i + d] = v[i][d] + dt * accel[4 * i + d];
  // masses per degree of freedom (0: held), the guess v(n-1/2) - v*, the pairs
  mdt.resize(3 * static_cast<std::size_t>(nlocal));
  usol.resize(n3);    // owned set here, ghosts by the solver's first exchange
  for (int i = 0; i < nlocal; i++) {
    const double m = mass_of(i);
    for (int d = 0; d < 3; d++)
      squeeze::held_dof_start(held[i], d, m, dt, accel[4 * i + d], mdt[3 * i + d], usol[3 * i + d]);
  }
  // one rank: every ghost is an image of an owned atom, whose unknowns its pairs then take, so
  // that the solve exchanges nothing (its terms are those the images' exchanges would add)
  const int *const images = solve_images();
  const int *const owner_of = images ? images - nlocal : nullptr;
  squeeze::with_form(pair->form_kind(), pair->power_kind(), [&](auto form, auto pow) {
    build_implicit_pairs<decltype(form)::value, decltype(pow)::value>(owner_of);
  });

  const bool solve_ghosts = owner_of == nullptr;
  FixComm fc{this, world, force->newton_pair != 0, solve_ghosts};
  squeeze::ImplicitSolver<squeeze::SerialExec, FixComm> solver(
      ipairs.data(), n_ipairs, nlocal, solve_ghosts ? nall : nlocal, mdt.data(), fc, iwork);
  const squeeze::ImplicitStats st = solver.solve(usol.data(), pair->stable_settings());
  record_solve(st);

  // the implicit pair forces into f (held components keep what their fix set) and the virial
  fimpl.assign(n3, 0.0);
  Pair *top = force->pair;
  // the integrator's virial request of this step (the pair's own fdotr flag is cleared once
  // compute() has taken f . r, before these forces existed); per atom: vatom, and cvatom for
  // centroid stress where the top-level pair style keeps one
  const bool vglobal = vflag & (VIRIAL_PAIR | VIRIAL_FDOTR);
  const bool vatom = (vflag & (VIRIAL_ATOM | VIRIAL_CENTROID)) && top->vatom;
  const bool cvatom = (vflag & VIRIAL_CENTROID) && top->cvflag_atom && top->cvatom;
  for (int k = 0; k < n_ipairs; k++) {
    const squeeze::ImplicitPair &q = ipairs[k];
    double fk[3];
    for (int d = 0; d < 3; d++) {
      fk[d] = q.force * q.e[d];
      fimpl[3 * q.i + d] += fk[d];
      if (q.to_j) fimpl[3 * q.j + d] -= fk[d];
    }
    if (vglobal || vatom || cvatom) {
      double del[3], w6[6];
      for (int d = 0; d < 3; d++) del[d] = atom->x[q.i][d] - atom->x[q.j_site][d];
      squeeze::implicit_pair_virial(q, del, w6);
      if (vglobal)
        for (int c = 0; c < 6; c++) top->virial[c] += q.weight() * w6[c];
      if (vatom)
        for (int c = 0; c < 6; c++) {
          top->vatom[q.i][c] += 0.5 * w6[c];
          if (q.to_j) top->vatom[q.j][c] += 0.5 * w6[c];
        }
      if (cvatom)
        for (int c = 0; c < 9; c++) {
          const double w = 0.5 * w6[c < 6 ? c : c - 3];    // central force: symmetric tensor
          top->cvatom[q.i][c] += w;
          if (q.to_j) top->cvatom[q.j][c] += w;
        }
    }
  }
  if (force->newton_pair && solve_ghosts) exchange(fimpl.data(), 3, false);
  for (int i = 0; i < nlocal; i++)
    for (int d = 0; d < 3; d++)
      if (squeeze::held_takes_force(held[i], d)) f[i][d] += fimpl[3 * i + d];
}

/* ----------------------------------------------------------------------
   statistics
------------------------------------------------------------------------- */

// Statistics of one solve for the log line, and the warning where it did not converge
void FixSqueezeStable::record_solve(const squeeze::ImplicitStats &st)
{
  ++stat_solves;
  stat_newton += st.newton;
  stat_cg += st.cg;
  stat_guard += st.guard_rounds > 0 ? 1 : 0;
  stat_newton_max = MAX(stat_newton_max, st.newton);
  stat_residual_max = MAX(stat_residual_max, st.residual);
  stat_pairs += st.pairs;
  stat_passes += st.passes;
  stat_coupled += st.coupled_pairs;
  if (!st.converged || st.guard_violations) {
    ++stat_unconverged;
    unconverged_run += 1.0;
    const squeeze::ImplicitSettings set = pair->stable_settings();
    if (comm->me == 0 && warned_unconverged < 10)
      error->warning(
          FLERR,
          "pair squeeze/powerlaw: stable step {} did not converge: relative residual {:.3g} "
          "after {} Newton iterations (stable_tol {:.3g}, stable_iter {}), {} pairs closing "
          "below half the gap floor; raise stable_iter or reduce the time step{}",
          update->ntimestep, st.residual, st.newton, set.tol, set.max_newton, st.guard_violations,
          warned_unconverged == 9 ? " (further warnings of this run suppressed)" : "");
    ++warned_unconverged;
  }
}

// The solver's iterations since the last report, with the pair style's stiffness log line
void FixSqueezeStable::report_solver()
{
  if (stat_solves == 0) return;
  if (comm->me == 0)
    utils::logmesg(
        lmp,
        "pair squeeze/powerlaw: step {}: stable mode: {} solves, Newton iterations {:.3g} per "
        "solve (max {}), CG iterations {:.3g} per solve, largest relative residual {:.3g}, "
        "coupled pairs {:.3g}% of {:.4g} per solve, {:.3g} passes over them per solve{}\n",
        update->ntimestep, stat_solves, double(stat_newton) / stat_solves, stat_newton_max,
        double(stat_cg) / stat_solves, stat_residual_max,
        stat_pairs > 0.0 ? 100.0 * stat_coupled / stat_pairs : 0.0, stat_pairs / stat_solves,
        double(stat_passes) / stat_solves,
        stat_unconverged ? fmt::format(", {} not converged", stat_unconverged) : std::string());
  stat_solves = stat_newton = stat_cg = stat_unconverged = stat_guard = stat_passes = 0;
  stat_newton_max = 0;
  stat_residual_max = 0.0;
  stat_pairs = stat_coupled = 0.0;
}
