/* ----------------------------------------------------------------------
   squeeze-powerlaw: the Kokkos stable-mode fix (see fix_squeeze_stable_kokkos.h).
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#include "fix_squeeze_stable_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
#include "force.h"
#include "neighbor.h"
#include "neigh_list_kokkos.h"
#include "pair_squeeze_powerlaw_kokkos.h"
#include "squeeze_dispatch.h"
#include "squeeze_kokkos_exchange.h"
#include "update.h"

#include <type_traits>

using namespace LAMMPS_NS;
using squeeze::FormKind;
using squeeze::PowKind;

template <class DeviceType>
FixSqueezeStableKokkos<DeviceType>::FixSqueezeStableKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixSqueezeStable(lmp, narg, arg)
{
  // ModifyKokkos syncs nothing for this fix, so that its post_force() does not mark every host
  // array modified over the pair style's device forces; stable_step() syncs and marks what it
  // reads and writes
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = EMPTY_MASK;
  datamask_modify = EMPTY_MASK;
}

template <class DeviceType>
PairSqueezePowerlawKokkos<DeviceType> *FixSqueezeStableKokkos<DeviceType>::kk_pair() const
{
  return static_cast<PairSqueezePowerlawKokkos<DeviceType> *>(pair);
}

// through the pair style's device path where it takes one, otherwise this fix's host exchange
template <class DeviceType>
void FixSqueezeStableKokkos<DeviceType>::exchange_device(double *data, int width, bool forward)
{
  if (!kk_pair()->exchange_on_device(data, width, forward))
    squeeze_kk::exchange_device_array<DeviceType>(this, data, atom->nlocal + atom->nghost, width,
                                                  forward);
}

// One rank: solve_images() to the device, once per neighbour-list build; false on several ranks
template <class DeviceType> bool FixSqueezeStableKokkos<DeviceType>::copy_solve_images()
{
  const ExecutionSpace space = execution_space;
  execution_space = Host;    // its exchange runs on host arrays
  const int *const images = solve_images();
  execution_space = space;
  if (!images) return false;
  const int nghost = atom->nghost;
  if (image_owner_build != neighbor->ncalls || d_image_owner.extent_int(0) != nghost) {
    squeeze_kk::fit(d_image_owner, nghost, "pair:squeeze:image_owner");
    Kokkos::deep_copy(
        d_image_owner,
        Kokkos::View<const int *, LMPHostType, Kokkos::MemoryTraits<Kokkos::Unmanaged>>(images,
                                                                                        nghost));
    image_owner_build = neighbor->ncalls;
  }
  return true;
}

namespace {
template <class DeviceType>
constexpr bool host_memory =
    std::is_same<typename DeviceType::memory_space, Kokkos::HostSpace>::value;

// the in-order solve where the memory is the host's (HOST); never called otherwise
template <bool HOST> struct InOrderSolve {
  template <class Comm, class... Args> static squeeze::ImplicitStats run(Comm &, Args...)
  {
    return squeeze::ImplicitStats();
  }
};
template <> struct InOrderSolve<true> {
  template <class Comm>
  static squeeze::ImplicitStats
  run(Comm &comm, squeeze::ImplicitPair *pairs, int npairs, int nlocal, int nall, const double *mdt,
      double *u, const double *start, squeeze::ImplicitWorkspace<squeeze::SerialExec> &work,
      const squeeze::ImplicitSettings &set)
  {
    return squeeze::with_host_exec(squeeze::host_has_fma(), [&](auto exec) {
      squeeze::ImplicitSolver<decltype(exec), Comm> solver(pairs, npairs, nlocal, nall, mdt, comm,
                                                           work, exec);
      return solver.solve(u, set, start);
    });
  }
};
}    // namespace

// what the step's driver asks of the fix (squeeze_stable_step.h), in DeviceType's memory
template <class DeviceType> struct FixSqueezeStableKokkos<DeviceType>::DeviceSide {
  FixSqueezeStableKokkos *fix;
  // the solve in order (solve_in_order): its atom flags are then in host memory, so that the
  // exchanges can be restricted to the coupled pairs' atoms as the CPU style's are; otherwise
  // every atom travels
  bool in_order = false;
  const int *held_flags() const { return fix->d_held.data(); }
  const int *image_owners() const
  {
    return fix->copy_solve_images() ? fix->d_image_owner.data() - fix->atom->nlocal : nullptr;
  }
  void exchange(double *data, int width, bool forward) const
  {
    fix->exchange_device(data, width, forward);
  }
  void restrict_exchange(const double *atom_flags) const
  {
    if (in_order) fix->restrict_exchange(atom_flags);
  }
  void sum(double *data, int count) const { fix->sum_over_ranks(data, count); }
  template <class F> void with_form(const F &f) const
  {
    // (form exact: refused by the pair style's init_style())
    squeeze::with_form<false>(fix->pair->form_kind(), fix->pair->power_kind(), f);
  }
  template <class AnyExec, class Comm>
  squeeze::ImplicitStats solve(const AnyExec &, squeeze::ImplicitPair *pairs, int npairs, int nall,
                               const double *mdt, double *u, const double *start, Comm &comm)
  {
    const int nlocal = fix->atom->nlocal;
    in_order = fix->solve_in_order(npairs);
    const squeeze::ImplicitSettings set = fix->pair->stable_settings();
    if (in_order)
      return InOrderSolve<host_memory<DeviceType>>::run(comm, pairs, npairs, nlocal, nall, mdt, u,
                                                        start, fix->h_iwork, set);
    squeeze::ImplicitSolver<Exec, Comm> solver(pairs, npairs, nlocal, nall, mdt, comm,
                                               fix->d_iwork);
    return solver.solve(u, set, start);
  }
};

template <class DeviceType> void FixSqueezeStableKokkos<DeviceType>::stable_step(int vflag)
{
  auto *kp = kk_pair();
  atomKK->sync(execution_space, X_MASK | V_MASK | F_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK);
  atomKK->sync(Host, MASK_MASK);
  kp->take_atom_views();
  kp->k_params.template sync<DeviceType>();

  // held atoms (host: fix groups and masks) to the device
  find_held_atoms();
  const int nlocal = atom->nlocal;
  squeeze_kk::fit(d_held, nlocal, "pair:squeeze:held");
  {
    auto mirror = Kokkos::create_mirror_view(d_held);
    for (int i = 0; i < nlocal; i++) mirror(i) = held[i];
    Kokkos::deep_copy(d_held, mirror);
  }

  const VirialRequest vreq = virial_request(vflag);
  DeviceSide side{this};
  const squeeze::StableStepResult result =
      squeeze::stable_step(Exec(), kp->device_atoms(), side, d_arrays, step_request(vreq));
  atomKK->modified(execution_space, F_MASK);
  record_solve(result.stats);
  keep_forces_step();

  // the per-atom virial to the host arrays that compute stress/atom reads (the kk compute()
  // synced its own to them)
  const bool per_atom = vreq.atom || vreq.centroid;
  auto host_vimpl = Kokkos::create_mirror_view(d_arrays.vimpl.view);
  if (per_atom) Kokkos::deep_copy(host_vimpl, d_arrays.vimpl.view);
  add_virial(vreq, result.virial, per_atom ? host_vimpl.data() : nullptr);
  if (per_atom && force->pair == kp && vreq.atom) kp->k_vatom.template modify<LMPHostType>();
}

// stable_serial: in host memory (OpenMP, Serial) the solve can run as the CPU style's, on the same
// arrays: its loops in order on this thread, with its symmetric Gauss-Seidel preconditioner
// (about half the CG iterations of block Jacobi) and without a kernel launch per pass. With one
// thread that is faster at every size; with more, below about 30,000 pairs per rank (measured
// with 2 threads: bench/kokkos-size-bench.sh), where the launches (hundreds per solve) and not
// the pairs set the step's time. The choice is the same on every rank (the two solvers'
// collective calls differ).
template <class DeviceType> bool FixSqueezeStableKokkos<DeviceType>::solve_in_order(int npairs)
{
  using Mode = PairSqueezePowerlaw::StableSerial;
  const Mode mode = pair->stable_serial_mode();
  if (!host_memory<DeviceType> || mode == Mode::NO) return false;
  if (mode == Mode::YES || typename DeviceType::execution_space().concurrency() == 1) return true;
  int most = npairs;
  if (comm->nprocs > 1) MPI_Allreduce(&npairs, &most, 1, MPI_INT, MPI_MAX, world);
  return most < PairSqueezePowerlaw::STABLE_SERIAL_PAIRS;
}

namespace LAMMPS_NS {
template class FixSqueezeStableKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixSqueezeStableKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
