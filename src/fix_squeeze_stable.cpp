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
#include "neighbor.h"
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
    // a fix that reshapes the other forces (projects or averages them) would need the implicit
    // forces, which come after it, inside its constraint: not something the solve can hold
    for (const char *constraint : {"^aveforce", "^lineforce", "^planeforce"})
      if (utils::strmatch(fix->style, constraint))
        error->all(FLERR,
                   "pair_style squeeze/powerlaw ... stable yes: fix {} (fix {}) reshapes the "
                   "forces, but the stable mode adds the lubrication forces after every fix, "
                   "outside its constraint; use stable no with it, or hold its atoms with fix "
                   "setforce, fix freeze or fix move",
                   fix->id, fix->style);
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

// what the step's driver asks of the fix (squeeze_stable_step.h), in host memory
struct FixSqueezeStable::HostSide {
  FixSqueezeStable *fix;
  const int *held_flags() const { return fix->held.data(); }
  // one rank: every ghost is an image of an owned atom, whose unknowns its pairs then take, so
  // that the solve exchanges nothing (its terms are those the images' exchanges would add)
  const int *image_owners() const
  {
    const int *const images = fix->solve_images();
    return images ? images - fix->atom->nlocal : nullptr;
  }
  void exchange(double *data, int width, bool forward) { fix->exchange(data, width, forward); }
  void restrict_exchange(const double *atom_flags) { fix->restrict_exchange(atom_flags); }
  void sum(double *data, int count) { fix->sum_over_ranks(data, count); }
  template <class F> void with_form(const F &f) const
  {
    squeeze::with_form(fix->pair->form_kind(), fix->pair->power_kind(), f);
  }
  template <class Exec, class Comm>
  squeeze::ImplicitStats solve(const Exec &exec, squeeze::ImplicitPair *pairs, int npairs, int nall,
                               const double *mdt, double *u, const double *start, Comm &comm) const
  {
    squeeze::ImplicitSolver<Exec, Comm> solver(pairs, npairs, fix->atom->nlocal, nall, mdt, comm,
                                               fix->iwork, exec);
    return solver.solve(u, fix->pair->stable_settings(), start);
  }
};

// After every other force (and at set-up): the new velocities of the next drift solve one
// backward-Euler step of all pairs' dampers together; the lubrication forces that produce them
// through the integrator go into f and the pair virial.
void FixSqueezeStable::stable_step(int vflag)
{
  find_held_atoms();
  const VirialRequest vreq = virial_request(vflag);
  HostSide side{this};
  const squeeze::StableStepRequest req = step_request(vreq);
  const squeeze::StableStepResult result = squeeze::with_host_exec(fma_loops, [&](auto exec) {
    return squeeze::stable_step(exec, pair->host_atoms(), side, arrays, req);
  });
  record_solve(result.stats);
  keep_forces_step();
  add_virial(vreq, result.virial, arrays.vimpl.data());
}

squeeze::StableStepRequest FixSqueezeStable::step_request(const VirialRequest &vreq) const
{
  return squeeze::StableStepRequest{atom->nlocal,
                                    atom->nlocal + atom->nghost,
                                    pair->list->inum,
                                    update->dt,
                                    force->newton_pair != 0,
                                    neighbor->ago > 0 && forces_step == update->ntimestep - 1 &&
                                        forces_nlocal == atom->nlocal,
                                    vreq.global,
                                    vreq.atom || vreq.centroid};
}

FixSqueezeStable::VirialRequest FixSqueezeStable::virial_request(int vflag) const
{
  const Pair *const top = force->pair;
  VirialRequest req;
  req.global = vflag & (VIRIAL_PAIR | VIRIAL_FDOTR);
  req.atom = (vflag & (VIRIAL_ATOM | VIRIAL_CENTROID)) && top->vatom;
  req.centroid = (vflag & VIRIAL_CENTROID) && top->cvflag_atom && top->cvatom;
  return req;
}

void FixSqueezeStable::add_virial(const VirialRequest &req, const squeeze::Sums<6> &vir,
                                  const double *vimpl)
{
  Pair *const top = force->pair;
  if (req.global)
    for (int c = 0; c < 6; c++) top->virial[c] += vir.v[c];
  if (!req.atom && !req.centroid) return;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) {
    const double *const w6 = vimpl + 6 * static_cast<std::size_t>(i);
    if (req.atom)
      for (int c = 0; c < 6; c++) top->vatom[i][c] += w6[c];
    if (req.centroid)    // central force: symmetric tensor
      for (int c = 0; c < 9; c++) top->cvatom[i][c] += w6[c < 6 ? c : c - 3];
  }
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
