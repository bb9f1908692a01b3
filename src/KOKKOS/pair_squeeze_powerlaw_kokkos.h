/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: pair style squeeze/powerlaw/kk, the Kokkos variant of squeeze/powerlaw.
   SPDX-License-Identifier: GPL-2.0-or-later

   Thin Kokkos glue: parsing, coefficients, restart and single() are the CPU class's; the pair
   force is squeeze::pair_fpair<KIND>() from squeeze_pair.h, the same call the CPU style makes.
   What this file adds: device copies of the per-type-pair PairParams (k_params) and of the OCTAVE
   tables they point to, and one functor templated on form x neighbour-list flavour x newton x
   virial x scatter method, chosen once per compute().

   Scatter of the force on j (half lists):
     HALF        one thread: plain writes
     HALFTHREAD  several threads, pair_style keyword scatter:
                   private (default on OpenMP): thread 0 adds into f itself, every other thread
                     into its own copy, folded into f (and zeroed) after the loop over nall rows;
                   duplicated: Kokkos::ScatterView with one copy per thread (all copies zeroed
                     and summed into f every step);
                   atomic: atomic adds into f (always so on GPUs)
     FULL        each pair twice, no writes to j (package kokkos neigh full)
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

// how concurrent force updates on j are resolved for HALFTHREAD lists
enum : int { SQUEEZE_SCATTER_ATOMIC = 0, SQUEEZE_SCATTER_DUPLICATED = 1, SQUEEZE_SCATTER_PRIVATE = 2 };

// thread-private force copies only make sense for CPU thread back ends
template <class ExecSpace> struct SqueezeCanDuplicate {
  static constexpr bool value = false;
};
#ifdef KOKKOS_ENABLE_OPENMP
template <> struct SqueezeCanDuplicate<Kokkos::OpenMP> {
  static constexpr bool value = true;
};
#endif
#ifdef KOKKOS_ENABLE_THREADS
template <> struct SqueezeCanDuplicate<Kokkos::Threads> {
  static constexpr bool value = true;
};
#endif

// thread rank and count inside a parallel region, for SQUEEZE_SCATTER_PRIVATE (OpenMP only)
template <class ExecSpace> struct SqueezeThreads {
  static constexpr bool available = false;
  static int count() { return 1; }
  KOKKOS_INLINE_FUNCTION static int rank() { return 0; }
};
#ifdef KOKKOS_ENABLE_OPENMP
template <> struct SqueezeThreads<Kokkos::OpenMP> {
  static constexpr bool available = true;
  static int count() { return Kokkos::OpenMP::impl_thread_pool_size(); }
  KOKKOS_INLINE_FUNCTION static int rank() { return Kokkos::OpenMP::impl_thread_pool_rank(); }
};
#endif

// ScatterView duplication and contribution for a neighbour-list flavour and scatter method
template <int NEIGHFLAG, int SCATTER, class ExecSpace> struct SqueezeScatter {
  using duplication = Kokkos::Experimental::ScatterNonDuplicated;
  using contribution = Kokkos::Experimental::ScatterNonAtomic;
};
template <class ExecSpace> struct SqueezeScatter<HALFTHREAD, SQUEEZE_SCATTER_ATOMIC, ExecSpace> {
  using duplication = Kokkos::Experimental::ScatterNonDuplicated;
  using contribution = Kokkos::Experimental::ScatterAtomic;
};
template <class ExecSpace> struct SqueezeScatter<HALFTHREAD, SQUEEZE_SCATTER_DUPLICATED, ExecSpace> {
  static constexpr bool dup = SqueezeCanDuplicate<ExecSpace>::value;
  using duplication = typename std::conditional<dup, Kokkos::Experimental::ScatterDuplicated,
                                                Kokkos::Experimental::ScatterNonDuplicated>::type;
  using contribution = typename std::conditional<dup, Kokkos::Experimental::ScatterNonAtomic,
                                                 Kokkos::Experimental::ScatterAtomic>::type;
};

template <class DeviceType, class Duplication>
using SqueezeForceScatter =
    Kokkos::Experimental::ScatterView<F_FLOAT *[3], typename DAT::t_f_array::array_layout,
                                      typename KKDevice<DeviceType>::value, Kokkos::Experimental::ScatterSum,
                                      Duplication>;

template <class DeviceType>
using SqueezeParamsDual = Kokkos::DualView<squeeze::PairParams **, Kokkos::LayoutRight, DeviceType>;

/* ----------------------------------------------------------------------
   The pair loop. A plain struct of views (copied into the kernel), so that the pair class itself,
   with its host containers, never has to be copyable or device-visible.
   EVFLAG: 0 no tallies; 1 virial tallies (a reduction), global and/or per atom as asked. POW: how
   x^n is evaluated (squeeze_pair.h), as the CPU style chose it for the n values in use.
------------------------------------------------------------------------- */

template <class DeviceType, squeeze::FormKind KIND, squeeze::PowKind POW, int NEIGHFLAG, int NEWTON_PAIR, int EVFLAG,
          int SCATTER>
struct PairSqueezePowerlawKernel {
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;
  using scatter = SqueezeScatter<NEIGHFLAG, SCATTER, DeviceType>;
  using force_scatter = SqueezeForceScatter<DeviceType, typename scatter::duplication>;

  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_float_1d_randomread radius;
  typename AT::t_float_1d_randomread rmass;    // for vreg auto (atom_style sphere has rmass)
  double dt = 0.0;
  typename AT::t_int_1d_randomread type;
  force_scatter dup_f;
  typename AT::t_virial_array d_vatom;
  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist;
  typename AT::t_int_1d_randomread d_numneigh;
  typename SqueezeParamsDual<DeviceType>::t_dev_const params;
  // SQUEEZE_SCATTER_PRIVATE: thread 0 writes f (f_own), thread t > 0 the copy at f_copies +
  // (t - 1) * copy_stride; both row-major (rows, 3)
  F_FLOAT *f_own = nullptr;
  F_FLOAT *f_copies = nullptr;
  std::size_t copy_stride = 0;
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
    auto a_f = dup_f.template access<typename scatter::contribution>();
    F_FLOAT *f_mine = f_own;
    if (SCATTER == SQUEEZE_SCATTER_PRIVATE) {
      const int t = SqueezeThreads<DeviceType>::rank();
      if (t > 0) f_mine = f_copies + (t - 1) * copy_stride;
    }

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

      const double dvdx = (vxtmp - v(j, 0)) * delx + (vytmp - v(j, 1)) * dely + (vztmp - v(j, 2)) * delz;
      const double stop = p.vreg_auto ? squeeze::stop_rate_for(p, rmass[i], rmass[j], dt) : 0.0;
      const double fpair = squeeze::pair_fpair<KIND, POW>(p, sqrt(rsq), radi, radj, dvdx, stop);
      const F_FLOAT fx = delx * fpair, fy = dely * fpair, fz = delz * fpair;
      fxtmp += fx;
      fytmp += fy;
      fztmp += fz;
      if (NEIGHFLAG != FULL && (NEWTON_PAIR || j < nlocal)) {
        if (SCATTER == SQUEEZE_SCATTER_PRIVATE) {
          f_mine[3 * j] -= fx;
          f_mine[3 * j + 1] -= fy;
          f_mine[3 * j + 2] -= fz;
        } else {
          a_f(j, 0) -= fx;
          a_f(j, 1) -= fy;
          a_f(j, 2) -= fz;
        }
      }
      if (EVFLAG) tally(ev, i, j, fx, fy, fz, delx, dely, delz);
    }
    if (SCATTER == SQUEEZE_SCATTER_PRIVATE) {
      f_mine[3 * i] += fxtmp;
      f_mine[3 * i + 1] += fytmp;
      f_mine[3 * i + 2] += fztmp;
    } else {
      a_f(i, 0) += fxtmp;
      a_f(i, 1) += fytmp;
      a_f(i, 2) += fztmp;
    }
  }

  // Virial of one pair, as Pair::ev_tally_xyz of the CPU style: full lists see each pair twice
  // and take half each time.
  KOKKOS_INLINE_FUNCTION
  void tally(EV_FLOAT &ev, const int i, const int j, const F_FLOAT fx, const F_FLOAT fy, const F_FLOAT fz,
             const X_FLOAT delx, const X_FLOAT dely, const X_FLOAT delz) const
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
      Kokkos::View<F_FLOAT *[6], typename DAT::t_virial_array::array_layout, typename KKDevice<DeviceType>::value,
                   Kokkos::MemoryTraits<AtomicF<NEIGHFLAG>::value>>
          a_vatom = d_vatom;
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

  int scatter_method() const { return scatter_request; }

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

  SqueezeParamsDual<DeviceType> k_params;    // per type pair, form.cells re-pointed at d_cells
  // device copies of the OCTAVE tables, keyed by the host table they copy (one per n in use)
  std::vector<std::pair<const double *, Kokkos::View<double *, DeviceType>>> d_cells;
  Kokkos::View<double *, DeviceType> d_maxrad;

  // force updates: straight into f (plain or atomic), or via thread-private copies (HALFTHREAD +
  // duplicated), which are kept between steps
  using ForceScatterDirect = SqueezeForceScatter<DeviceType, Kokkos::Experimental::ScatterNonDuplicated>;
  using ForceScatterDuplicated = SqueezeForceScatter<DeviceType, Kokkos::Experimental::ScatterDuplicated>;
  ForceScatterDuplicated dup_f;
  int dup_rows;
  void scatter_begin(ForceScatterDirect &);
  void scatter_end(ForceScatterDirect &);
  void scatter_begin(ForceScatterDuplicated &);
  void scatter_end(ForceScatterDuplicated &);
  // SQUEEZE_SCATTER_PRIVATE: copies for threads 1.., (threads - 1, rows >= nall, 3), zero between steps
  Kokkos::View<F_FLOAT **[3], Kokkos::LayoutRight, DeviceType> d_fcopies;
  template <class Kernel> void private_begin(Kernel &kernel);
  void private_end();

  int neighflag;
  int nlocal, nall;
  int scatter_request;    // SQUEEZE_SCATTER_*
  bool scatter_given;

  const double *device_table(const double *host_cells);
  void check_radii_on_device();
  // the stiffness diagnostic of the CPU class, as a device reduction over the same pair_force()
  template <squeeze::FormKind KIND> double smallest_relaxation_time_kk();
  // paper forms outside the file's c range: the CPU class's count_outside_range() on the device
  template <squeeze::FormKind KIND>
  void count_outside_range_kk(double &count, double &cmin, double &cmax);
  template <squeeze::FormKind KIND, squeeze::PowKind POW> void dispatch(EV_FLOAT &ev);
  template <squeeze::FormKind KIND, squeeze::PowKind POW, int NEIGHFLAG, int NEWTON_PAIR, int SCATTER>
  void launch(EV_FLOAT &ev);
  template <class Kernel> void fill_kernel(Kernel &kernel);

  friend void pair_virial_fdotr_compute<PairSqueezePowerlawKokkos>(PairSqueezePowerlawKokkos *);
};

}    // namespace LAMMPS_NS

#endif
#endif
