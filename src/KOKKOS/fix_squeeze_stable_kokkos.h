/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the stable mode of pair_style squeeze/powerlaw/kk: FixSqueezeStable's step
   (squeeze_stable_step.h) with its per-atom arrays in DeviceType's memory and its passes as
   kernels (squeeze::KokkosExec); the solve as kernels too, or in order where the memory is the
   host's (stable_serial). The Kokkos pair style creates it.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(SQUEEZE_STABLE/kk,FixSqueezeStableKokkos<LMPDeviceType>);
FixStyle(SQUEEZE_STABLE/kk/device,FixSqueezeStableKokkos<LMPDeviceType>);
FixStyle(SQUEEZE_STABLE/kk/host,FixSqueezeStableKokkos<LMPHostType>);
// clang-format on
#else

#ifndef LMP_FIX_SQUEEZE_STABLE_KOKKOS_H
#define LMP_FIX_SQUEEZE_STABLE_KOKKOS_H

// Kokkos first: squeeze_core.h turns SQUEEZE_FUNCTION into KOKKOS_INLINE_FUNCTION only when
// KOKKOS_INLINE_FUNCTION is already defined.
#include "kokkos_type.h"

#include "fix_squeeze_stable.h"
#include "squeeze_implicit_kokkos.h"

namespace LAMMPS_NS {

template <class DeviceType> class PairSqueezePowerlawKokkos;

template <class DeviceType> class FixSqueezeStableKokkos : public FixSqueezeStable {
 public:
  FixSqueezeStableKokkos(class LAMMPS *, int, char **);

  // a per-atom array in DeviceType's memory through the fix's (host) ghost exchange
  void exchange_device(double *data, int width, bool forward);

  void stable_step(int vflag) override;

  // the driver's view of this fix (squeeze_stable_step.h); public: CUDA's device lambdas may
  // not take a private type among their enclosing function's template arguments
  struct DeviceSide;

 private:
  PairSqueezePowerlawKokkos<DeviceType> *kk_pair() const;
  using Exec = squeeze::KokkosExec<DeviceType>;
  squeeze::StableStepArrays<Exec> d_arrays;
  Kokkos::View<int *, DeviceType> d_held;
  Kokkos::View<int *, DeviceType> d_image_owner;    // solve_images() in DeviceType's memory
  bigint image_owner_build = -1;                    // neighbor->ncalls when it was copied
  bool copy_solve_images();
  bool solve_in_order(int npairs);    // stable_serial
  squeeze::ImplicitWorkspace<Exec> d_iwork;
  squeeze::ImplicitWorkspace<squeeze::SerialExec> h_iwork;    // one host thread: in order
};

}    // namespace LAMMPS_NS

#endif
#endif
