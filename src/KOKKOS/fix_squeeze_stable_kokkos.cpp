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

template <class DeviceType>
void FixSqueezeStableKokkos<DeviceType>::exchange_device(double *data, int width, bool forward)
{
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
// the solver's communication: device arrays through the fix's ghost exchange, MPI sums (no
// exchange where the solve has no ghosts: one rank). host_flags: the solver's atom flags are in
// host memory, so that the exchanges can be restricted to the coupled pairs' atoms as the CPU
// style's are; otherwise every atom travels (the device buffers' copies).
template <class DeviceType> struct SqueezeKokkosComm {
  FixSqueezeStableKokkos<DeviceType> *fix;
  MPI_Comm world;
  bool newton, ghosts, host_flags;
  void forward(double *data, int width)
  {
    if (ghosts) fix->exchange_device(data, width, true);
  }
  void reverse(double *data, int width)
  {
    if (ghosts && newton) fix->exchange_device(data, width, false);    // newton off: none
  }
  void sum(double *data, int count)
  {
    MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_DOUBLE, MPI_SUM, world);
  }
  void restrict_to(const double *atom_flags)
  {
    if (ghosts && host_flags) fix->restrict_exchange(atom_flags);
  }
};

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
  static squeeze::ImplicitStats run(Comm &comm, squeeze::ImplicitPair *pairs, int npairs,
                                    int nlocal, int nall, const double *mdt, double *u,
                                    squeeze::ImplicitWorkspace<squeeze::SerialExec> &work,
                                    const squeeze::ImplicitSettings &set)
  {
    squeeze::ImplicitSolver<squeeze::SerialExec, Comm> solver(pairs, npairs, nlocal, nall, mdt,
                                                              comm, work);
    return solver.solve(u, set);
  }
};
}    // namespace

template <class DeviceType> void FixSqueezeStableKokkos<DeviceType>::stable_step(int vflag)
{
  auto *kp = kk_pair();
  atomKK->sync(execution_space, X_MASK | V_MASK | F_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK);
  atomKK->sync(Host, MASK_MASK);
  kp->take_atom_views();
  const int nlocal = kp->nlocal, nall = kp->nall;
  auto f = kp->f;
  auto v = kp->v;
  auto rmass = kp->rmass;
  const double dt = update->dt;
  using Range = Kokkos::RangePolicy<DeviceType>;

  // held atoms (host: fix groups and masks) to the device
  find_held_atoms();
  squeeze_kk::fit(d_held, nlocal, "pair:squeeze:held");
  {
    auto mirror = Kokkos::create_mirror_view(d_held);
    for (int i = 0; i < nlocal; i++) mirror(i) = held[i];
    Kokkos::deep_copy(d_held, mirror);
  }

  // accelerations from everything but lubrication and held flags of the owned atoms, sent to the
  // ghosts; an atom that nothing moves keeps its velocity
  squeeze_kk::fit(d_accel, 4 * static_cast<std::size_t>(nall), "pair:squeeze:accel");
  squeeze_kk::fit(d_vstar, 3 * static_cast<std::size_t>(nall), "pair:squeeze:vstar");
  squeeze_kk::fit(d_usol, 3 * static_cast<std::size_t>(nall), "pair:squeeze:usol");
  squeeze_kk::fit(d_mdt, 3 * static_cast<std::size_t>(nlocal), "pair:squeeze:mdt");
  Kokkos::deep_copy(d_accel, 0.0);
  Kokkos::deep_copy(d_usol, 0.0);
  {
    auto accel_ = d_accel;
    auto held_ = d_held;
    auto f_ = f;
    auto m_ = rmass;
    Kokkos::parallel_for(
        Range(0, nlocal), KOKKOS_LAMBDA(const int i) {
          const double fi[3] = {f_(i, 0), f_(i, 1), f_(i, 2)};
          squeeze::held_acceleration(held_(i), m_(i), fi, &accel_(4 * i));
        });
  }
  exchange_device(d_accel.data(), 4, true);
  {
    // v*, masses per degree of freedom (0: held), the guess v(n-1/2) - v*
    auto accel_ = d_accel;
    auto vstar_ = d_vstar;
    auto mdt_ = d_mdt;
    auto usol_ = d_usol;
    auto held_ = d_held;
    auto v_ = v;
    auto m_ = rmass;
    Kokkos::parallel_for(
        Range(0, nall), KOKKOS_LAMBDA(const int i) {
          for (int d = 0; d < 3; d++) vstar_(3 * i + d) = v_(i, d) + dt * accel_(4 * i + d);
        });
    Kokkos::parallel_for(
        Range(0, nlocal), KOKKOS_LAMBDA(const int i) {
          for (int d = 0; d < 3; d++)
            squeeze::held_dof_start(held_(i), d, m_(i), dt, accel_(4 * i + d), mdt_(3 * i + d),
                                    usol_(3 * i + d));
        });
  }
  kp->k_params.template sync<DeviceType>();
  // one rank: the pairs take the owned atoms of their ghosts, and the solve has no ghosts
  const bool images = copy_solve_images();
  // (form exact: refused by the pair style's init_style())
  squeeze::with_form<false>(kp->form_kind(), kp->power_kind(), [&](auto form, auto pow) {
    build_implicit_pairs_kk<decltype(form)::value, decltype(pow)::value>(images);
  });

  const int solve_nall = images ? nlocal : nall;
  const bool in_order = solve_in_order(n_ipairs);
  SqueezeKokkosComm<DeviceType> kc{this, world, force->newton_pair != 0, !images, in_order};
  if (in_order) {
    record_solve(InOrderSolve<host_memory<DeviceType>>::run(kc, d_ipairs.data(), n_ipairs, nlocal,
                                                            solve_nall, d_mdt.data(), d_usol.data(),
                                                            h_iwork, pair->stable_settings()));
  } else {
    squeeze::ImplicitSolver<Exec, SqueezeKokkosComm<DeviceType>> solver(
        d_ipairs.data(), n_ipairs, nlocal, solve_nall, d_mdt.data(), kc, d_iwork);
    record_solve(solver.solve(d_usol.data(), pair->stable_settings()));
  }
  implicit_forces_kk(vflag, images);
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

// The pairs inside gapcut, in list order: a count per list entry, its prefix sum, then the pairs
// (squeeze::atom_implicit_pairs, the CPU fix's body). A full list holds a pair of owned atoms
// twice; the solve takes it from its lower index. images: a ghost j's unknowns are its owned
// atom's (d_image_owner).
template <class DeviceType>
template <FormKind KIND, PowKind P>
void FixSqueezeStableKokkos<DeviceType>::build_implicit_pairs_kk(const bool images)
{
  auto *kp = kk_pair();
  const auto atoms = kp->device_atoms();
  auto ilist = static_cast<NeighListKokkos<DeviceType> *>(kp->list)->d_ilist;
  const int inum = kp->list->inum;
  const squeeze::ImplicitPairInputs in{
      d_vstar.data(), d_accel.data(),          images ? d_image_owner.data() - kp->nlocal : nullptr,
      kp->nlocal,     force->newton_pair != 0, update->dt};
  using Range = Kokkos::RangePolicy<DeviceType>;

  squeeze_kk::fit(d_pair_count, inum, "pair:squeeze:pair_count");
  auto count = d_pair_count;
  Kokkos::parallel_for(
      Range(0, inum), KOKKOS_LAMBDA(const int ii) {
        count(ii) = squeeze::atom_implicit_pair_count(atoms, ilist(ii));
      });
  int total = 0;
  Kokkos::parallel_scan(
      Range(0, inum),
      KOKKOS_LAMBDA(const int ii, int &offset, const bool final) {
        const int c = count(ii);
        if (final) count(ii) = offset;
        offset += c;
      },
      total);
  n_ipairs = total;
  if (d_ipairs.extent(0) < static_cast<std::size_t>(total))
    d_ipairs = Kokkos::View<squeeze::ImplicitPair *, DeviceType>("pair:squeeze:ipairs",
                                                                 total + total / 8 + 16);
  auto pairs = d_ipairs;
  Kokkos::parallel_for(
      Range(0, inum), KOKKOS_LAMBDA(const int ii) {
        squeeze::atom_implicit_pairs<KIND, P>(atoms, ilist(ii), in, &pairs(count(ii)));
      });
}

// The implicit pair forces into f (held components keep what their fix set) and the virial of
// the integrator's request (global and per atom), as the CPU class's stable_step() adds them
template <class DeviceType>
void FixSqueezeStableKokkos<DeviceType>::implicit_forces_kk(int vflag, bool images)
{
  auto *kp = kk_pair();
  const int nlocal = kp->nlocal, nall = kp->nall;
  Pair *top = force->pair;
  const bool vglobal = vflag & (VIRIAL_PAIR | VIRIAL_FDOTR);
  const bool vatom = (vflag & (VIRIAL_ATOM | VIRIAL_CENTROID)) && top->vatom;
  const bool cvatom = (vflag & VIRIAL_CENTROID) && top->cvflag_atom && top->cvatom;
  const bool per_atom = vatom || cvatom;
  squeeze_kk::fit(d_fimpl, 3 * static_cast<std::size_t>(nall), "pair:squeeze:fimpl");
  Kokkos::deep_copy(d_fimpl, 0.0);
  if (per_atom) {
    squeeze_kk::fit(d_vimpl, 6 * static_cast<std::size_t>(nall), "pair:squeeze:vimpl");
    Kokkos::deep_copy(d_vimpl, 0.0);
  }
  auto fimpl = d_fimpl;
  auto vimpl = d_vimpl;
  auto pairs = d_ipairs;
  auto x_ = kp->x;
  squeeze::Sums<6> vir;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, n_ipairs),
      KOKKOS_LAMBDA(const int k, squeeze::Sums<6> &acc) {
        const squeeze::ImplicitPair &q = pairs(k);
        for (int d = 0; d < 3; d++) {
          const double fc = q.force * q.e[d];
          Kokkos::atomic_add(&fimpl(3 * q.i + d), fc);
          if (q.to_j) Kokkos::atomic_add(&fimpl(3 * q.j + d), -fc);
        }
        double del[3], w6[6];
        for (int d = 0; d < 3; d++) del[d] = x_(q.i, d) - x_(q.j_site, d);
        squeeze::implicit_pair_virial(q, del, w6);
        for (int c = 0; c < 6; c++) acc.v[c] += q.weight() * w6[c];
        if (per_atom)
          for (int c = 0; c < 6; c++) {
            Kokkos::atomic_add(&vimpl(6 * q.i + c), 0.5 * w6[c]);
            if (q.to_j) Kokkos::atomic_add(&vimpl(6 * q.j + c), 0.5 * w6[c]);
          }
      },
      vir);
  if (force->newton_pair && !images) exchange_device(d_fimpl.data(), 3, false);
  auto f_ = kp->f;
  auto held_ = d_held;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, nlocal), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; d++)
          if (squeeze::held_takes_force(held_(i), d)) f_(i, d) += fimpl(3 * i + d);
      });
  atomKK->modified(execution_space, F_MASK);
  if (vglobal)
    for (int c = 0; c < 6; c++) top->virial[c] += vir.v[c];
  if (per_atom) {
    // the host arrays compute stress/atom reads (the kk compute() synced its own to them)
    auto h = Kokkos::create_mirror_view(d_vimpl);
    Kokkos::deep_copy(h, d_vimpl);
    for (int i = 0; i < nall; i++) {
      if (vatom)
        for (int c = 0; c < 6; c++) top->vatom[i][c] += h(6 * i + c);
      if (cvatom)
        for (int c = 0; c < 9; c++) top->cvatom[i][c] += h(6 * i + (c < 6 ? c : c - 3));
    }
    if (top == kp && vatom) kp->k_vatom.template modify<LMPHostType>();
  }
}

namespace LAMMPS_NS {
template class FixSqueezeStableKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixSqueezeStableKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
