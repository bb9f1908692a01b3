/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw/kk, the Kokkos variant of squeeze/powerlaw.
   SPDX-License-Identifier: GPL-2.0-or-later

   Thin Kokkos glue: parsing, coefficients, restart and single() are the CPU class's; the pair
   force is squeeze::pair_fpair<KIND>() from squeeze_pair.h, the same two stages the CPU loop runs
   (there in blocks of partners, here one pair after the other per thread).
   What this file adds: device copies of the per-type-pair PairParams (k_params) and of the OCTAVE
   tables they point to, and one functor templated on form x neighbour-list flavour x newton x
   virial x scatter method, chosen once per compute().

   Forces on j (half lists) are combined as every LAMMPS Kokkos pair style does it: through a
   ScatterView that pair_kokkos.h's NeedDup / AtomicDup make duplicated per thread (half/thread
   lists on OpenMP), atomic (half/thread lists on GPUs) or plain (half lists, one thread); full
   lists (package kokkos neigh full, newton off) never write to j.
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
#include "kokkos_type.h"
#include "pair_kokkos.h"

#include "pair_squeeze_powerlaw.h"

#include <Kokkos_ScatterView.hpp>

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

template <class DeviceType>
using SqueezeParamsDual = Kokkos::DualView<squeeze::PairParams **, Kokkos::LayoutRight, DeviceType>;

/* ----------------------------------------------------------------------
   The pair loop. A plain struct of views (copied into the kernel), so that the pair class itself,
   with its host containers, never has to be copyable or device-visible.
   EVFLAG: 0 no tallies; 1 virial tallies (a reduction), global and/or per atom as asked. POW: how
   x^n is evaluated (squeeze_pair.h), as the CPU style chose it for the n values in use.
------------------------------------------------------------------------- */

template <class DeviceType, squeeze::FormKind KIND, squeeze::PowKind POW, int NEIGHFLAG,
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
  Kokkos::View<const double *, DeviceType> shares;    // vreg auto: mass shares m / z
  double dt = 0.0;
  typename AT::t_int_1d_randomread type;
  SqueezeForceScatter<DeviceType, Dup> dup_f;
  SqueezeForceScatter<DeviceType, NonDup> ndup_f;
  SqueezeVirialScatter<DeviceType, Dup> dup_vatom;
  SqueezeVirialScatter<DeviceType, NonDup> ndup_vatom;
  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist;
  typename AT::t_int_1d_randomread d_numneigh;
  typename SqueezeParamsDual<DeviceType>::t_dev_const params;
  int nlocal;
  int vflag_global, vflag_atom;

  KOKKOS_INLINE_FUNCTION
  void operator()(const int ii) const
  {
    EV_FLOAT ev;
    pair_loop(ii, ev);
  }

  KOKKOS_INLINE_FUNCTION
  void operator()(const int ii, EV_FLOAT &ev) const { pair_loop(ii, ev); }

  KOKKOS_INLINE_FUNCTION
  void pair_loop(const int ii, EV_FLOAT &ev) const
  {
    auto v_f = ScatterViewHelper<NeedDup_t, decltype(dup_f), decltype(ndup_f)>::get(dup_f, ndup_f);
    auto a_f = v_f.template access<Atomic_t>();

    const int i = d_ilist[ii];
    const X_FLOAT xtmp = x(i, 0), ytmp = x(i, 1), ztmp = x(i, 2);
    const V_FLOAT vxtmp = v(i, 0), vytmp = v(i, 1), vztmp = v(i, 2);
    const double radi = radius[i];
    const int itype = type[i];
    const int jnum = d_numneigh[i];
    F_FLOAT fxtmp = 0.0, fytmp = 0.0, fztmp = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = d_neighbors(i, jj) & NEIGHMASK;
      const X_FLOAT delx = xtmp - x(j, 0);
      const X_FLOAT dely = ytmp - x(j, 1);
      const X_FLOAT delz = ztmp - x(j, 2);
      const X_FLOAT rsq = delx * delx + dely * dely + delz * delz;
      const squeeze::PairParams &p = params(itype, type[j]);
      const double radj = radius[j];
      const double reach = radi + radj + p.gapcut;
      if (rsq > reach * reach) continue;

      const double dvdx =
          (vxtmp - v(j, 0)) * delx + (vytmp - v(j, 1)) * dely + (vztmp - v(j, 2)) * delz;
      const double stop = p.vreg_auto ? squeeze::stop_rate_for(p, shares[i], shares[j], dt) : 0.0;
      const double fpair = squeeze::pair_fpair<KIND, POW>(p, sqrt(rsq), radi, radj, dvdx, stop);
      const F_FLOAT fx = delx * fpair, fy = dely * fpair, fz = delz * fpair;
      fxtmp += fx;
      fytmp += fy;
      fztmp += fz;
      if (NEIGHFLAG != FULL && (NEWTON_PAIR || j < nlocal)) {
        a_f(j, 0) -= fx;
        a_f(j, 1) -= fy;
        a_f(j, 2) -= fz;
      }
      if (EVFLAG) tally(ev, i, j, fx, fy, fz, delx, dely, delz);
    }
    a_f(i, 0) += fxtmp;
    a_f(i, 1) += fytmp;
    a_f(i, 2) += fztmp;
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

template <class DeviceType> class PairSqueezePowerlawKokkos : public PairSqueezePowerlaw {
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

  void take_atom_views();
  const double *device_table(const double *host_cells, std::size_t size);
  void check_radii_on_device();
  // the stiffness diagnostic of the CPU class, as a device reduction over the same pair_force()
  template <squeeze::FormKind KIND> double smallest_relaxation_time_kk();
  // paper forms outside the file's c range: the CPU class's count_outside_range() on the device
  template <squeeze::FormKind KIND>
  void count_outside_range_kk(double &count, double &cmin, double &cmax);
  template <squeeze::FormKind KIND, squeeze::PowKind POW> void dispatch(EV_FLOAT &ev);
  template <squeeze::FormKind KIND, squeeze::PowKind POW, int NEIGHFLAG, int NEWTON_PAIR>
  void launch(EV_FLOAT &ev);
  template <class Kernel> void fill_kernel(Kernel &kernel);
  template <class Scan> void fill_scan(Scan &scan);    // the diagnostics' pair scans

  friend void pair_virial_fdotr_compute<PairSqueezePowerlawKokkos>(PairSqueezePowerlawKokkos *);

  // stable mode: its fix runs on this style's device and reads the views above
  FixSqueezeStable *add_stable_fix() override;
  template <class> friend class FixSqueezeStableKokkos;

 public:
  // public: CUDA's device lambdas may not sit in protected member functions
  void count_partners_kk();
};

}    // namespace LAMMPS_NS

#endif
#endif
