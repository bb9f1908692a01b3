/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw/kk.
   SPDX-License-Identifier: GPL-2.0-or-later

   Follows LAMMPS's KOKKOS conventions (pair_gran_hooke_history_kokkos.cpp, pair_lj_cut_kokkos.cpp):
   AtomKokkos views with sync/modified by datamask, the neighbour request adjusted after the CPU
   class made it, forces and per-atom virial combined as NeedDup / AtomicDup choose, per-atom
   virial in a DualView, fdotr virial for half lists. Only public Kokkos API. The loop body is
   the CPU style's, squeeze::partner_forces(), on the same PairParams, copied to the device once per
   init_one() (restart, run, fix adapt).
------------------------------------------------------------------------- */

#include "pair_squeeze_powerlaw_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
#include "comm_kokkos.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "kokkos.h"
#include "memory_kokkos.h"
#include "modify.h"
#include "neigh_list_kokkos.h"
#include "neighbor.h"
#include "squeeze_compat.h"
#include "squeeze_dispatch.h"
#include "squeeze_kokkos_exchange.h"
#include "fix_squeeze_stable_kokkos.h"
#include "update.h"

#include <cstring>
#include <string>
#include <type_traits>

using namespace LAMMPS_NS;
using squeeze::FormKind;
using squeeze::PowKind;

/* ---------------------------------------------------------------------- */

template <class DeviceType>
PairSqueezePowerlawKokkos<DeviceType>::PairSqueezePowerlawKokkos(LAMMPS *lmp) :
    PairSqueezePowerlaw(lmp), neighflag(HALF), nlocal(0), nall(0)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read =
      X_MASK | V_MASK | F_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK | ENERGY_MASK | VIRIAL_MASK;
  datamask_modify = F_MASK | ENERGY_MASK | VIRIAL_MASK;
#if SQUEEZE_KK_DEVICE_COMM
  reverse_comm_device = 1;    // CommKokkos: reverse exchanges through the kokkos pack functions
#endif
}

template <class DeviceType> PairSqueezePowerlawKokkos<DeviceType>::~PairSqueezePowerlawKokkos()
{
  if (copymode) return;
  memoryKK->destroy_kokkos(k_eatom, eatom);
  memoryKK->destroy_kokkos(k_vatom, vatom);
  eatom = nullptr;
  vatom = nullptr;
}

// pair_style squeeze/powerlaw/kk takes the CPU style's keywords; a new pair_style command
// (new coefficient file) invalidates the device tables
template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::settings(int narg, char **arg)
{
  d_cells.clear();
  PairSqueezePowerlaw::settings(narg, arg);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::init_style()
{
  if (form_kind() == FormKind::EXACT)
    error->all(
        FLERR,
        "pair_style squeeze/powerlaw/kk: form exact (the host-only reference evaluator) is not "
        "available with Kokkos; use the CPU style (no -sf kk, or pair_style squeeze/powerlaw) "
        "for form exact, or a coefficient-file form (default: OCTAVE, relative error < 1e-12)");

  if (!atom->rmass_flag)
    error->all(FLERR, "pair_style squeeze/powerlaw/kk needs per-atom masses (atom_style sphere)");

  PairSqueezePowerlaw::init_style();

  // the CPU class made a plain half list request; make it a Kokkos one, half or full
  neighflag = lmp->kokkos->neighflag;
  if (neighflag != FULL && neighflag != HALF && neighflag != HALFTHREAD)
    error->all(FLERR, "pair_style squeeze/powerlaw/kk: package kokkos neigh must be half or full");
  const bool host = std::is_same<DeviceType, LMPHostType>::value &&
      !std::is_same<DeviceType, LMPDeviceType>::value;
  const bool device = std::is_same<DeviceType, LMPDeviceType>::value;
  squeeze_compat::kokkos_list_request(this, neighbor, host, device, neighflag == FULL);
#if SQUEEZE_KK_DEVICE_COMM
  // as CommKokkos would take it (it copies the package kokkos settings at its init, after this
  // one; comm_style tiled has no device path), both directions or neither
  device_comm = std::is_same<DeviceType, LMPDeviceType>::value &&
      dynamic_cast<CommKokkos *>(comm) &&
      !(lmp->kokkos->forward_pair_comm_classic || lmp->kokkos->reverse_pair_comm_classic);
  if (device_comm && comm->me == 0)
    utils::logmesg(lmp, "pair squeeze/powerlaw/kk: ghost exchanges in device memory\n");
#endif

  // per-type-pair parameters (filled by init_one) and the largest radius per type, on the device
  const int nt = atom->ntypes;
  k_params = SqueezeParamsDual<DeviceType>("pair:squeeze:params", nt + 1, nt + 1);
  d_cells.clear();
  d_maxrad = Kokkos::View<double *, DeviceType>("pair:squeeze:maxrad", nt + 1);
  Kokkos::View<const double *, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h_maxrad(
      maxrad, nt + 1);
  auto m_maxrad = Kokkos::create_mirror_view(d_maxrad);
  Kokkos::deep_copy(m_maxrad, h_maxrad);
  Kokkos::deep_copy(d_maxrad, m_maxrad);
}

// The device copy of one per-n table (OCTAVE cells, x^n), made on first use after init_style.
template <class DeviceType>
const double *PairSqueezePowerlawKokkos<DeviceType>::device_table(const double *host_cells,
                                                                  std::size_t size)
{
  if (!host_cells) return nullptr;    // A4, A5, B3: coefficients only
  for (const auto &entry : d_cells)
    if (entry.first == host_cells) return entry.second.data();
  Kokkos::View<double *, DeviceType> table("pair:squeeze:cells", size);
  Kokkos::View<const double *, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> host(
      host_cells, size);
  auto mirror = Kokkos::create_mirror_view(table);
  Kokkos::deep_copy(mirror, host);
  Kokkos::deep_copy(table, mirror);
  d_cells.emplace_back(host_cells, table);
  return table.data();
}

template <class DeviceType> double PairSqueezePowerlawKokkos<DeviceType>::init_one(int i, int j)
{
  const double cut = PairSqueezePowerlaw::init_one(i, j);
  squeeze::PairParams p = pair_params(i, j);
  p.form.cells = device_table(p.form.cells, squeeze::octave::TABLE_SIZE);
  p.form.power = device_table(p.form.power, squeeze::power::TABLE_SIZE);
  k_params.h_view(i, j) = p;
  k_params.h_view(j, i) = p;
  k_params.template modify<LMPHostType>();
  return cut;
}

/* ----------------------------------------------------------------------
   radii against the neighbour cutoff, at reneighbouring, on the device; the CPU class's check
   (host data) runs only to report an atom that grew beyond it
------------------------------------------------------------------------- */

namespace {
template <class DeviceType> struct SqueezeRadiusCheck {
  typedef DeviceType device_type;
  typedef int value_type;
  typename ArrayTypes<DeviceType>::t_float_1d_randomread radius;
  typename ArrayTypes<DeviceType>::t_int_1d_randomread type;
  Kokkos::View<const double *, DeviceType> maxrad;
  KOKKOS_INLINE_FUNCTION void operator()(const int i, int &count) const
  {
    if (radius[i] > maxrad[type[i]]) count++;
  }
};
}    // namespace

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::check_radii_on_device()
{
  SqueezeRadiusCheck<DeviceType> check{radius, type, d_maxrad};
  int count = 0;
  Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, nlocal), check, count);
  if (count) {
    atomKK->sync(Host, RADIUS_MASK | TYPE_MASK | TAG_MASK);
    check_radii_against_cutoff();
  }
}

/* ---------------------------------------------------------------------- */

// the atom views and counts of this step (after the syncs of the caller)
template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::take_atom_views()
{
  x = atomKK->k_x.view<DeviceType>();
  v = atomKK->k_v.view<DeviceType>();
  f = atomKK->k_f.view<DeviceType>();
  radius = atomKK->k_radius.view<DeviceType>();
  rmass = atomKK->k_rmass.view<DeviceType>();
  type = atomKK->k_type.view<DeviceType>();
  nlocal = atom->nlocal;
  nall = atom->nlocal + atom->nghost;
}

template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::compute(int eflag_in, int vflag_in)
{
  if (neighflag == FULL) no_virial_fdotr_compute = 1;
  ev_init(eflag_in, vflag_in, 0);

  // the force is dissipative: per-atom energy is zero, but must exist for compute pe/atom
  if (eflag_atom) {
    memoryKK->destroy_kokkos(k_eatom, eatom);
    memoryKK->create_kokkos(k_eatom, eatom, maxeatom, "pair:eatom");
  }
  if (vflag_atom) {
    memoryKK->destroy_kokkos(k_vatom, vatom);
    memoryKK->create_kokkos(k_vatom, vatom, maxvatom, "pair:vatom");
    d_vatom = k_vatom.template view<DeviceType>();
  }

  atomKK->sync(execution_space, datamask_read);
  if (eflag_either || vflag_either)
    atomKK->modified(execution_space, datamask_modify);
  else
    atomKK->modified(execution_space, F_MASK);
  k_params.template sync<DeviceType>();

  take_atom_views();

  if (neighbor->ago == 0) check_radii_on_device();
  if (vreg_auto_any && !implicit_now() && shares_stale()) count_partners_kk();

  // one dispatch per compute(): form x power x cap x list flavour x newton x scatter x virial; the
  // specialised powers only for OCTAVE, the paper forms (comparisons) take the general pow
  // (stable mode in dynamics: no force here; stable_step() adds the implicit ones)
  EV_FLOAT ev;
  if (!implicit_now()) {
    // (form exact: refused by init_style())
    squeeze::with_form<false>(form_kind(), pow_kind, [&](auto form, auto pow) {
      squeeze::with_cap(vreg_auto_any, [&](auto cap) {
        dispatch<decltype(form)::value, decltype(pow)::value, decltype(cap)::value>(ev);
      });
    });
  }

  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.template sync<LMPHostType>();
  }
  if (vflag_fdotr) pair_virial_fdotr_compute(this);

  // the CPU class's diagnostics with this style's device reductions (form exact: refused)
  if (diagnose_next || (check_every > 0 && update->ntimestep % check_every == 0))
    diagnose_by<false>(
        [&](auto form) {
          return smallest_relaxation_time_kk<decltype(form)::value>();
        },
        [&](auto form, double &count, double &cmin, double &cmax) {
          count_outside_range_kk<decltype(form)::value>(count, cmin, cmax);
        });
}

// Reduction functors join partial results; Kokkos 3 calls join() on volatile references,
// Kokkos 4 (LAMMPS 2025) on plain ones.
#if KOKKOS_VERSION < 40000
#define SQUEEZE_KK_JOIN_ARGS(T, a, b) volatile T &a, const volatile T &b
#else
#define SQUEEZE_KK_JOIN_ARGS(T, a, b) T &a, const T &b
#endif

// The diagnostics' reductions over the atoms (squeeze_partner_passes.h). Functors, not lambdas:
// nvcc refuses extended lambdas in protected member functions.
namespace {
template <class DeviceType, FormKind KIND> struct SqueezeRelaxationTime {
  typedef DeviceType device_type;
  typedef double value_type;
  SqueezeDeviceAtoms<DeviceType> atoms;
  int capping;    // the law as the mode applies it: the stable mode has no vreg auto cap
  double dt;
  KOKKOS_INLINE_FUNCTION void init(double &tau) const { tau = INFINITY; }
  KOKKOS_INLINE_FUNCTION void join(SQUEEZE_KK_JOIN_ARGS(double, tau, other)) const
  {
    if (other < tau) tau = other;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int ii, double &tau) const
  {
    const double t = squeeze::atom_relaxation_time<KIND>(atoms, atoms.atom(ii), capping, dt);
    if (t < tau) tau = t;
  }
};

template <class DeviceType, FormKind KIND> struct SqueezeOutsideRange {
  typedef DeviceType device_type;
  typedef squeeze::OutsideTally value_type;
  SqueezeDeviceAtoms<DeviceType> atoms;
  KOKKOS_INLINE_FUNCTION void init(value_type &t) const { t = squeeze::OutsideTally::none(); }
  KOKKOS_INLINE_FUNCTION void join(SQUEEZE_KK_JOIN_ARGS(value_type, t, other)) const
  {
    t.count += other.count;
    if (other.cmin < t.cmin) t.cmin = other.cmin;
    if (other.cmax > t.cmax) t.cmax = other.cmax;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int ii, value_type &t) const
  {
    squeeze::atom_outside_range<KIND>(atoms, atoms.atom(ii), t);
  }
};
}    // namespace

template <class DeviceType>
SqueezeDeviceAtoms<DeviceType> PairSqueezePowerlawKokkos<DeviceType>::device_atoms()
{
  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  SqueezeDeviceAtoms<DeviceType> atoms;
  atoms.d_neighbors = k_list->d_neighbors;
  atoms.d_ilist = k_list->d_ilist;
  atoms.d_numneigh = k_list->d_numneigh;
  atoms.xs = x;
  atoms.vs = v;
  atoms.fs = f;
  atoms.radii = radius;
  atoms.rmass = rmass;
  atoms.types = type;
  atoms.par = k_params.template view<DeviceType>();
  atoms.shares = d_shares;
  atoms.nlocal = nlocal;
  atoms.full = neighflag == FULL;
  return atoms;
}

// minimum over the list and the ranks
template <class DeviceType>
template <FormKind KIND>
double PairSqueezePowerlawKokkos<DeviceType>::smallest_relaxation_time_kk()
{
  SqueezeRelaxationTime<DeviceType, KIND> kernel{device_atoms(), implicit_now() ? 0 : 1,
                                                 update->dt};
  double tau = INFINITY;
  Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, list->inum), kernel, tau);
  double all = tau;
  MPI_Allreduce(&tau, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  return all;
}

template <class DeviceType>
template <FormKind KIND>
void PairSqueezePowerlawKokkos<DeviceType>::count_outside_range_kk(double &count, double &cmin,
                                                                   double &cmax)
{
  SqueezeOutsideRange<DeviceType, KIND> kernel{device_atoms()};
  squeeze::OutsideTally tally = squeeze::OutsideTally::none();
  Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, list->inum), kernel, tally);
  count = tally.count;
  cmin = tally.cmin;
  cmax = tally.cmax;
}

template <class DeviceType>
template <FormKind KIND, PowKind POW, bool CAP>
void PairSqueezePowerlawKokkos<DeviceType>::dispatch(EV_FLOAT &ev)
{
  const bool newton = force->newton_pair != 0;
  if (neighflag == FULL) {
    launch<KIND, POW, CAP, FULL, 0>(ev);    // no writes to j: newton unused
  } else if (neighflag == HALF) {
    if (newton)
      launch<KIND, POW, CAP, HALF, 1>(ev);
    else
      launch<KIND, POW, CAP, HALF, 0>(ev);
  } else {
    if (newton)
      launch<KIND, POW, CAP, HALFTHREAD, 1>(ev);
    else
      launch<KIND, POW, CAP, HALFTHREAD, 0>(ev);
  }
}

template <class DeviceType>
template <FormKind KIND, PowKind POW, bool CAP, int NEIGHFLAG, int NEWTON_PAIR>
void PairSqueezePowerlawKokkos<DeviceType>::launch(EV_FLOAT &ev)
{
  using Plain = PairSqueezePowerlawKernel<DeviceType, KIND, POW, CAP, NEIGHFLAG, NEWTON_PAIR, 0>;
  using Tally = PairSqueezePowerlawKernel<DeviceType, KIND, POW, CAP, NEIGHFLAG, NEWTON_PAIR, 1>;
  const int inum = list->inum;
  // host threads take 64 atoms at a time, dynamically: the pairs inside gapcut, not the atoms,
  // set a thread's work
  using PairPolicy = Kokkos::RangePolicy<DeviceType, Kokkos::Schedule<Kokkos::Dynamic>>;
  const Kokkos::ChunkSize chunk(64 / Plain::ATOMS);
  // per-thread copies exactly when LAMMPS's NeedDup asks for them (half/thread lists, CPU threads)
  const bool need_dup = std::is_same<typename NeedDup<NEIGHFLAG, DeviceType>::value,
                                     Kokkos::Experimental::ScatterDuplicated>::value;
  if (need_dup) prepare_thread_forces();
  auto scatter_into = [&](auto &kernel) {
    using namespace Kokkos::Experimental;
    if (need_dup) {
      kernel.thread_f = thread_forces;
      if (vflag_atom)
        kernel.dup_vatom = create_scatter_view<ScatterSum, ScatterDuplicated>(d_vatom);
    } else {
      kernel.ndup_f = create_scatter_view<ScatterSum, ScatterNonDuplicated>(f);
      if (vflag_atom)
        kernel.ndup_vatom = create_scatter_view<ScatterSum, ScatterNonDuplicated>(d_vatom);
    }
  };
  auto contribute = [&](auto &kernel) {
    if (!need_dup) return;
    contribute_thread_forces();
    if (vflag_atom) Kokkos::Experimental::contribute(d_vatom, kernel.dup_vatom);
  };
  if (vflag_global || vflag_atom) {
    Tally kernel;
    fill_kernel(kernel);
    scatter_into(kernel);
    Kokkos::parallel_reduce(PairPolicy(0, Tally::items(inum), chunk), kernel, ev);
    contribute(kernel);
  } else {
    Plain kernel;
    fill_kernel(kernel);
    scatter_into(kernel);
    Kokkos::parallel_for(PairPolicy(0, Plain::items(inum), chunk), kernel);
    contribute(kernel);
  }
}

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::prepare_thread_forces()
{
  static_assert(std::is_same<typename AT::t_f_array::array_layout, Kokkos::LayoutRight>::value,
                "ThreadForces takes f as 3 values per atom");
  const std::size_t stride = 3 * f.extent(0);
  const std::size_t size = (thread_forces.token.size() - 1) * stride;
  // a new view is zero, as the copies are between steps
  if (d_thread_copies.extent(0) != size)
    d_thread_copies = Kokkos::View<double *, DeviceType>("pair:squeeze:thread_forces", size);
  thread_forces.f = f.data();
  thread_forces.copies = d_thread_copies.data();
  thread_forces.stride = stride;
}

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::contribute_thread_forces()
{
  const ThreadForces forces = thread_forces;
  const int copies = forces.token.size() - 1;
  if (copies == 0) return;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, 3 * nall), KOKKOS_LAMBDA(const int k) {
        double sum = 0.0;
        for (int c = 0; c < copies; c++) {
          double &value = forces.copies[c * forces.stride + k];
          sum += value;
          value = 0.0;
        }
        forces.f[k] += sum;
      });
}

// everything but the force scatter
template <class DeviceType>
template <class Kernel>
void PairSqueezePowerlawKokkos<DeviceType>::fill_kernel(Kernel &kernel)
{
  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  kernel.x = x;
  kernel.v = v;
  kernel.radius = radius;
  kernel.rmass = rmass;
  kernel.dt = update->dt;
  kernel.type = type;
  kernel.d_neighbors = k_list->d_neighbors;
  kernel.d_ilist = k_list->d_ilist;
  kernel.d_numneigh = k_list->d_numneigh;
  kernel.params = k_params.template view<DeviceType>();
  kernel.shares = d_shares;
  kernel.nlocal = nlocal;
  kernel.inum = list->inum;
  kernel.vflag_global = vflag_global;
  kernel.vflag_atom = vflag_atom;
  kernel.fma_loop = fma_loop;
}
// vreg auto in packings: the CPU class's count_partners() on the device (atomic counts, once per
// neighbour-list build, then the inverse shares z / m); a full list counts each pair at its own i
// only
template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::count_partners_kk()
{
  shares_build = neighbor->ncalls;
  const double skin = neighbor->skin;
  squeeze_kk::fit(d_shares, nall, "pair:squeeze:partners");
  Kokkos::deep_copy(d_shares, 0.0);
  const auto atoms = device_atoms();
  auto z = d_shares;
  const int nlocal_ = nlocal;
  const bool to_j = neighflag != FULL;
  const bool newton = force->newton_pair != 0;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, list->inum), KOKKOS_LAMBDA(const int ii) {
        const int i = atoms.atom(ii);
        squeeze::atom_capped_partners(atoms, i, skin, [&](int j) {
          Kokkos::atomic_add(&z(i), 1.0);
          if (to_j && (newton || j < nlocal_)) Kokkos::atomic_add(&z(j), 1.0);
        });
      });
  if (newton && to_j) exchange_device(d_shares.data(), 1, false);
  exchange_device(d_shares.data(), 1, true);
  auto m_ = rmass;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, nall),
      KOKKOS_LAMBDA(const int i) { z(i) = squeeze::inverse_mass_share(m_(i), z(i)); });
  // the host copy, for single() and shares_stale()
  auto host = Kokkos::create_mirror_view(d_shares);
  Kokkos::deep_copy(host, d_shares);
  shares.assign(host.data(), host.data() + nall);
}

/* ----------------------------------------------------------------------
   ghost exchanges in the device's memory
------------------------------------------------------------------------- */

template <class DeviceType>
bool PairSqueezePowerlawKokkos<DeviceType>::exchange_on_device(double *data, int width,
                                                               bool forward)
{
#if SQUEEZE_KK_DEVICE_COMM
  if (!device_comm) return false;
  comm_data = data;
  comm_width = width;
  // CommKokkos takes the device path for a style whose execution space is the device's: this
  // one's where the device is not the host (in a host build, package kokkos comm device: marked
  // so for the exchange)
  const ExecutionSpace space = execution_space;
  execution_space = Device;
  if (forward)
    comm->forward_comm(this, width);
  else
    comm->reverse_comm(this, width);
  execution_space = space;
  comm_data = nullptr;
  return true;
#else
  (void) data;
  (void) width;
  (void) forward;
  return false;
#endif
}

#if SQUEEZE_KK_DEVICE_COMM
template <class DeviceType>
int PairSqueezePowerlawKokkos<DeviceType>::pack_forward_comm_kokkos(int n, DAT::tdual_int_1d k_list,
                                                                    squeeze_kk::CommBuffer &k_buf,
                                                                    int, int *)
{
  auto list = k_list.template view<DeviceType>();
  auto buf = k_buf.template view<DeviceType>();
  const double *const data = comm_data;
  const int w = comm_width;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < w; c++) buf(w * k + c) = data[w * list(k) + c];
      });
  return n * w;
}

template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::unpack_forward_comm_kokkos(
    int n, int first, squeeze_kk::CommBuffer &k_buf)
{
  auto buf = k_buf.template view<DeviceType>();
  double *const data = comm_data;
  const int w = comm_width;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < w; c++) data[w * (first + k) + c] = buf(w * k + c);
      });
}

template <class DeviceType>
int PairSqueezePowerlawKokkos<DeviceType>::pack_reverse_comm_kokkos(int n, int first,
                                                                    squeeze_kk::CommBuffer &k_buf)
{
  auto buf = k_buf.template view<DeviceType>();
  const double *const data = comm_data;
  const int w = comm_width;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < w; c++) buf(w * k + c) = data[w * (first + k) + c];
      });
  return n * w;
}

// (a swap's send list holds each atom once: no two entries add into the same atom)
template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::unpack_reverse_comm_kokkos(
    int n, DAT::tdual_int_1d k_list, squeeze_kk::CommBuffer &k_buf)
{
  auto list = k_list.template view<DeviceType>();
  auto buf = k_buf.template view<DeviceType>();
  double *const data = comm_data;
  const int w = comm_width;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int k) {
        for (int c = 0; c < w; c++) data[w * list(k) + c] += buf(w * k + c);
      });
}
#endif

template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::exchange_device(double *data, int width, bool forward)
{
  if (!exchange_on_device(data, width, forward))
    squeeze_kk::exchange_device_array<DeviceType>(this, data, nall, width, forward);
}

// the stable mode's fix on this style's device (squeeze/powerlaw/kk/host: on the host)
template <class DeviceType>
FixSqueezeStable *PairSqueezePowerlawKokkos<DeviceType>::add_stable_fix()
{
  const char *style = std::is_same<DeviceType, LMPHostType>::value ? "SQUEEZE_STABLE/kk/host"
                                                                   : "SQUEEZE_STABLE/kk/device";
  return static_cast<FixSqueezeStable *>(modify->add_fix(stable_fix_id() + " all " + style, 0));
}

template <class DeviceType> double PairSqueezePowerlawKokkos<DeviceType>::memory_usage()
{
  double bytes = PairSqueezePowerlaw::memory_usage();
  bytes +=
      static_cast<double>(k_params.extent(0) * k_params.extent(1)) * sizeof(squeeze::PairParams);
  for (const auto &entry : d_cells)
    bytes += static_cast<double>(entry.second.extent(0)) * sizeof(double);
  bytes += static_cast<double>(d_thread_copies.extent(0)) * sizeof(double);
  return bytes;
}

namespace LAMMPS_NS {
template class PairSqueezePowerlawKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class PairSqueezePowerlawKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
