/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the loops of the coupled implicit step (squeeze_implicit.h) as Kokkos kernels,
   for pair_style squeeze/powerlaw/kk ... stable yes.
   SPDX-License-Identifier: GPL-2.0-or-later

   squeeze::ImplicitSolver runs every pass over the pairs and the degrees of freedom through an
   Exec. This one makes each pass a parallel_for or parallel_reduce in DeviceType's execution
   space, on vectors in its memory space, and the pairs' adds into per-atom arrays atomic (two
   pairs of one atom may run at once). The solver, and with it the algorithm, is the CPU style's.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_KOKKOS_H
#define SQUEEZE_IMPLICIT_KOKKOS_H

#include <Kokkos_Core.hpp>

#include "squeeze_implicit.h"

#include <cstddef>

namespace squeeze {

template <class DeviceType> struct KokkosExec {
  using Space = typename DeviceType::execution_space;
  struct Vec {
    Kokkos::View<double *, DeviceType> view;
  };
  static double *data(Vec &v) { return v.view.data(); }
  // n values set to `value`; reallocated only when the size changes (at reneighbouring)
  static void assign(Vec &v, std::size_t n, double value)
  {
    if (v.view.extent(0) != n)
      v.view = Kokkos::View<double *, DeviceType>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, "squeeze:solver"), n);
    Kokkos::deep_copy(v.view, value);
  }
  template <class F> void for_each(int n, const F &f) const
  {
    Kokkos::parallel_for(Kokkos::RangePolicy<Space>(0, n), f);
  }
  template <class S, class F> void sum(int n, const F &f, S &s) const
  {
    Kokkos::parallel_reduce(Kokkos::RangePolicy<Space>(0, n), f, s);
  }
  KOKKOS_INLINE_FUNCTION static void add(double &a, double value) { Kokkos::atomic_add(&a, value); }
};

}    // namespace squeeze

#endif
