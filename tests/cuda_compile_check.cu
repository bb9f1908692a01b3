/* Compile-only check that the physics core and the pair kernel (squeeze_pair.h) build as CUDA
   device code with no host calls: the functions the Kokkos style runs in its kernels, here in a
   plain CUDA kernel (KOKKOS_INLINE_FUNCTION as Kokkos defines it for CUDA). Run by ctest when
   nvcc is found; there is no GPU needed, nothing is launched.
   SPDX-License-Identifier: GPL-2.0-or-later */
#define KOKKOS_INLINE_FUNCTION __host__ __device__ inline
#include "squeeze_implicit.h"
#include "squeeze_pair.h"
#include "squeeze_pair_loop.h"

__global__ void pair_forces(const squeeze::PairParams *p, const double *r, double *out, int n)
{
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  using squeeze::FormKind;
  using squeeze::PowKind;
  out[i] = squeeze::pair_fpair<FormKind::OCTAVE, PowKind::GENERAL>(*p, r[i], 1.0, 0.8, -0.1 * r[i]);
  out[i] += squeeze::pair_fpair<FormKind::OCTAVE, PowKind::HALF>(*p, r[i], 1.0, 0.8, -0.1 * r[i], 2.0);
  out[i] += squeeze::pair_fpair<FormKind::A5, PowKind::ONE>(*p, r[i], 1.0, 0.8, -0.1 * r[i]);
  out[i] += squeeze::pair_fpair<FormKind::A4, PowKind::THREE_HALVES>(*p, r[i], 1.0, 0.8, -0.1 * r[i]);
  out[i] += squeeze::pair_fpair<FormKind::OCTAVE, PowKind::TABLE>(*p, r[i], 1.0, 0.8, -0.1 * r[i]);
  out[i] += squeeze::pair_fpair<FormKind::B3, PowKind::GENERAL>(*p, r[i], 1.0, 0.8, -0.1 * r[i]);
  squeeze::PairGeometry geo;
  const squeeze::DamperLaw law =
      squeeze::damper_law(squeeze::pair_damper_coefficient<FormKind::OCTAVE>(*p, r[i], 1.0, 0.8, geo), p->n, p->vreg);
  out[i] += squeeze::damper_force(law, 0.1) + squeeze::damper_slope(law, 0.1) + squeeze::damper_potential(law, 0.1);
  out[i] += squeeze::octave_far_field(p->form, 1e15 * r[i]);
}

// the loop body of both pair styles with one partner at a time, as a GPU thread runs it
struct DevicePartners {
  const double *xs, *vs, *radii;
  const int *neighbours;
  const squeeze::PairParams *p;
  double *f;
  __host__ __device__ int j(int jj) const { return neighbours[jj]; }
  __host__ __device__ double x(int j, int d) const { return xs[3 * j + d]; }
  __host__ __device__ double v(int j, int d) const { return vs[3 * j + d]; }
  __host__ __device__ double radius(int j) const { return radii[j]; }
  __host__ __device__ const squeeze::PairParams &params(int) const { return *p; }
  __host__ __device__ double inv_stop_rate(const squeeze::PairParams &, int) const { return 0.0; }
  __host__ __device__ void add(int j, const double *fij, const double *) const
  {
    for (int d = 0; d < 3; d++) f[3 * j + d] -= fij[d];    // a compile check: no atomics here
  }
};

__global__ void partner_loop(DevicePartners partners, int jnum, double *fi)
{
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  squeeze::partner_forces<squeeze::FormKind::OCTAVE, squeeze::PowKind::TABLE, true, 1>(
      partners, 0.1 * i, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, jnum, fi + 3 * i);
}
