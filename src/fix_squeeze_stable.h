/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the stable mode of pair_style squeeze/powerlaw ... stable yes, an internal
   fix that the pair style creates last in init_style().
   SPDX-License-Identifier: GPL-2.0-or-later

   The stable mode takes every lubricated pair's damper implicitly over the step, as one coupled
   problem (squeeze_implicit.h). It needs every other force of the step (loads, contacts, gravity),
   which are known only after all other fixes have added theirs: at this fix's post_force(). The
   fix owns the mode's state: the velocities v* the other forces give, the held atoms, the
   solver's pairs and work vectors, its statistics and its ghost exchanges. From the pair style
   it reads the per-type-pair parameters, the form, the neighbour list and the solver settings.
   The step itself is squeeze_stable_step.h, over this fix's host arrays (HostSide);
   KOKKOS/fix_squeeze_stable_kokkos.h runs the same driver on a Kokkos device.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(SQUEEZE_STABLE,FixSqueezeStable);
// clang-format on
#else

#ifndef LMP_FIX_SQUEEZE_STABLE_H
#define LMP_FIX_SQUEEZE_STABLE_H

#include "atom.h"
#include "comm.h"
#include "fix.h"
#include "squeeze_exchange.h"
#include "squeeze_stable_step.h"
#include "update.h"

#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixSqueezeStable : public Fix {
 public:
  FixSqueezeStable(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  void attach(class PairSqueezePowerlaw *owner) { pair = owner; }
  // the log line of the solves since the last one (the pair style's check steps)
  void report_solver();
  // this run's solves that did not converge: the pair style's extract("stable_unconverged")
  double unconverged_run = 0.0;

  // the solver's ghost exchanges of per-atom arrays in host memory (squeeze_exchange.h)
  void exchange(double *data, int width, bool forward)
  {
    ghosts.exchange(lmp, static_cast<Fix *>(this), data, width, forward);
  }
  void restrict_exchange(const double *atom_flags) { ghosts.restrict_to(atom_flags); }
  // (one rank: nothing to do; the solver sums a few values per pass, and an MPI_Allreduce on
  // one rank still costs a call into MPI per sum)
  void sum_over_ranks(double *data, int count)
  {
    if (comm->nprocs > 1) MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_DOUBLE, MPI_SUM, world);
  }
  // One rank: the owned atom of every ghost (its periodic image), indexed by the ghost's index
  // minus nlocal, whose unknowns the solve takes for the ghost's, so that it exchanges nothing.
  // Several ranks: nullptr (the solve's ghosts are exchanged).
  const int *solve_images()
  {
    if (comm->nprocs > 1 || atom->nghost == 0) return nullptr;
    return ghosts.image_owners(lmp, static_cast<Fix *>(this)).data();
  }

 protected:
  class PairSqueezePowerlaw *pair;

  // one coupled implicit step of all pairs (dynamics only; minimisation takes plain forces)
  virtual void stable_step(int vflag);
  bool implicit_now() const;

  // held atoms (infinite mass in the solve), per owned atom: bits 0-2 force components set by a
  // fix, bit 3 not moved; the fixes that hold them, found at init
  std::vector<int> held;
  int integrate_groups = 0, move_groups = 0;
  std::vector<std::pair<int, int>> set_groups;    // (groupbit, components set)
  void find_holding_fixes();
  void find_held_atoms();

  // the virial of the integrator's request of this step (the pair's own fdotr flag is cleared
  // once compute() has taken f . r, before the stable step's forces existed): global, and per
  // atom (vatom, and cvatom for centroid stress where the top-level pair style keeps one)
  struct VirialRequest {
    bool global, atom, centroid;
  };
  VirialRequest virial_request(int vflag) const;
  // what the driver needs of this step (squeeze_stable_step.h)
  squeeze::StableStepRequest step_request(const VirialRequest &vreq) const;
  // the step's pair virial into the top-level pair style's: vimpl (6 per atom, host memory)
  // where per-atom virial is asked for
  void add_virial(const VirialRequest &req, const squeeze::Sums<6> &vir, const double *vimpl);

  // the step whose pair forces the arrays keep (-1: none), and its atom count: where the next
  // step has the same atoms (no reneighbouring since), they start its solve
  bigint forces_step = -1;
  int forces_nlocal = -1;
  void keep_forces_step()
  {
    forces_step = update->ntimestep;
    forces_nlocal = atom->nlocal;
  }

  // statistics of the solves since the last report, and the warning of one that did not converge
  void record_solve(const squeeze::ImplicitStats &st);
  long stat_solves = 0, stat_newton = 0, stat_cg = 0, stat_unconverged = 0, stat_guard = 0,
       stat_passes = 0;
  int stat_newton_max = 0, warned_unconverged = 0;
  double stat_residual_max = 0.0, stat_pairs = 0.0, stat_coupled = 0.0;

 private:
  squeeze_exchange::GhostExchange ghosts;
  squeeze::StableStepArrays<squeeze::SerialExec> arrays;
  squeeze::ImplicitWorkspace<squeeze::SerialExec> iwork;
  const bool fma_loops = squeeze::host_has_fma();    // the solver's passes for AVX2 with FMA
  struct HostSide;    // the driver's view of this fix (squeeze_stable_step.h)
};

}    // namespace LAMMPS_NS

#endif
#endif
