/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: helpers of the Kokkos pair style and the Kokkos stable-mode fix: views sized
   once per neighbour-list build, and ghost exchanges of per-atom arrays in a device's memory.
   SPDX-License-Identifier: GPL-2.0-or-later
------------------------------------------------------------------------- */

#ifndef SQUEEZE_KOKKOS_EXCHANGE_H
#define SQUEEZE_KOKKOS_EXCHANGE_H

#include "kokkos_type.h"

#include <cstddef>
#include <string>

// CommKokkos's device path for a pair style's ghost exchanges, both directions, with 1-d send
// lists (LAMMPS 4 Feb 2025 and later): the Kokkos style's exchanges then stay in the device's
// memory (PairSqueezePowerlawKokkos::exchange_on_device). Older releases take the host path
// below.
#if SQUEEZE_LAMMPS_VERSION >= 20250204
#define SQUEEZE_KK_DEVICE_COMM 1
#else
#define SQUEEZE_KK_DEVICE_COMM 0
#endif

namespace squeeze_kk {

// the exchange buffer's type: DAT::tdual_xfloat_1d (2025), DAT::tdual_double_1d (2026)
template <class...> struct make_void {
  using type = void;
};
template <class T, class = void> struct CommBufferOf {
  using type = typename T::tdual_double_1d;
};
template <class T> struct CommBufferOf<T, typename make_void<typename T::tdual_xfloat_1d>::type> {
  using type = typename T::tdual_xfloat_1d;
};
using CommBuffer = typename CommBufferOf<::DAT>::type;

// a view of n entries, reallocated only when n changes (at reneighbouring)
template <class View> void fit(View &view, std::size_t n, const char *name)
{
  if (view.extent(0) != n)
    view = View(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(name)), n);
}

// A per-atom array (nall atoms, width values each) in DeviceType's memory through the host
// exchange of `owner` (where the device path is not taken) (a pair style or fix with exchange(data, width, forward)). CommKokkos sends
// a device style's arrays through pack_*_kokkos() functions, which ours do not have: marked as
// a host style for the exchange, the owner's host pack functions serve. Where the memory is the
// host's (Serial, OpenMP) the mirror is the array itself and nothing is copied; on a GPU the
// array goes through a host copy.
template <class DeviceType, class Owner>
void exchange_device_array(Owner *owner, double *data, int nall, int width, bool forward)
{
  const std::size_t n = static_cast<std::size_t>(width) * nall;
  Kokkos::View<double *, DeviceType, Kokkos::MemoryTraits<Kokkos::Unmanaged>> device(data, n);
  auto host = Kokkos::create_mirror_view(device);
  Kokkos::deep_copy(host, device);
  const LAMMPS_NS::ExecutionSpace space = owner->execution_space;
  owner->execution_space = LAMMPS_NS::Host;
  owner->exchange(host.data(), width, forward);
  owner->execution_space = space;
  Kokkos::deep_copy(device, host);
}

}    // namespace squeeze_kk

#endif
