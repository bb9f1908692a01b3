/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the serial execution policy of the stable mode's solver: its loops in order on the
   host (the CPU style, the core tests); KOKKOS/squeeze_implicit_kokkos.h has the same members as
   Kokkos kernels.
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_EXEC_H
#define SQUEEZE_EXEC_H

#include "squeeze_core.h"

#include <cstddef>
#include <vector>

/* Where a build targets plain x86-64 (LAMMPS's default flags: SSE2 only), the host loops are
   compiled twice: as the build asks, and for AVX2 with FMA, which contracts their multiply-adds
   (the pair loop: about 10% of the pair time, bench/pair-bench.sh; the stable mode's passes:
   SerialExecFma below). host_has_fma() picks one at run time, as glibc's libm does for its own
   functions. Results differ only in rounding. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__FMA__) && \
    !defined(__CUDACC__) && !defined(__HIPCC__) && !defined(SYCL_LANGUAGE_VERSION)
#define SQUEEZE_FMA_CLONE 1
#define SQUEEZE_TARGET_FMA __attribute__((target("avx2,fma")))
#endif

namespace squeeze {

// whether this CPU runs the loops compiled for AVX2 with FMA (SQUEEZE_FMA_CLONE)
inline bool host_has_fma()
{
#ifdef SQUEEZE_FMA_CLONE
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

// K sums of one reduction. Kokkos reduces a lambda's value through += (Kokkos 3: also on
// volatile operands) and starts from the default constructor.
template <int K> struct Sums {
  double v[K];
  SQUEEZE_FUNCTION Sums()
  {
    for (int k = 0; k < K; k++) v[k] = 0.0;
  }
  SQUEEZE_FUNCTION void operator+=(const Sums &o)
  {
    for (int k = 0; k < K; k++) v[k] += o.v[k];
  }
#if defined(KOKKOS_VERSION) && KOKKOS_VERSION < 40000
  SQUEEZE_FUNCTION void operator+=(const volatile Sums &o) volatile
  {
    for (int k = 0; k < K; k++) v[k] += o.v[k];
  }
#endif
};

#if defined(__GNUC__)
#define SQUEEZE_FLATTEN __attribute__((flatten))
#else
#define SQUEEZE_FLATTEN
#endif

// The solver's loops: every pass over the pairs, the atoms or the degrees of freedom is one
// for_each, sum or scan of a lambda. These run them in order on the host (the CPU style, the core
// tests); the Kokkos style supplies the same members as parallel kernels on device vectors
// (KOKKOS/squeeze_implicit_kokkos.h). No parallel pass adds into another index's entry except
// through fetch_add, once per solve (the incidence lists): per-atom sums are gathers, free of
// atomics. A pass that runs in order (in_order) may instead add each pair's terms into its
// atoms' entries: the same sums, added in the same order (pair order, as the lists are sorted),
// without the lists over every pair that the split would otherwise build for its two gathers.
struct SerialExec {
  using Storage = SerialExec;    // the vectors' owner (ImplicitWorkspace, StableStepArrays)
  using Vec = std::vector<double>;
  using IVec = std::vector<int>;
  template <class T> using Array = std::vector<T>;
  static constexpr bool in_order = true;
  template <class T> static T *data(std::vector<T> &v) { return v.data(); }
  static void assign(Vec &v, std::size_t n, double value) { v.assign(n, value); }
  static void assign(IVec &v, std::size_t n, int value) { v.assign(n, value); }
  // at least n entries, their values left as they are (a pass writes every one of them)
  template <class T> static void fit(std::vector<T> &v, std::size_t n)
  {
    if (v.size() < n) v.resize(n);
  }
  // The loop bodies are inlined (flatten), and a sum's accumulator is a local: left out of
  // line, every += of a sum is a store and a load through a reference, which the compiler
  // cannot keep in a register (it might alias the arrays the body writes), and costs a
  // store-to-load latency per term.
  template <class F> SQUEEZE_FLATTEN void for_each(int n, const F &f) const
  {
    for (int k = 0; k < n; k++) f(k);
  }
  template <class S, class F> SQUEEZE_FLATTEN void sum(int n, const F &f, S &s) const
  {
    S local = s;
    for (int k = 0; k < n; k++) f(k, local);
    s = local;
  }
  // exclusive prefix sum: f(k, partial, final) adds entry k to partial; returns the total
  template <class F> int scan(int n, const F &f) const
  {
    int partial = 0;
    for (int k = 0; k < n; k++) f(k, partial, true);
    return partial;
  }
  // (host-device where Kokkos is in: the kk fix's in-order solve compiles its lambdas as
  // KOKKOS_LAMBDA)
  SQUEEZE_FUNCTION static int fetch_add(int &a, int value)
  {
    const int old = a;
    a += value;
    return old;
  }
  // a term into another index's entry (in order: no atomic)
  SQUEEZE_FUNCTION static void add(double &a, double value) { a += value; }
};

// SerialExec whose loops, their bodies inlined, are compiled for AVX2 with FMA (where host_has_fma()
// says the CPU runs them); the same vectors (Storage). Elsewhere the same as SerialExec.
struct SerialExecFma : SerialExec {
#ifdef SQUEEZE_FMA_CLONE
  template <class F> SQUEEZE_TARGET_FMA SQUEEZE_FLATTEN void for_each(int n, const F &f) const
  {
    for (int k = 0; k < n; k++) f(k);
  }
  template <class S, class F>
  SQUEEZE_TARGET_FMA SQUEEZE_FLATTEN void sum(int n, const F &f, S &s) const
  {
    S local = s;
    for (int k = 0; k < n; k++) f(k, local);
    s = local;
  }
#endif
};

// f(exec) with the host policy this CPU runs fastest (fma: host_has_fma(), taken once by the
// caller); the one choice of the CPU fix and of the kk fix's in-order solve
template <class F> auto with_host_exec(bool fma, const F &f) -> decltype(f(SerialExec()))
{
  return fma ? f(SerialExecFma()) : f(SerialExec());
}

#if defined(KOKKOS_LAMBDA)
#define SQUEEZE_LAMBDA KOKKOS_LAMBDA
#else
#define SQUEEZE_LAMBDA [=]
#endif

}    // namespace squeeze

#endif
