/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw/kk, the Kokkos variant of squeeze/powerlaw.
   SPDX-License-Identifier: GPL-2.0-or-later

   Thin Kokkos glue: parsing, coefficients, restart and single() are the CPU class's; the pair
   loop over an atom's partners is squeeze::partner_forces() (squeeze_pair_loop.h), the CPU style's
   loop body: in blocks of partners on the host, one partner at a time on a GPU.
   What this file adds: device copies of the per-type-pair PairParams (k_params) and of the OCTAVE
   tables they point to, and one functor templated on form x power x vreg-auto cap x
   neighbour-list flavour x newton x virial x scatter method, chosen once per compute().

   Forces on j (half lists) are combined where pair_kokkos.h's NeedDup / AtomicDup say: per-thread
   copies (half/thread lists on OpenMP: ThreadForces below, which one thread writes into f
   itself), atomic (half/thread lists on GPUs) or plain (half lists, one thread), through a
   ScatterView in the last two; full lists (package kokkos neigh full, newton off) never write
   to j. Atoms go to the host threads in dynamic chunks.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(squeeze/powerlaw/kk,PairSqueezePowerlawKokkos<LMPDeviceType>);
PairStyle(squeeze/powerlaw/kk/device,PairSqueezePowerlawKokkos<LMPDeviceType>);
PairStyle(squeeze/powerlaw/kk/host,PairSqueezePowerlawKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_PAIR_SQUEEZE_POWERLAW_KOKKOS_H
#define LMP_PAIR_SQUEEZE_POWERLAW_KOKKOS_H

// Kokkos first: squeeze_core.h turns SQUEEZE_FUNCTION into KOKKOS_INLINE_FUNCTION only when
// KOKKOS_INLINE_FUNCTION is already defined.
#include "kokkos_base.h"
#include "kokkos_type.h"
#include "pair_kokkos.h"

#include "pair_squeeze_powerlaw.h"
#include "squeeze_pair_loop.h"
#include "squeeze_kokkos_exchange.h"
#include "squeeze_partner_passes.h"

#include <Kokkos_ScatterView.hpp>

#include <type_traits>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

// the force (and per-atom virial) as LAMMPS's Kokkos styles scatter it, duplicated or not
template <class DeviceType, class Duplication>
using SqueezeForceScatter =
    Kokkos::Experimental::ScatterView<F_FLOAT *[3], typename DAT::t_f_array::array_layout,
                                      typename KKDevice<DeviceType>::value,
                                      Kokkos::Experimental::ScatterSum, Duplication>;
template <class DeviceType, class Duplication>
using SqueezeVirialScatter =
    Kokkos::Experimental::ScatterView<F_FLOAT *[6], typename DAT::t_virial_array::array_layout,
                                      typename KKDevice<DeviceType>::value,
                                      Kokkos::Experimental::ScatterSum, Duplication>;

/* ----------------------------------------------------------------------
   Forces of a half list on host threads, where NeedDup asks for per-thread copies: the thread
   with token 0 adds into f itself, each other thread into a copy of its own, which
   contribute_thread_forces() adds to f and zeroes in the same pass. Against a duplicated
   ScatterView: one copy fewer to zero, read and add (none on one thread), and no zeroing pass.
   The copies are zero between steps.
------------------------------------------------------------------------- */

struct ThreadForces {
  // the host's token, also in a GPU build's device instantiation, where NeedDup never asks for
  // copies: a device token would allocate its buffer with every pair style
  using Token = Kokkos::Experimental::UniqueToken<Kokkos::DefaultHostExecutionSpace,
                                                  Kokkos::Experimental::UniqueTokenScope::Global>;
  double *f = nullptr;         // f's data: LayoutRight, 3 per atom
  double *copies = nullptr;    // token.size() - 1 copies, stride apart
  std::size_t stride = 0;      // 3 x f's extent
  Token token;

  // this thread's forces, 3 per atom (release(id) when done)
  KOKKOS_INLINE_FUNCTION double *acquire(int &id) const
  {
    id = token.acquire();
    return id == 0 ? f : copies + (id - 1) * stride;
  }
};

// ThreadForces' rows as a ScatterAccess is indexed
struct ThreadForceAccess {
  double *base;
  KOKKOS_INLINE_FUNCTION double &operator()(int i, int d) const { return base[3 * i + d]; }
};

template <class DeviceType>
using SqueezeParamsDual = Kokkos::DualView<squeeze::PairParams **, Kokkos::LayoutRight, DeviceType>;

/* ----------------------------------------------------------------------
   The atoms and the neighbour list in DeviceType's memory, as the per-atom passes of
   squeeze_partner_passes.h read them: the kk style's and its stable fix's kernels. A full list
   holds a pair of owned atoms twice (listed_twice: the entry at the higher index).
------------------------------------------------------------------------- */

template <class DeviceType> struct SqueezeDeviceAtoms {
  typedef ArrayTypes<DeviceType> AT;
  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist, d_numneigh;
  typename AT::t_x_array_randomread xs;
  typename AT::t_v_array_randomread vs;
  typename AT::t_f_array fs;
  typename AT::t_float_1d_randomread radii, rmass;
  typename AT::t_int_1d_randomread types;
  typename SqueezeParamsDual<DeviceType>::t_dev_const par;
  Kokkos::View<const double *, DeviceType> shares;    // vreg auto: inverse mass shares z / m
  int nlocal;
  int full;

  KOKKOS_INLINE_FUNCTION int numneigh(int i) const { return d_numneigh[i]; }
  KOKKOS_INLINE_FUNCTION int neighbor(int i, int jj) const
  {
    return d_neighbors(i, jj) & NEIGHMASK;
  }
  KOKKOS_INLINE_FUNCTION double x(int i, int d) const { return xs(i, d); }
  KOKKOS_INLINE_FUNCTION double v(int i, int d) const { return vs(i, d); }
  KOKKOS_INLINE_FUNCTION double &f(int i, int d) const { return fs(i, d); }
  KOKKOS_INLINE_FUNCTION int atom(int ii) const { return d_ilist[ii]; }    // the list's ii-th
  KOKKOS_INLINE_FUNCTION double radius(int i) const { return radii[i]; }
  KOKKOS_INLINE_FUNCTION double mass(int i) const { return rmass[i]; }
  KOKKOS_INLINE_FUNCTION double share(int i) const { return shares[i]; }
  KOKKOS_INLINE_FUNCTION const squeeze::PairParams &params(int i, int j) const
  {
    return par(types[i], types[j]);
  }
  KOKKOS_INLINE_FUNCTION bool listed_twice(int i, int j) const
  {
    return full && j < nlocal && j < i;
  }
};

/* ----------------------------------------------------------------------
   The pair loop. A plain struct of views (copied into the kernel), so that the pair class itself,
   with its host containers, never has to be copyable or device-visible.
   EVFLAG: 0 no tallies; 1 virial tallies (a reduction), global and/or per atom as asked. POW: how
   x^n is evaluated (squeeze_pair.h), as the CPU style chose it for the n values in use. CAP: some
   type pair has vreg auto, whose cap the loop then tests.
------------------------------------------------------------------------- */

template <class DeviceType, squeeze::FormKind KIND, squeeze::PowKind POW, bool CAP, int NEIGHFLAG,
          int NEWTON_PAIR, int EVFLAG>
struct PairSqueezePowerlawKernel {
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;
  using Dup = Kokkos::Experimental::ScatterDuplicated;
  using NonDup = Kokkos::Experimental::ScatterNonDuplicated;
  using NeedDup_t = typename NeedDup<NEIGHFLAG, DeviceType>::value;
  using Atomic_t = typename AtomicDup<NEIGHFLAG, DeviceType>::value;

  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_float_1d_randomread radius;
  typename AT::t_float_1d_randomread rmass;           // for vreg auto (atom_style sphere has rmass)
  Kokkos::View<const double *, DeviceType> shares;    // vreg auto: inverse mass shares z / m
  double dt = 0.0;
  typename AT::t_int_1d_randomread type;
  ThreadForces thread_f;                             // NeedDup: host threads
  SqueezeForceScatter<DeviceType, NonDup> ndup_f;    // else (atomic where AtomicDup says)
  SqueezeVirialScatter<DeviceType, Dup> dup_vatom;
  SqueezeVirialScatter<DeviceType, NonDup> ndup_vatom;
  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist;
  typename AT::t_int_1d_randomread d_numneigh;
  typename SqueezeParamsDual<DeviceType>::t_dev_const params;
  int nlocal;
  int inum;
  int vflag_global, vflag_atom;

  // one work item: ATOMS atoms of the list from item * ATOMS on (items(): how many)
  KOKKOS_INLINE_FUNCTION
  void operator()(const int item) const
  {
    EV_FLOAT ev;
    pair_loop(item, ev);
  }

  KOKKOS_INLINE_FUNCTION
  void operator()(const int item, EV_FLOAT &ev) const { pair_loop(item, ev); }

  // atom i's partners as squeeze::partner_forces() reads them (squeeze_pair_loop.h)
  template <class ForceAccess> struct Partners {
    const PairSqueezePowerlawKernel &kernel;
    ForceAccess &a_f;    // not copyable
    EV_FLOAT &ev;
    int i;
    const squeeze::PairParams *row;    // params(itype, 0): the view is LayoutRight

    KOKKOS_INLINE_FUNCTION int j(int jj) const { return kernel.d_neighbors(i, jj) & NEIGHMASK; }
    KOKKOS_INLINE_FUNCTION double x(int j, int d) const { return kernel.x(j, d); }
    KOKKOS_INLINE_FUNCTION double v(int j, int d) const { return kernel.v(j, d); }
    KOKKOS_INLINE_FUNCTION double radius(int j) const { return kernel.radius[j]; }
    KOKKOS_INLINE_FUNCTION const squeeze::PairParams &params(int j) const
    {
      return row[kernel.type[j]];
    }
    KOKKOS_INLINE_FUNCTION double inv_stop_rate(const squeeze::PairParams &p, int j) const
    {
      return p.vreg_auto
          ? squeeze::inv_stop_rate_for(p, kernel.shares[i], kernel.shares[j], kernel.dt)
          : 0.0;
    }
    KOKKOS_INLINE_FUNCTION void add(int j, const double *fij, const double *del) const
    {
      if (NEIGHFLAG != FULL && (NEWTON_PAIR || j < kernel.nlocal)) {
        a_f(j, 0) -= fij[0];
        a_f(j, 1) -= fij[1];
        a_f(j, 2) -= fij[2];
      }
      if (EVFLAG) kernel.tally(ev, i, j, fij[0], fij[1], fij[2], del[0], del[1], del[2]);
    }
  };

  // partners in blocks on the host (squeeze_pair_loop.h); a GPU thread takes one at a time
  static constexpr bool HOST =
      std::is_same<typename DeviceType::execution_space, Kokkos::DefaultHostExecutionSpace>::value;
  static constexpr int BLOCK = HOST ? 64 : 1;
  // atoms per work item: on the host several, so that a call into the FMA copy below and its
  // loads of the views are paid per item, not per atom (where an atom has three partners, as in
  // a dilute suspension, they cost as much as the pairs); one per GPU thread
  static constexpr int ATOMS = HOST ? 16 : 1;
  static int items(int inum) { return (inum + ATOMS - 1) / ATOMS; }

  int fma_loop = 0;    // host: run pair_loop_fma() (squeeze_pair_loop.h, SQUEEZE_FMA_CLONE)

  KOKKOS_INLINE_FUNCTION
  void pair_loop(const int item, EV_FLOAT &ev) const
  {
#ifdef SQUEEZE_FMA_CLONE
    if (KIND == squeeze::FormKind::OCTAVE && fma_loop) return pair_loop_fma(item, ev);
#endif
    pair_loop_body(item, ev);
  }

#ifdef SQUEEZE_FMA_CLONE
  SQUEEZE_TARGET_FMA void pair_loop_fma(const int item, EV_FLOAT &ev) const
  {
    pair_loop_body(item, ev);
  }
#endif

  KOKKOS_FORCEINLINE_FUNCTION
  void pair_loop_body(const int item, EV_FLOAT &ev) const
  {
    item_into(item, ev, NeedDup_t());
  }

  // the item's atoms, with the force access taken once for them
  KOKKOS_FORCEINLINE_FUNCTION
  void item_into(const int item, EV_FLOAT &ev, NonDup) const
  {
    auto a_f = ndup_f.template access<Atomic_t>();
    item_forces(item, ev, a_f);
  }

  KOKKOS_FORCEINLINE_FUNCTION
  void item_into(const int item, EV_FLOAT &ev, Dup) const
  {
    int id;
    ThreadForceAccess a_f{thread_f.acquire(id)};
    item_forces(item, ev, a_f);
    thread_f.token.release(id);
  }

  template <class ForceAccess>
  KOKKOS_FORCEINLINE_FUNCTION void item_forces(const int item, EV_FLOAT &ev, ForceAccess &a_f) const
  {
    const int end = (item + 1) * ATOMS < inum ? (item + 1) * ATOMS : inum;
    for (int ii = item * ATOMS; ii < end; ii++) atom_forces(ii, ev, a_f);
  }

  template <class ForceAccess>
  KOKKOS_FORCEINLINE_FUNCTION void atom_forces(const int ii, EV_FLOAT &ev, ForceAccess &a_f) const
  {
    const int i = d_ilist[ii];
    const Partners<ForceAccess> partners{*this, a_f, ev, i, &params(type[i], 0)};
    double fi[3] = {0.0, 0.0, 0.0};
    squeeze::partner_forces<KIND, POW, CAP, BLOCK>(partners, x(i, 0), x(i, 1), x(i, 2), v(i, 0),
                                                   v(i, 1), v(i, 2), radius[i], d_numneigh[i], fi);
    a_f(i, 0) += fi[0];
    a_f(i, 1) += fi[1];
    a_f(i, 2) += fi[2];
  }

  // Virial of one pair, as Pair::ev_tally_xyz of the CPU style: full lists see each pair twice
  // and take half each time.
  KOKKOS_INLINE_FUNCTION
  void tally(EV_FLOAT &ev, const int i, const int j, const F_FLOAT fx, const F_FLOAT fy,
             const F_FLOAT fz, const X_FLOAT delx, const X_FLOAT dely, const X_FLOAT delz) const
  {
    const F_FLOAT vir[6] = {delx * fx, dely * fy, delz * fz, delx * fy, delx * fz, dely * fz};
    if (vflag_global) {
      if (NEIGHFLAG == FULL) {
        for (int k = 0; k < 6; k++) ev.v[k] += 0.5 * vir[k];
      } else if (NEWTON_PAIR) {
        for (int k = 0; k < 6; k++) ev.v[k] += vir[k];
      } else {
        if (i < nlocal)
          for (int k = 0; k < 6; k++) ev.v[k] += 0.5 * vir[k];
        if (j < nlocal)
          for (int k = 0; k < 6; k++) ev.v[k] += 0.5 * vir[k];
      }
    }
    if (vflag_atom) {
      auto v_vatom = ScatterViewHelper<NeedDup_t, decltype(dup_vatom), decltype(ndup_vatom)>::get(
          dup_vatom, ndup_vatom);
      auto a_vatom = v_vatom.template access<Atomic_t>();
      if (NEIGHFLAG == FULL || NEWTON_PAIR || i < nlocal)
        for (int k = 0; k < 6; k++) a_vatom(i, k) += 0.5 * vir[k];
      if (NEIGHFLAG != FULL && (NEWTON_PAIR || j < nlocal))
        for (int k = 0; k < 6; k++) a_vatom(j, k) += 0.5 * vir[k];
    }
  }
};

/* ---------------------------------------------------------------------- */

template <class DeviceType>
class PairSqueezePowerlawKokkos : public PairSqueezePowerlaw, public KokkosBase {
 public:
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;

  PairSqueezePowerlawKokkos(class LAMMPS *);
  ~PairSqueezePowerlawKokkos() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  double memory_usage() override;

 protected:
  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_f_array f;
  typename AT::t_float_1d_randomread radius;
  typename AT::t_float_1d_randomread rmass;
  typename AT::t_int_1d_randomread type;

  DAT::tdual_efloat_1d k_eatom;
  DAT::tdual_virial_array k_vatom;
  typename AT::t_virial_array d_vatom;

  // per type pair, form.cells and form.power re-pointed at d_cells
  SqueezeParamsDual<DeviceType> k_params;
  // device copies of the per-n tables (OCTAVE cells, x^n), keyed by the host table they copy (one per n in use)
  std::vector<std::pair<const double *, Kokkos::View<double *, DeviceType>>> d_cells;
  Kokkos::View<double *, DeviceType> d_maxrad;
  Kokkos::View<double *, DeviceType> d_shares;    // vreg auto: the CPU class's shares

  int neighflag;
  int nlocal, nall;

  // half lists on host threads (NeedDup): the copies of ThreadForces, kept from step to step
  Kokkos::View<double *, DeviceType> d_thread_copies;
  ThreadForces thread_forces;
  void prepare_thread_forces();

  void take_atom_views();
  const double *device_table(const double *host_cells, std::size_t size);
  void check_radii_on_device();
  // the stiffness diagnostic of the CPU class, as a device reduction over the same pair_force()
  template <squeeze::FormKind KIND> double smallest_relaxation_time_kk();
  // paper forms outside the file's c range: the CPU class's count_outside_range() on the device
  template <squeeze::FormKind KIND>
  void count_outside_range_kk(double &count, double &cmin, double &cmax);
  template <squeeze::FormKind KIND, squeeze::PowKind POW, bool CAP> void dispatch(EV_FLOAT &ev);
  template <squeeze::FormKind KIND, squeeze::PowKind POW, bool CAP, int NEIGHFLAG, int NEWTON_PAIR>
  void launch(EV_FLOAT &ev);
  template <class Kernel> void fill_kernel(Kernel &kernel);
  // this step's views for the per-atom passes (take_atom_views() first)
  SqueezeDeviceAtoms<DeviceType> device_atoms();

  friend void pair_virial_fdotr_compute<PairSqueezePowerlawKokkos>(PairSqueezePowerlawKokkos *);

  // stable mode: its fix runs on this style's device and reads the views above
  FixSqueezeStable *add_stable_fix() override;
  template <class> friend class FixSqueezeStableKokkos;

 public:
  // public: CUDA's device lambdas may not sit in protected member functions
  void count_partners_kk();
  // ThreadForces' copies added to f and zeroed, for the nall atoms a kernel may have written
  void contribute_thread_forces();

  // A per-atom array in DeviceType's memory (width values per atom) through CommKokkos's device
  // path (SQUEEZE_KK_DEVICE_COMM), packed and unpacked by kernels: true where done; false where
  // the caller takes the host path (squeeze_kk::exchange_device_array). Taken as LAMMPS takes it
  // for its own Kokkos pair styles: unless package kokkos comm/pair/forward or comm/pair/reverse
  // is host or no (the default without GPUs), decided at init.
  bool exchange_on_device(double *data, int width, bool forward);
  // the same through either path
  void exchange_device(double *data, int width, bool forward);
#if SQUEEZE_KK_DEVICE_COMM
  int pack_forward_comm_kokkos(int, DAT::tdual_int_1d, squeeze_kk::CommBuffer &, int,
                               int *) override;
  void unpack_forward_comm_kokkos(int, int, squeeze_kk::CommBuffer &) override;
  int pack_reverse_comm_kokkos(int, int, squeeze_kk::CommBuffer &) override;
  void unpack_reverse_comm_kokkos(int, DAT::tdual_int_1d, squeeze_kk::CommBuffer &) override;
#endif

 private:
  bool device_comm = false;       // exchange_on_device() takes the device path
  double *comm_data = nullptr;    // the array of the device exchange in progress
  int comm_width = 0;
};

}    // namespace LAMMPS_NS

#endif
#endif
