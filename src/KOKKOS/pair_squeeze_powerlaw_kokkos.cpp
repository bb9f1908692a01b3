/* ----------------------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw/kk.
   SPDX-License-Identifier: GPL-2.0-or-later

   Follows LAMMPS's KOKKOS conventions (pair_gran_hooke_history_kokkos.cpp, pair_lj_cut_kokkos.cpp):
   AtomKokkos views with sync/modified by datamask, the neighbour request adjusted after the CPU
   class made it, per-atom virial in a DualView, fdotr virial for half lists. The physics is the
   CPU class's squeeze::pair_fpair<KIND>() on the same PairParams, copied to the device once per
   init_one() (restart, run, fix adapt).
------------------------------------------------------------------------- */

#include "pair_squeeze_powerlaw_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "kokkos.h"
#include "memory_kokkos.h"
#include "neigh_list_kokkos.h"
#include "neighbor.h"
#include "squeeze_compat.h"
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
    PairSqueezePowerlaw(lmp), dup_rows(0), neighflag(HALF), nlocal(0), nall(0),
    scatter_request(SqueezeThreads<DeviceType>::available ? SQUEEZE_SCATTER_PRIVATE : SQUEEZE_SCATTER_ATOMIC),
    scatter_given(false)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | V_MASK | F_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK | ENERGY_MASK | VIRIAL_MASK;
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

/* ----------------------------------------------------------------------
   pair_style squeeze/powerlaw/kk [coeffs FILE] [form NAME] [scatter atomic|duplicated]
   scatter is Kokkos-only (how threads combine forces on shared atoms); the rest is the CPU style's
------------------------------------------------------------------------- */

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::settings(int narg, char **arg)
{
  std::vector<char *> rest;
  for (int iarg = 0; iarg < narg; iarg++) {
    if (strcmp(arg[iarg], "scatter") == 0) {
      if (iarg + 1 >= narg)
        error->all(FLERR, "pair_style squeeze/powerlaw/kk: scatter needs private, duplicated or atomic");
      const std::string how = arg[iarg + 1];
      if (how == "atomic") scatter_request = SQUEEZE_SCATTER_ATOMIC;
      else if (how == "duplicated") scatter_request = SQUEEZE_SCATTER_DUPLICATED;
      else if (how == "private") scatter_request = SQUEEZE_SCATTER_PRIVATE;
      else
        error->all(FLERR, "pair_style squeeze/powerlaw/kk: scatter {}: expected private, duplicated or atomic", how);
      scatter_given = true;
      iarg++;
    } else {
      rest.push_back(arg[iarg]);
    }
  }
  d_cells.clear();
  PairSqueezePowerlaw::settings(static_cast<int>(rest.size()), rest.data());
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::init_style()
{
  if (form_kind() == FormKind::EXACT)
    error->all(FLERR,
               "pair_style squeeze/powerlaw/kk: form exact (the host-only reference evaluator) is not "
               "available with Kokkos; use the CPU style (no -sf kk, or pair_style squeeze/powerlaw) "
               "for form exact, or a coefficient-file form (default: OCTAVE, relative error < 1e-12)");

  if (stable)
    error->all(FLERR,
               "pair_style squeeze/powerlaw/kk: stable yes is not available with Kokkos yet; use the CPU "
               "style (pair_style squeeze/powerlaw, no -sf kk) for the stable mode");

  if (!atom->rmass_flag)
    error->all(FLERR, "pair_style squeeze/powerlaw/kk needs per-atom masses (atom_style sphere)");

  PairSqueezePowerlaw::init_style();

  // the CPU class made a plain half list request; make it a Kokkos one, half or full
  neighflag = lmp->kokkos->neighflag;
  if (neighflag != FULL && neighflag != HALF && neighflag != HALFTHREAD)
    error->all(FLERR, "pair_style squeeze/powerlaw/kk: package kokkos neigh must be half or full");
  const bool host = std::is_same<DeviceType, LMPHostType>::value && !std::is_same<DeviceType, LMPDeviceType>::value;
  const bool device = std::is_same<DeviceType, LMPDeviceType>::value;
  squeeze_compat::kokkos_list_request(this, neighbor, host, device, neighflag == FULL);

  if (scatter_given && comm->me == 0 &&
      ((scatter_request == SQUEEZE_SCATTER_DUPLICATED && !SqueezeCanDuplicate<DeviceType>::value) ||
       (scatter_request == SQUEEZE_SCATTER_PRIVATE && !SqueezeThreads<DeviceType>::available)))
    error->warning(FLERR, "pair_style squeeze/powerlaw/kk: scatter {} needs the OpenMP back end; using atomic updates",
                   scatter_request == SQUEEZE_SCATTER_PRIVATE ? "private" : "duplicated");

  // per-type-pair parameters (filled by init_one) and the largest radius per type, on the device
  const int nt = atom->ntypes;
  k_params = SqueezeParamsDual<DeviceType>("pair:squeeze:params", nt + 1, nt + 1);
  d_cells.clear();
  d_maxrad = Kokkos::View<double *, DeviceType>("pair:squeeze:maxrad", nt + 1);
  Kokkos::View<const double *, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h_maxrad(maxrad, nt + 1);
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
  const std::size_t size = static_cast<std::size_t>(squeeze::octave::CELLS) * squeeze::octave::CELL_STRIDE;
  Kokkos::View<double *, DeviceType> table("pair:squeeze:cells", size);
  Kokkos::View<const double *, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> host(host_cells, size);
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

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::compute(int eflag_in, int vflag_in)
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
  if (eflag_either || vflag_either) atomKK->modified(execution_space, datamask_modify);
  else atomKK->modified(execution_space, F_MASK);
  k_params.template sync<DeviceType>();

  x = atomKK->k_x.view<DeviceType>();
  v = atomKK->k_v.view<DeviceType>();
  f = atomKK->k_f.view<DeviceType>();
  radius = atomKK->k_radius.view<DeviceType>();
  rmass = atomKK->k_rmass.view<DeviceType>();
  type = atomKK->k_type.view<DeviceType>();
  nlocal = atom->nlocal;
  nall = atom->nlocal + atom->nghost;

  if (neighbor->ago == 0) check_radii_on_device();

  // one dispatch per compute(): form x power x list flavour x newton x scatter x virial; the
  // specialised powers only for OCTAVE, the paper forms (comparisons) take the general pow
  EV_FLOAT ev;
  switch (form_kind()) {
    case FormKind::OCTAVE:
      switch (pow_kind) {
        case PowKind::HALF: dispatch<FormKind::OCTAVE, PowKind::HALF>(ev); break;
        case PowKind::ONE: dispatch<FormKind::OCTAVE, PowKind::ONE>(ev); break;
        case PowKind::THREE_HALVES: dispatch<FormKind::OCTAVE, PowKind::THREE_HALVES>(ev); break;
        case PowKind::GENERAL: dispatch<FormKind::OCTAVE, PowKind::GENERAL>(ev); break;
      }
      break;
    case FormKind::A5: dispatch<FormKind::A5, PowKind::GENERAL>(ev); break;
    case FormKind::A4: dispatch<FormKind::A4, PowKind::GENERAL>(ev); break;
    case FormKind::B3: dispatch<FormKind::B3, PowKind::GENERAL>(ev); break;
    case FormKind::EXACT: error->all(FLERR, "pair_style squeeze/powerlaw/kk: form exact is host-only"); break;
  }

  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.template sync<LMPHostType>();
  }
  if (vflag_fdotr) pair_virial_fdotr_compute(this);

  if (diagnose_next || (check_every > 0 && update->ntimestep % check_every == 0)) {
    switch (form_kind()) {
      case FormKind::OCTAVE: tau_min = smallest_relaxation_time_kk<FormKind::OCTAVE>(); break;
      case FormKind::A5: tau_min = smallest_relaxation_time_kk<FormKind::A5>(); break;
      case FormKind::A4: tau_min = smallest_relaxation_time_kk<FormKind::A4>(); break;
      case FormKind::B3: tau_min = smallest_relaxation_time_kk<FormKind::B3>(); break;
      case FormKind::EXACT: break;
    }
    report_stiffness();
    diagnose_next = false;
  }
}

// tau = m_eff / (dF/dV) per pair inside gapcut, minimum over the list and the ranks: the CPU
// class's smallest_relaxation_time() with the same core functions, run where the data lives
template <class DeviceType>
template <FormKind KIND>
double PairSqueezePowerlawKokkos<DeviceType>::smallest_relaxation_time_kk()
{
  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  const auto d_neighbors = k_list->d_neighbors;
  const auto d_ilist = k_list->d_ilist;
  const auto d_numneigh = k_list->d_numneigh;
  const auto xx = x;
  const auto vv = v;
  const auto rad = radius;
  const auto mass = rmass;
  const auto tt = type;
  const auto par = k_params.template view<DeviceType>();
  const double dt = update->dt;
  double tau = INFINITY;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, list->inum),
      KOKKOS_LAMBDA(const int ii, double &lmin) {
        const int i = d_ilist[ii];
        for (int jj = 0; jj < d_numneigh[i]; jj++) {
          const int j = d_neighbors(i, jj) & NEIGHMASK;
          double rsq = 0.0, dvdx = 0.0;
          for (int d = 0; d < 3; d++) {
            const double del = xx(i, d) - xx(j, d);
            rsq += del * del;
            dvdx += (vv(i, d) - vv(j, d)) * del;
          }
          const squeeze::PairParams &p = par(tt[i], tt[j]);
          const double reach = rad[i] + rad[j] + p.gapcut;
          if (rsq > reach * reach) continue;
          squeeze::PairGeometry geo;
          const double stop = squeeze::stop_rate_for(p, mass[i], mass[j], dt);
          double F = squeeze::pair_force<KIND>(p, sqrt(rsq), rad[i], rad[j], dvdx, geo, stop);
          const double speed = geo.vn > 0.0 ? geo.vn : -geo.vn;
          if (speed == 0.0) continue;
          if (F < 0.0) F = -F;
          // a pair capped by vreg auto follows the linear law F = stop |V|: its slope is stop
          const double damping =
              geo.capped ? stop : squeeze::damping_coefficient(F, speed, p.n, p.vreg, 0.0);
          const double t = squeeze::relaxation_time(mass[i] * mass[j] / (mass[i] + mass[j]), damping);
          if (t < lmin) lmin = t;
        }
      },
      Kokkos::Min<double>(tau));
  if (!(tau < 1e300)) tau = INFINITY;    // no pair inside gapcut: the reducer's identity
  double all = tau;
  MPI_Allreduce(&tau, &all, 1, MPI_DOUBLE, MPI_MIN, world);
  return all;
}

template <class DeviceType>
template <FormKind KIND, PowKind POW>
void PairSqueezePowerlawKokkos<DeviceType>::dispatch(EV_FLOAT &ev)
{
  const bool newton = force->newton_pair != 0;
  if (neighflag == FULL) {
    launch<KIND, POW, FULL, 0, SQUEEZE_SCATTER_ATOMIC>(ev);    // no writes to j: newton, scatter unused
  } else if (neighflag == HALF) {
    if (newton) launch<KIND, POW, HALF, 1, SQUEEZE_SCATTER_ATOMIC>(ev);
    else launch<KIND, POW, HALF, 0, SQUEEZE_SCATTER_ATOMIC>(ev);
  } else if (scatter_request == SQUEEZE_SCATTER_PRIVATE && SqueezeThreads<DeviceType>::available) {
    if (newton) launch<KIND, POW, HALFTHREAD, 1, SQUEEZE_SCATTER_PRIVATE>(ev);
    else launch<KIND, POW, HALFTHREAD, 0, SQUEEZE_SCATTER_PRIVATE>(ev);
  } else if (scatter_request == SQUEEZE_SCATTER_DUPLICATED && SqueezeCanDuplicate<DeviceType>::value) {
    if (newton) launch<KIND, POW, HALFTHREAD, 1, SQUEEZE_SCATTER_DUPLICATED>(ev);
    else launch<KIND, POW, HALFTHREAD, 0, SQUEEZE_SCATTER_DUPLICATED>(ev);
  } else {
    if (newton) launch<KIND, POW, HALFTHREAD, 1, SQUEEZE_SCATTER_ATOMIC>(ev);
    else launch<KIND, POW, HALFTHREAD, 0, SQUEEZE_SCATTER_ATOMIC>(ev);
  }
}

template <class DeviceType>
template <FormKind KIND, PowKind POW, int NEIGHFLAG, int NEWTON_PAIR, int SCATTER>
void PairSqueezePowerlawKokkos<DeviceType>::launch(EV_FLOAT &ev)
{
  using Plain = PairSqueezePowerlawKernel<DeviceType, KIND, POW, NEIGHFLAG, NEWTON_PAIR, 0, SCATTER>;
  using Tally = PairSqueezePowerlawKernel<DeviceType, KIND, POW, NEIGHFLAG, NEWTON_PAIR, 1, SCATTER>;
  const int inum = list->inum;
  if (vflag_global || vflag_atom) {
    Tally kernel;
    fill_kernel(kernel);
    scatter_begin(kernel.dup_f);
    if (SCATTER == SQUEEZE_SCATTER_PRIVATE) private_begin(kernel);
    Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType>(0, inum), kernel, ev);
    scatter_end(kernel.dup_f);
    if (SCATTER == SQUEEZE_SCATTER_PRIVATE) private_end();
  } else {
    Plain kernel;
    fill_kernel(kernel);
    scatter_begin(kernel.dup_f);
    if (SCATTER == SQUEEZE_SCATTER_PRIVATE) private_begin(kernel);
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, inum), kernel);
    scatter_end(kernel.dup_f);
    if (SCATTER == SQUEEZE_SCATTER_PRIVATE) private_end();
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
  kernel.d_vatom = d_vatom;
  kernel.d_neighbors = k_list->d_neighbors;
  kernel.d_ilist = k_list->d_ilist;
  kernel.d_numneigh = k_list->d_numneigh;
  kernel.params = k_params.template view<DeviceType>();
  kernel.nlocal = nlocal;
  kernel.vflag_global = vflag_global;
  kernel.vflag_atom = vflag_atom;
}
// Plain or atomic updates straight into f.
template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::scatter_begin(ForceScatterDirect &sf)
{
  sf = ForceScatterDirect(f);
}

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::scatter_end(ForceScatterDirect &) {}

// Thread-private copies hold rows [0, dup_rows) >= nall: made again only when the atom count
// outgrows them (with some headroom), zeroed every step, added into f after the loop.
template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::scatter_begin(ForceScatterDuplicated &sf)
{
  const int capacity = static_cast<int>(f.extent(0));
  if (dup_rows < nall || dup_rows > capacity) {
    dup_rows = nall + nall / 16 + 64;
    if (dup_rows > capacity) dup_rows = capacity;
    dup_f = ForceScatterDuplicated(Kokkos::subview(f, std::make_pair(0, dup_rows), Kokkos::ALL()));
  } else {
    dup_f.reset();
  }
  sf = dup_f;
}

template <class DeviceType>
void PairSqueezePowerlawKokkos<DeviceType>::scatter_end(ForceScatterDuplicated &sf)
{
  auto f_rows = Kokkos::subview(f, std::make_pair(0, dup_rows), Kokkos::ALL());
  Kokkos::Experimental::contribute(f_rows, sf);
}

// Copies for threads 1.. (thread 0 writes f): made again when the thread count changes or the
// atom count outgrows them (zero on allocation), kept zero between steps by private_end().
template <class DeviceType>
template <class Kernel>
void PairSqueezePowerlawKokkos<DeviceType>::private_begin(Kernel &kernel)
{
  const int copies = SqueezeThreads<DeviceType>::count() - 1;
  if (static_cast<int>(d_fcopies.extent(0)) != copies || static_cast<int>(d_fcopies.extent(1)) < nall)
    d_fcopies = Kokkos::View<F_FLOAT **[3], Kokkos::LayoutRight, DeviceType>("pair:squeeze:fcopies", copies,
                                                                             nall + nall / 16 + 64);
  if (f.stride(0) != 3) error->one(FLERR, "pair_style squeeze/powerlaw/kk: scatter private needs a row-major f");
  kernel.f_own = f.data();
  kernel.f_copies = d_fcopies.data();
  kernel.copy_stride = d_fcopies.stride(0);
}

namespace {
template <class DeviceType> struct SqueezeFoldCopies {
  typedef DeviceType device_type;
  typename ArrayTypes<DeviceType>::t_f_array f;
  Kokkos::View<F_FLOAT **[3], Kokkos::LayoutRight, DeviceType> copies;
  KOKKOS_INLINE_FUNCTION void operator()(const int i) const
  {
    for (int c = 0; c < static_cast<int>(copies.extent(0)); c++)
      for (int k = 0; k < 3; k++) {
        f(i, k) += copies(c, i, k);
        copies(c, i, k) = 0.0;
      }
  }
};
}    // namespace

template <class DeviceType> void PairSqueezePowerlawKokkos<DeviceType>::private_end()
{
  if (d_fcopies.extent(0) == 0) return;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nall), SqueezeFoldCopies<DeviceType>{f, d_fcopies});
}

template <class DeviceType> double PairSqueezePowerlawKokkos<DeviceType>::memory_usage()
{
  double bytes = PairSqueezePowerlaw::memory_usage();
  bytes += static_cast<double>(k_params.extent(0) * k_params.extent(1)) * sizeof(squeeze::PairParams);
  for (const auto &entry : d_cells) bytes += static_cast<double>(entry.second.extent(0)) * sizeof(double);
  if (dup_rows) bytes += 3.0 * dup_rows * sizeof(F_FLOAT) * DeviceType::concurrency();
  bytes += static_cast<double>(d_fcopies.size()) * sizeof(F_FLOAT);
  return bytes;
}

namespace LAMMPS_NS {
template class PairSqueezePowerlawKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class PairSqueezePowerlawKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
