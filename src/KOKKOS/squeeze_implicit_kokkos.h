/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the loops of the coupled implicit step (squeeze_implicit.h) as Kokkos kernels,
   for pair_style squeeze/powerlaw/kk ... stable yes.
   SPDX-License-Identifier: GPL-2.0-or-later

   squeeze::ImplicitSolver runs every pass over the pairs and the degrees of freedom through an
   Exec. This one makes each pass a parallel_for, parallel_reduce or parallel_scan in DeviceType's
   execution space, on vectors in its memory space; the only atomics are the counts of the
   per-atom incidence lists, once per solve (the sums over an atom's pairs are gathers). The
   solver, and with it the algorithm, is the CPU style's.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_KOKKOS_H
#define SQUEEZE_IMPLICIT_KOKKOS_H

#include <Kokkos_Core.hpp>

#include "squeeze_implicit.h"

#include <cstddef>
#include <string>
#include <utility>

namespace squeeze {

template <class DeviceType> struct KokkosExec {
  using Storage = KokkosExec;
  using Space = typename DeviceType::execution_space;
  template <class T> struct Vector {
    Kokkos::View<T *, DeviceType> view;
  };
  using Vec = Vector<double>;
  using IVec = Vector<int>;
  template <class T> using Array = Vector<T>;
  static constexpr bool in_order = false;    // parallel passes: per-atom sums are gathers
  template <class T> static T *data(Vector<T> &v) { return v.view.data(); }
  // the first n values set to `value`; reallocated only when n outgrows the vector (with room
  // to spare: the coupled pairs' vectors change size at every solve)
  template <class T> static void assign(Vector<T> &v, std::size_t n, T value)
  {
    if (v.view.extent(0) < n)
      v.view = Kokkos::View<T *, DeviceType>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string("squeeze:solver")),
          n + n / 4 + 16);
    Kokkos::deep_copy(Kokkos::subview(v.view, std::make_pair(std::size_t(0), n)), value);
  }
  // at least n entries, their values left as they are (a pass writes every one of them)
  template <class T> static void fit(Vector<T> &v, std::size_t n)
  {
    if (v.view.extent(0) < n)
      v.view = Kokkos::View<T *, DeviceType>(
          Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string("squeeze:solver")),
          n + n / 4 + 16);
  }
  template <class F> void for_each(int n, const F &f) const
  {
    Kokkos::parallel_for(Kokkos::RangePolicy<Space>(0, n), f);
  }
  template <class S, class F> void sum(int n, const F &f, S &s) const
  {
    Kokkos::parallel_reduce(Kokkos::RangePolicy<Space>(0, n), f, s);
  }
  template <class F> int scan(int n, const F &f) const
  {
    int total = 0;
    Kokkos::parallel_scan(Kokkos::RangePolicy<Space>(0, n), f, total);
    return total;
  }
  KOKKOS_INLINE_FUNCTION static int fetch_add(int &a, int value)
  {
    return Kokkos::atomic_fetch_add(&a, value);
  }
  KOKKOS_INLINE_FUNCTION static void add(double &a, double value) { Kokkos::atomic_add(&a, value); }
};

}    // namespace squeeze

#endif
