/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the one switch over the form of f(n, c) and the kind of x^n (and, for the
   force loops, whether vreg auto's cap is tested).
   SPDX-License-Identifier: GPL-2.0-or-later

   A loop over pairs is compiled for one form and one power (squeeze_core.h: FormKind, PowKind),
   so that neither is a branch per pair. with_form() turns the run's form and power into types
   and calls the loop's caller with them; every style dispatches through it and nowhere else.
   x^n is specialised (sqrt, identity, x sqrt x, or the per-n table for any other n) for the
   default form OCTAVE only: the paper forms and `exact` are for comparisons and take std::pow.
   with_cap() does the same for the cap of vreg auto, which only the force loops test.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_DISPATCH_H
#define SQUEEZE_DISPATCH_H

#include "squeeze_core.h"

#include <type_traits>

namespace squeeze {

template <FormKind K> using FormTag = std::integral_constant<FormKind, K>;
template <PowKind P> using PowTag = std::integral_constant<PowKind, P>;

namespace detail {
  // `exact` runs on the host only (quadrature): device dispatchers leave it out
  template <bool WITH_EXACT> struct ExactCall {
    template <class F> static void call(F &f)
    {
      f(FormTag<FormKind::EXACT>(), PowTag<PowKind::GENERAL>());
    }
  };
  template <> struct ExactCall<false> {
    template <class F> static void call(F &) {}
  };
}    // namespace detail

// f(FormTag<form>(), PowTag<pow>()) for the run's form and power (pow: that of every type pair's
// n, TABLE where they differ). WITH_EXACT false: nothing is called for `exact`.
template <bool WITH_EXACT = true, class F> void with_form(FormKind form, PowKind pow, F &&f)
{
  switch (form) {
    case FormKind::OCTAVE:
      switch (pow) {
        case PowKind::HALF:
          return f(FormTag<FormKind::OCTAVE>(), PowTag<PowKind::HALF>());
        case PowKind::ONE:
          return f(FormTag<FormKind::OCTAVE>(), PowTag<PowKind::ONE>());
        case PowKind::THREE_HALVES:
          return f(FormTag<FormKind::OCTAVE>(), PowTag<PowKind::THREE_HALVES>());
        case PowKind::GENERAL:    // OCTAVE's x^n for any n is its table
        case PowKind::TABLE:
          return f(FormTag<FormKind::OCTAVE>(), PowTag<PowKind::TABLE>());
      }
      return;
    case FormKind::A5:
      return f(FormTag<FormKind::A5>(), PowTag<PowKind::GENERAL>());
    case FormKind::A4:
      return f(FormTag<FormKind::A4>(), PowTag<PowKind::GENERAL>());
    case FormKind::B3:
      return f(FormTag<FormKind::B3>(), PowTag<PowKind::GENERAL>());
    case FormKind::EXACT:
      return detail::ExactCall<WITH_EXACT>::call(f);
  }
}

// The force loops' switch besides the form: f(CapTag<cap>()), cap: whether any type pair of the
// run has vreg auto, so that a loop without it does not test the cap per pair
template <bool B> using CapTag = std::integral_constant<bool, B>;
template <class F> void with_cap(bool cap, F &&f)
{
  if (cap)
    f(CapTag<true>());
  else
    f(CapTag<false>());
}

}    // namespace squeeze

#endif
