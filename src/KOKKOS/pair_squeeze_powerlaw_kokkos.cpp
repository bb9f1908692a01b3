/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw/kk.
   SPDX-License-Identifier: GPL-2.0-or-later

   Follows LAMMPS's KOKKOS conventions (pair_gran_hooke_history_kokkos.cpp, pair_lj_cut_kokkos.cpp):
   AtomKokkos views with sync/modified by datamask, the neighbour request adjusted after the CPU
   class made it, forces and per-atom virial scattered as NeedDup / AtomicDup choose, per-atom
   virial in a DualView, fdotr virial for half lists. Only public Kokkos API. The physics is the
   CPU class's squeeze::pair_fpair<KIND>() on the same PairParams, copied to the device once per
   init_one() (restart, run, fix adapt).
------------------------------------------------------------------------- */

#include "pair_squeeze_powerlaw_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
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
    PairSqueezePowerlaw(lmp), neighflag(HALF), nlocal(0), nall(0), n_ipairs(0)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read =
      X_MASK | V_MASK | F_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK | ENERGY_MASK | VIRIAL_MASK;
  datamask_modify = F_MASK | ENERGY_MASK | VIRIAL_MASK;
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

  // stable mode: the internal fix (made by the CPU class) asks ModifyKokkos for no data, so that
  // its post_force() does not mark every host array modified over this style's device forces;
  // stable_step() syncs and marks what it reads and writes
  if (stable) {
    Fix *fix = modify->fix[modify->find_fix(stable_fix_id())];
    fix->kokkosable = 1;
    fix->execution_space = execution_space;
    fix->datamask_read = EMPTY_MASK;
    fix->datamask_modify = EMPTY_MASK;
  }

  // the CPU class made a plain half list request; make it a Kokkos one, half or full
  neighflag = lmp->kokkos->neighflag;
  if (neighflag != FULL && neighflag != HALF && neighflag != HALFTHREAD)
    error->all(FLERR, "pair_style squeeze/powerlaw/kk: package kokkos neigh must be half or full");
  const bool host = std::is_same<DeviceType, LMPHostType>::value &&
      !std::is_same<DeviceType, LMPDeviceType>::value;
  const bool device = std::is_same<DeviceType, LMPDeviceType>::value;
  squeeze_compat::kokkos_list_request(this, neighbor, host, device, neighflag == FULL);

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

// The device copy of one OCTAVE table (one per n in use), made on first use after init_style.
template <class DeviceType>
const double *PairSqueezePowerlawKokkos<DeviceType>::device_table(const double *host_cells)
{
  if (!host_cells) return nullptr;    // A4, A5, B3: coefficients only
  for (const auto &entry : d_cells)
    if (entry.first == host_cells) return entry.second.data();
  const std::size_t size =
      static_cast<std::size_t>(squeeze::octave::CELLS) * squeeze::octave::CELL_STRIDE;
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
  p.form.cells = device_table(p.form.cells);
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

  // one dispatch per compute(): form x power x list flavour x newton x scatter x virial; the
  // specialised powers only for OCTAVE, the paper forms (comparisons) take the general pow
  // (stable mode in dynamics: no force here; stable_step() adds the implicit ones)
  EV_FLOAT ev;
  if (!implicit_now()) {
    // (form exact: refused by init_style())
    squeeze::with_form<false>(form_kind(), pow_kind, [&](auto form, auto pow) {
      dispatch<decltype(form)::value, decltype(pow)::value>(ev);
    });
  }

  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.template sync<LMPHostType>();
  }
  if (vflag_fdotr) pair_virial_fdotr_compute(this);

  if (diagnose_next || (check_every > 0 && update->ntimestep % check_every == 0)) {
    squeeze::with_form<false>(form_kind(), PowKind::GENERAL, [&](auto form, auto) {
      constexpr FormKind KIND = decltype(form)::value;
      tau_min = smallest_relaxation_time_kk<KIND>();
      // paper forms outside their file's c range: sampled at these steps, not paid every step
      if (squeeze::is_paper_form(KIND)) {
        double count = 0.0, cmin = INFINITY, cmax = 0.0;
        count_outside_range_kk<KIND>(count, cmin, cmax);
        tally_outside_range(count, cmin, cmax);
      }
    });
    report_stiffness();
    if (!diagnose_next) report_solver();
    diagnose_next = false;
  }
}

// Reduction functors join partial results; Kokkos 3 calls join() on volatile references,
// Kokkos 4 (LAMMPS 2025) on plain ones.
#if KOKKOS_VERSION < 40000
#define SQUEEZE_KK_JOIN_ARGS(T, a, b) volatile T &a, const volatile T &b
#else
#define SQUEEZE_KK_JOIN_ARGS(T, a, b) T &a, const T &b
#endif

// The diagnostics below (tau_min, paper-form range) scan every listed pair inside gapcut: one
// base holds the views and the geometry of that scan. Functors, not lambdas: nvcc refuses
// extended lambdas in protected member functions.
namespace {
template <class DeviceType> struct SqueezePairScan {
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist, d_numneigh;
  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_float_1d_randomread radius, rmass;
  typename AT::t_int_1d_randomread type;
  typename SqueezeParamsDual<DeviceType>::t_dev_const params;
  Kokkos::View<const double *, DeviceType> shares;    // vreg auto: mass shares m / z
  double dt;

  // pair (i, its jj-th neighbour) within gapcut: j, centre distance r, (v_i - v_j) . (x_i - x_j)
  KOKKOS_INLINE_FUNCTION bool inside(const int i, const int jj, int &j, double &r,
                                     double &dvdx) const
  {
    j = d_neighbors(i, jj) & NEIGHMASK;
    double rsq = 0.0;
    dvdx = 0.0;
    for (int d = 0; d < 3; d++) {
      const double del = x(i, d) - x(j, d);
      rsq += del * del;
      dvdx += (v(i, d) - v(j, d)) * del;
    }
    const double reach = radius[i] + radius[j] + params(type[i], type[j]).gapcut;
    if (rsq > reach * reach) return false;
    r = sqrt(rsq);
    return true;
  }
};

// tau = m_eff / (dF/dV) per pair: the CPU class's smallest_relaxation_time() with the same core
// functions, run where the data lives
template <class DeviceType, FormKind KIND>
struct SqueezeRelaxationTime : SqueezePairScan<DeviceType> {
  typedef double value_type;
  int capping = 1;    // the law as the mode applies it: the stable mode has no vreg auto cap (and
                      // its linear law below the speed of STOP_RATIO for n < 1)
  KOKKOS_INLINE_FUNCTION void init(double &tau) const { tau = INFINITY; }
  KOKKOS_INLINE_FUNCTION void join(SQUEEZE_KK_JOIN_ARGS(double, tau, other)) const
  {
    if (other < tau) tau = other;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int ii, double &tau) const
  {
    const int i = this->d_ilist[ii];
    const auto &m = this->rmass;
    for (int jj = 0; jj < this->d_numneigh[i]; jj++) {
      int j;
      double r, dvdx;
      if (!this->inside(i, jj, j, r, dvdx)) continue;
      const squeeze::PairParams &p = this->params(this->type[i], this->type[j]);
      // (the shares exist only where a pair has vreg auto)
      const auto &s = this->shares;
      const double stop = capping && p.vreg_auto ? squeeze::stop_rate_for(p, s[i], s[j], this->dt)
                                                 : 0.0;
      const double t = squeeze::pair_relaxation_time<KIND>(
          p, r, this->radius[i], this->radius[j], dvdx, m[i], m[j], stop, this->dt, capping);
      if (t < tau) tau = t;
    }
  }
};

// count, smallest and largest c of the pair evaluations outside [c_lo, c_hi], in one reduction
// (paid only by decks with a paper form)
struct SqueezeOutsideTally {
  double count, cmin, cmax;
};

template <class DeviceType, FormKind KIND>
struct SqueezeOutsideRange : SqueezePairScan<DeviceType> {
  typedef SqueezeOutsideTally value_type;
  KOKKOS_INLINE_FUNCTION void init(value_type &t) const
  {
    t.count = 0.0;
    t.cmin = INFINITY;
    t.cmax = 0.0;
  }
  KOKKOS_INLINE_FUNCTION void join(SQUEEZE_KK_JOIN_ARGS(value_type, t, other)) const
  {
    t.count += other.count;
    if (other.cmin < t.cmin) t.cmin = other.cmin;
    if (other.cmax > t.cmax) t.cmax = other.cmax;
  }
  KOKKOS_INLINE_FUNCTION void operator()(const int ii, value_type &t) const
  {
    const int i = this->d_ilist[ii];
    for (int jj = 0; jj < this->d_numneigh[i]; jj++) {
      int j;
      double r, dvdx;
      if (!this->inside(i, jj, j, r, dvdx)) continue;
      const squeeze::PairParams &p = this->params(this->type[i], this->type[j]);
      const double c =
          squeeze::pair_c_outside_range<KIND>(p, r, this->radius[i], this->radius[j], dvdx);
      if (c == 0.0) continue;
      t.count += 1.0;
      if (c < t.cmin) t.cmin = c;
      if (c > t.cmax) t.cmax = c;
    }
  }
};
}    // namespace

// the views of this step into a scan functor
template <class DeviceType>
template <class Scan>
void PairSqueezePowerlawKokkos<DeviceType>::fill_scan(Scan &scan)
{
  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  scan.d_neighbors = k_list->d_neighbors;
  scan.d_ilist = k_list->d_ilist;
  scan.d_numneigh = k_list->d_numneigh;
  scan.x = x;
  scan.v = v;
  scan.radius = radius;
  scan.rmass = rmass;
  scan.type = type;
  scan.params = k_params.template view<DeviceType>();
  scan.shares = d_shares;
  scan.dt = update->dt;
}

// minimum over the list and the ranks
template <class DeviceType>
template <FormKind KIND>
double PairSqueezePowerlawKokkos<DeviceType>::smallest_relaxation_time_kk()
{
  SqueezeRelaxationTime<DeviceType, KIND> kernel;
  fill_scan(kernel);
  kernel.capping = implicit_now() ? 0 : 1;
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
  SqueezeOutsideRange<DeviceType, KIND> kernel;
  fill_scan(kernel);
  SqueezeOutsideTally tally{0.0, INFINITY, 0.0};
  Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, list->inum), kernel, tally);
  count = tally.count;
  cmin = tally.cmin;
  cmax = tally.cmax;
}

template <class DeviceType>
template <FormKind KIND, PowKind POW>
void PairSqueezePowerlawKokkos<DeviceType>::dispatch(EV_FLOAT &ev)
{
  const bool newton = force->newton_pair != 0;
  if (neighflag == FULL) {
    launch<KIND, POW, FULL, 0>(ev);    // no writes to j: newton unused
  } else if (neighflag == HALF) {
    if (newton)
      launch<KIND, POW, HALF, 1>(ev);
    else
      launch<KIND, POW, HALF, 0>(ev);
  } else {
    if (newton)
      launch<KIND, POW, HALFTHREAD, 1>(ev);
    else
      launch<KIND, POW, HALFTHREAD, 0>(ev);
  }
}

template <class DeviceType>
template <FormKind KIND, PowKind POW, int NEIGHFLAG, int NEWTON_PAIR>
void PairSqueezePowerlawKokkos<DeviceType>::launch(EV_FLOAT &ev)
{
  using Plain = PairSqueezePowerlawKernel<DeviceType, KIND, POW, NEIGHFLAG, NEWTON_PAIR, 0>;
  using Tally = PairSqueezePowerlawKernel<DeviceType, KIND, POW, NEIGHFLAG, NEWTON_PAIR, 1>;
  const int inum = list->inum;
  // per-thread copies exactly when LAMMPS's NeedDup asks for them (half/thread lists, CPU threads)
  const bool need_dup = std::is_same<typename NeedDup<NEIGHFLAG, DeviceType>::value,
                                     Kokkos::Experimental::ScatterDuplicated>::value;
  auto scatter_into = [&](auto &kernel) {
    using namespace Kokkos::Experimental;
    if (need_dup) {
      kernel.dup_f = create_scatter_view<ScatterSum, ScatterDuplicated>(f);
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
    Kokkos::Experimental::contribute(f, kernel.dup_f);
    if (vflag_atom) Kokkos::Experimental::contribute(d_vatom, kernel.dup_vatom);
  };
  if (vflag_global || vflag_atom) {
    Tally kernel;
    fill_kernel(kernel);
    scatter_into(kernel);
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, inum), kernel, ev);
    contribute(kernel);
  } else {
    Plain kernel;
    fill_kernel(kernel);
    scatter_into(kernel);
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, inum), kernel);
    contribute(kernel);
  }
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
  kernel.vflag_global = vflag_global;
  kernel.vflag_atom = vflag_atom;
}
/* ----------------------------------------------------------------------
   stable mode on the device: PairSqueezePowerlaw::stable_step() with its arrays in DeviceType's
   memory, the pairs built by a kernel (squeeze::implicit_pair, as the CPU class builds them) and
   the solver's loops as kernels (squeeze::KokkosExec)
------------------------------------------------------------------------- */

namespace {
// a view of n entries, reallocated only when n changes (at reneighbouring)
template <class View> void fit(View &view, std::size_t n, const char *name)
{
  if (view.extent(0) != n)
    view = View(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(name)), n);
}

// the solver's communication: device arrays through the pair style's ghost exchange, MPI sums
template <class DeviceType> struct SqueezeKokkosComm {
  PairSqueezePowerlawKokkos<DeviceType> *pair;
  MPI_Comm world;
  bool newton;
  void forward(double *data, int width) { pair->comm_device_array(data, width, true); }
  void reverse(double *data, int width)
  {
    if (newton) pair->comm_device_array(data, width, false);    // newton off: no ghost terms
  }
  void sum(double *data, int count)
  {
    MPI_Allreduce(MPI_IN_PLACE, data, count, MPI_DOUBLE, MPI_SUM, world);
  }
  void restrict_to(const double *) {}    // every atom travels (the device buffers' copies)
};
}    // namespace

// Where the memory is the host's (Serial, OpenMP), the mirror is the array itself and nothing is
// copied; on a GPU the array goes through a host copy.
template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::comm_device_array(double *data, int width, bool forward)
{
  const std::size_t n = static_cast<std::size_t>(width) * (atom->nlocal + atom->nghost);
  Kokkos::View<double *, DeviceType, Kokkos::MemoryTraits<Kokkos::Unmanaged>> device(data, n);
  auto host = Kokkos::create_mirror_view(device);
  Kokkos::deep_copy(host, device);
  // CommKokkos sends a device pair style's arrays through its pack_*_kokkos() functions, which
  // this style does not have: the host path calls the CPU class's pack functions
  const ExecutionSpace space = execution_space;
  execution_space = Host;
  comm_array(host.data(), width, forward);
  execution_space = space;
  Kokkos::deep_copy(device, host);
}

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::stable_step(int vflag)
{
  if (!implicit_now()) return;
  atomKK->sync(execution_space, X_MASK | V_MASK | F_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK);
  atomKK->sync(Host, MASK_MASK);
  take_atom_views();
  const double dt = update->dt;
  using Range = Kokkos::RangePolicy<DeviceType>;

  // held atoms (host: fix groups and masks) to the device
  find_held_atoms();
  fit(d_held, nlocal, "pair:squeeze:held");
  {
    auto mirror = Kokkos::create_mirror_view(d_held);
    for (int i = 0; i < nlocal; i++) mirror(i) = held[i];
    Kokkos::deep_copy(d_held, mirror);
  }

  // accelerations from everything but lubrication and held flags of the owned atoms, sent to the
  // ghosts; an atom that nothing moves keeps its velocity
  fit(d_accel, 4 * static_cast<std::size_t>(nall), "pair:squeeze:accel");
  fit(d_vstar, 3 * static_cast<std::size_t>(nall), "pair:squeeze:vstar");
  fit(d_usol, 3 * static_cast<std::size_t>(nall), "pair:squeeze:usol");
  fit(d_mdt, 3 * static_cast<std::size_t>(nlocal), "pair:squeeze:mdt");
  Kokkos::deep_copy(d_accel, 0.0);
  Kokkos::deep_copy(d_usol, 0.0);
  {
    auto accel_ = d_accel;
    auto held_ = d_held;
    auto f_ = f;
    auto m_ = rmass;
    Kokkos::parallel_for(
        Range(0, nlocal), KOKKOS_LAMBDA(const int i) {
          const bool still = held_(i) & 8;
          for (int d = 0; d < 3; d++) accel_(4 * i + d) = still ? 0.0 : f_(i, d) / m_(i);
          accel_(4 * i + 3) = (held_(i) & 7) == 7 ? 1.0 : 0.0;
        });
  }
  comm_device_array(d_accel.data(), 4, true);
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
          for (int d = 0; d < 3; d++) {
            const bool h = held_(i) & (1 << d);
            mdt_(3 * i + d) = h ? 0.0 : m_(i) / dt;
            usol_(3 * i + d) = h ? 0.0 : -dt * accel_(4 * i + d);
          }
        });
  }
  k_params.template sync<DeviceType>();
  // (form exact: refused by init_style())
  squeeze::with_form<false>(form_kind(), pow_kind, [&](auto form, auto pow) {
    build_implicit_pairs_kk<decltype(form)::value, decltype(pow)::value>();
  });

  SqueezeKokkosComm<DeviceType> kc{this, world, force->newton_pair != 0};
  squeeze::ImplicitSolver<Exec, SqueezeKokkosComm<DeviceType>> solver(
      d_ipairs.data(), n_ipairs, nlocal, nall, d_mdt.data(), kc, d_iwork);
  squeeze::ImplicitSettings set;
  set.tol = stable_tol;
  set.max_newton = stable_iter;
  set.stiff_only = !stable_all;
  record_solve(solver.solve(d_usol.data(), set));
  implicit_forces_kk(vflag);
}

// The pairs inside gapcut, in list order: a count per list entry, its prefix sum, then the pairs
// (squeeze::implicit_pair). A full list holds a pair of owned atoms twice; the solve takes it
// from its lower index.
template <class DeviceType>
template <FormKind KIND, PowKind P>
void PairSqueezePowerlawKokkos<DeviceType>::build_implicit_pairs_kk()
{
  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  auto neighbors = k_list->d_neighbors;
  auto ilist = k_list->d_ilist;
  auto numneigh = k_list->d_numneigh;
  const int inum = list->inum;
  auto x_ = x;
  auto radius_ = radius;
  auto m_ = rmass;
  auto type_ = type;
  auto params = k_params.template view<DeviceType>();
  auto vstar_ = d_vstar;
  auto accel_ = d_accel;
  const int nlocal_ = nlocal;
  const bool full = neighflag == FULL;
  const bool newton = force->newton_pair != 0;
  const double dt = update->dt;
  using Range = Kokkos::RangePolicy<DeviceType>;

  fit(d_pair_count, inum, "pair:squeeze:pair_count");
  auto count = d_pair_count;
  Kokkos::parallel_for(
      Range(0, inum), KOKKOS_LAMBDA(const int ii) {
        const int i = ilist(ii);
        int n = 0;
        for (int jj = 0; jj < numneigh(i); jj++) {
          const int j = neighbors(i, jj) & NEIGHMASK;
          if (full && j < nlocal_ && j < i) continue;
          double rsq = 0.0;
          for (int d = 0; d < 3; d++) rsq += (x_(i, d) - x_(j, d)) * (x_(i, d) - x_(j, d));
          const double reach = radius_(i) + radius_(j) + params(type_(i), type_(j)).gapcut;
          if (rsq <= reach * reach) n++;
        }
        count(ii) = n;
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
        const int i = ilist(ii);
        int k = count(ii);
        for (int jj = 0; jj < numneigh(i); jj++) {
          const int j = neighbors(i, jj) & NEIGHMASK;
          if (full && j < nlocal_ && j < i) continue;
          double del[3], rsq = 0.0;
          for (int d = 0; d < 3; d++) {
            del[d] = x_(i, d) - x_(j, d);
            rsq += del[d] * del[d];
          }
          const squeeze::PairParams &p = params(type_(i), type_(j));
          const double reach = radius_(i) + radius_(j) + p.gapcut;
          if (rsq > reach * reach) continue;
          // guard and Newton cap scale with the pair's reduced mass; a held atom has infinite mass
          const double mu = squeeze::implicit_reduced_mass(m_(i), m_(j), accel_(4 * i + 3) != 0.0,
                                                           accel_(4 * j + 3) != 0.0);
          squeeze::ImplicitPair &q = pairs(k++);
          squeeze::implicit_pair<KIND, P>(q, p, del, sqrt(rsq), radius_(i), radius_(j),
                                          &vstar_(3 * i), &vstar_(3 * j), mu, dt);
          q.i = i;
          q.j = j;
          q.to_j = (newton || j < nlocal_) ? 1 : 0;
        }
      });
}

// The implicit pair forces into f (held components keep what their fix set) and the virial of
// the integrator's request (global and per atom), as the CPU class's stable_step() adds them
template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::implicit_forces_kk(int vflag)
{
  Pair *top = force->pair;
  const bool vglobal = vflag & (VIRIAL_PAIR | VIRIAL_FDOTR);
  const bool vatom = (vflag & (VIRIAL_ATOM | VIRIAL_CENTROID)) && top->vatom;
  const bool cvatom = (vflag & VIRIAL_CENTROID) && top->cvflag_atom && top->cvatom;
  const bool per_atom = vatom || cvatom;
  fit(d_fimpl, 3 * static_cast<std::size_t>(nall), "pair:squeeze:fimpl");
  Kokkos::deep_copy(d_fimpl, 0.0);
  if (per_atom) {
    fit(d_vimpl, 6 * static_cast<std::size_t>(nall), "pair:squeeze:vimpl");
    Kokkos::deep_copy(d_vimpl, 0.0);
  }
  auto fimpl = d_fimpl;
  auto vimpl = d_vimpl;
  auto pairs = d_ipairs;
  auto x_ = x;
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
        for (int d = 0; d < 3; d++) del[d] = x_(q.i, d) - x_(q.j, d);
        squeeze::implicit_pair_virial(q, del, w6);
        for (int c = 0; c < 6; c++) acc.v[c] += q.weight() * w6[c];
        if (per_atom)
          for (int c = 0; c < 6; c++) {
            Kokkos::atomic_add(&vimpl(6 * q.i + c), 0.5 * w6[c]);
            if (q.to_j) Kokkos::atomic_add(&vimpl(6 * q.j + c), 0.5 * w6[c]);
          }
      },
      vir);
  if (force->newton_pair) comm_device_array(d_fimpl.data(), 3, false);
  auto f_ = f;
  auto held_ = d_held;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, nlocal), KOKKOS_LAMBDA(const int i) {
        for (int d = 0; d < 3; d++)
          if (!(held_(i) & (1 << d)) || (held_(i) & 8)) f_(i, d) += fimpl(3 * i + d);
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
    if (top == this && vatom) k_vatom.template modify<LMPHostType>();
  }
}

// vreg auto in packings: the CPU class's count_partners() on the device (atomic counts, once per
// neighbour-list build, then the shares m / z); a full list counts each pair at its own i only
template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::count_partners_kk()
{
  shares_build = neighbor->ncalls;
  const double skin = neighbor->skin;
  fit(d_shares, nall, "pair:squeeze:partners");
  Kokkos::deep_copy(d_shares, 0.0);
  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  auto neighbors = k_list->d_neighbors;
  auto ilist = k_list->d_ilist;
  auto numneigh = k_list->d_numneigh;
  auto x_ = x;
  auto radius_ = radius;
  auto type_ = type;
  auto params = k_params.template view<DeviceType>();
  auto z = d_shares;
  const int nlocal_ = nlocal;
  const bool to_j = neighflag != FULL;
  const bool newton = force->newton_pair != 0;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, list->inum), KOKKOS_LAMBDA(const int ii) {
        const int i = ilist(ii);
        for (int jj = 0; jj < numneigh(i); jj++) {
          const int j = neighbors(i, jj) & NEIGHMASK;
          const squeeze::PairParams &p = params(type_(i), type_(j));
          if (!p.vreg_auto) continue;
          double rsq = 0.0;
          for (int d = 0; d < 3; d++) rsq += (x_(i, d) - x_(j, d)) * (x_(i, d) - x_(j, d));
          if (!squeeze::pair_is_capped_partner(p, rsq, radius_(i), radius_(j), skin)) continue;
          Kokkos::atomic_add(&z(i), 1.0);
          if (to_j && (newton || j < nlocal_)) Kokkos::atomic_add(&z(j), 1.0);
        }
      });
  if (newton && to_j) comm_device_array(d_shares.data(), 1, false);
  comm_device_array(d_shares.data(), 1, true);
  auto m_ = rmass;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, nall),
      KOKKOS_LAMBDA(const int i) { z(i) = squeeze::mass_share(m_(i), z(i)); });
  // the host copy, for single() and shares_stale()
  auto host = Kokkos::create_mirror_view(d_shares);
  Kokkos::deep_copy(host, d_shares);
  shares.assign(host.data(), host.data() + nall);
}

template <class DeviceType> double PairSqueezePowerlawKokkos<DeviceType>::memory_usage()
{
  double bytes = PairSqueezePowerlaw::memory_usage();
  bytes +=
      static_cast<double>(k_params.extent(0) * k_params.extent(1)) * sizeof(squeeze::PairParams);
  for (const auto &entry : d_cells)
    bytes += static_cast<double>(entry.second.extent(0)) * sizeof(double);
  return bytes;
}

namespace LAMMPS_NS {
template class PairSqueezePowerlawKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class PairSqueezePowerlawKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
