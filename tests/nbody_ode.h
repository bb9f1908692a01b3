/* Reference trajectories of N lubricated spheres for the checks of `stable yes` (issue 9):
     dx_i/dt = v_i,   m_i dv_i/dt = L_i + sum_j F(s_ij, V_ij) e_ij,
   e_ij = (x_i - x_j) / |x_i - x_j|, s_ij = |x_i - x_j| - R_i - R_j, V_ij = -(v_i - v_j) . e_ij,
   for every pair with s_ij <= gapcut, L_i a constant load, F eq. (1) of squeeze_core.h written
   out here from the papers' formula (f(n, c) from the shipped OCTAVE table, 2e-14 from the
   reference), integrated by classical RK4 with a step far below the smallest relaxation time.
   Independent of the stable mode and of the pair style it checks.
   SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_NBODY_ODE_H
#define SQUEEZE_NBODY_ODE_H

#include "squeeze_core.h"

#include <cmath>
#include <random>
#include <vector>

namespace squeeze_test {

struct Spheres {
  // fluid and film: immersed (B = R_eff), floor of the evaluated gap
  double K = 1.0, n = 1.0, gapcut = 0.3, smin = 1e-6;
  const squeeze::FilmForm *form = nullptr;    // f(n, c); nullptr: the reference evaluator
  std::vector<double> x, v, load;    // 3 per sphere
  std::vector<double> radius, mass;
  std::vector<int> held;    // 1: the sphere never moves (a floor)

  int count() const { return static_cast<int>(radius.size()); }
  void add(double px, double py, double pz, double d, double density)
  {
    for (double c : {px, py, pz}) x.push_back(c);
    for (int c = 0; c < 3; c++) v.push_back(0.0), load.push_back(0.0);
    radius.push_back(0.5 * d);
    mass.push_back(density * squeeze::PI * d * d * d / 6.0);
    held.push_back(0);
  }

  // eq. (1): 2 pi K ((2n+1)/n)^n V^n B^(n+3) / s0^(2n+1) f(n, c), c = B^2 / (R s0), B = R,
  // R = 2 R1 R2 / (R1 + R2); signed (> 0 on approach)
  double pair_force(double R1, double R2, double s, double V) const
  {
    const double R = 2.0 * R1 * R2 / (R1 + R2), B = R;
    const double s0 = std::fmax(s, std::fmax(smin, 1e-9 * R));
    const double c = B * B / (R * s0);
    const double f =
        form ? squeeze::film_integral(*form, c) : squeeze::film_integral_reference(n, c);
    const double pre =
        n == 0.0 ? 2.0 * M_PI * K : 2.0 * M_PI * K * std::pow((2.0 * n + 1.0) / n, n);
    const double F =
        pre * std::pow(std::fabs(V), n) * std::pow(B, n + 3.0) / std::pow(s0, 2.0 * n + 1.0) * f;
    return V >= 0 ? F : -F;
  }

  // accelerations at (x, v); also the smallest pair relaxation time m_eff / (dF/dV) (n F / V)
  void accelerations(const std::vector<double> &px, const std::vector<double> &pv,
                     std::vector<double> &a, double *tau_min = nullptr) const
  {
    const int N = count();
    a.assign(3 * N, 0.0);
    std::vector<double> f(load);
    double tmin = INFINITY;
    for (int i = 0; i < N; i++)
      for (int j = i + 1; j < N; j++) {
        double del[3], r2 = 0, dvdx = 0;
        for (int c = 0; c < 3; c++) {
          del[c] = px[3 * i + c] - px[3 * j + c];
          r2 += del[c] * del[c];
          dvdx += (pv[3 * i + c] - pv[3 * j + c]) * del[c];
        }
        const double r = std::sqrt(r2), s = r - radius[i] - radius[j];
        if (s > gapcut) continue;
        const double V = -dvdx / r;
        const double F = pair_force(radius[i], radius[j], s, V);
        for (int c = 0; c < 3; c++) {
          f[3 * i + c] += F * del[c] / r;
          f[3 * j + c] -= F * del[c] / r;
        }
        if (tau_min && V != 0.0) {
          const double m_eff = (held[i]   ? mass[j]
                                : held[j] ? mass[i]
                                          : mass[i] * mass[j] / (mass[i] + mass[j]));
          tmin = std::fmin(tmin, m_eff * std::fabs(V) / (n * std::fabs(F)));
        }
      }
    for (int i = 0; i < N; i++)
      for (int c = 0; c < 3; c++) a[3 * i + c] = held[i] ? 0.0 : f[3 * i + c] / mass[i];
    if (tau_min) *tau_min = tmin;
  }

  // advance by time T with RK4 steps of at most h_rel times the current smallest relaxation time
  // (and at most h_max)
  void advance(double T, double h_rel, double h_max)
  {
    const int N3 = 3 * count();
    std::vector<double> k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v, xt(N3), vt(N3);
    double t = 0.0;
    while (t < T) {
      double tau = INFINITY;
      accelerations(x, v, k1v, &tau);
      double h = std::fmin(h_max, h_rel * tau);
      if (t + h > T) h = T - t;
      k1x = v;
      for (int k = 0; k < N3; k++) xt[k] = x[k] + 0.5 * h * k1x[k], vt[k] = v[k] + 0.5 * h * k1v[k];
      accelerations(xt, vt, k2v);
      k2x = vt;
      for (int k = 0; k < N3; k++) xt[k] = x[k] + 0.5 * h * k2x[k], vt[k] = v[k] + 0.5 * h * k2v[k];
      accelerations(xt, vt, k3v);
      k3x = vt;
      for (int k = 0; k < N3; k++) xt[k] = x[k] + h * k3x[k], vt[k] = v[k] + h * k3v[k];
      accelerations(xt, vt, k4v);
      k4x = vt;
      for (int k = 0; k < N3; k++) {
        x[k] += h / 6.0 * (k1x[k] + 2 * k2x[k] + 2 * k3x[k] + k4x[k]);
        v[k] += h / 6.0 * (k1v[k] + 2 * k2v[k] + 2 * k3v[k] + k4v[k]);
      }
      t += h;
    }
  }

  // surface gaps of the pairs (i < j) listed in `pairs` (2 indices each)
  std::vector<double> gaps(const std::vector<int> &pairs) const
  {
    std::vector<double> out;
    for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) {
      const int i = pairs[k], j = pairs[k + 1];
      double r2 = 0;
      for (int c = 0; c < 3; c++)
        r2 += (x[3 * i + c] - x[3 * j + c]) * (x[3 * i + c] - x[3 * j + c]);
      out.push_back(std::sqrt(r2) - radius[i] - radius[j]);
    }
    return out;
  }

  // every pair within gapcut now
  std::vector<int> close_pairs(double within) const
  {
    std::vector<int> out;
    for (int i = 0; i < count(); i++)
      for (int j = i + 1; j < count(); j++) {
        const double g = gaps({i, j})[0];
        if (g <= within) out.push_back(i), out.push_back(j);
      }
    return out;
  }
};

// The relaxation time of the stiffest pair when it carries a unit load at its terminal speed
// V = (1 / A)^(1/n) (A: its force at unit speed): the time scale of the start-up transient
inline double tau_estimate(const Spheres &s)
{
  double tau = INFINITY;
  for (int i = 0; i < s.count(); i++)
    for (int j = i + 1; j < s.count(); j++) {
      const double gap = s.gaps({i, j})[0];
      if (gap > s.gapcut || (s.held[i] && s.held[j])) continue;
      const double A = s.pair_force(s.radius[i], s.radius[j], gap, 1.0);
      const double m = s.held[i]   ? s.mass[j]
                       : s.held[j] ? s.mass[i]
                                   : s.mass[i] * s.mass[j] / (s.mass[i] + s.mass[j]);
      tau = std::fmin(tau, m * std::pow(1.0 / A, 1.0 / s.n) / s.n);
    }
  return tau;
}

// A chain of N spheres (d = 1, density 1) along x with gaps `gap`; the end spheres pushed inward
// by a unit load, every sphere by a random axial load of size `noise` on top, loads summing to zero
inline Spheres make_chain(int N, double gap, double K, double n, double noise, unsigned seed)
{
  Spheres s;
  s.K = K;
  s.n = n;
  for (int i = 0; i < N; i++) s.add(i * (1.0 + gap), 0, 0, 1.0, 1.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  s.load[0] += 1.0;
  s.load[3 * (N - 1)] -= 1.0;
  double mean[3] = {0, 0, 0};
  for (int i = 0; i < N; i++)
    s.load[3 * i] += noise * U(rng);    // along the chain: normal lubrication gives no tangential
        // resistance, sideways loads would fling spheres off
  for (int i = 0; i < N; i++)
    for (int c = 0; c < 3; c++) mean[c] += s.load[3 * i + c] / N;
  for (int i = 0; i < N; i++)
    for (int c = 0; c < 3; c++) s.load[3 * i + c] -= mean[c];
  return s;
}

// 19 spheres (d = 1, density 1) on a simple cubic lattice of spacing 1 + gap within a ball,
// displaced at random by up to 0.2 gap, each pulled toward the centre by a load of random size
// 1 +- noise, loads summing to zero
inline Spheres make_cluster(double gap, double K, double n, double noise, unsigned seed)
{
  Spheres s;
  s.K = K;
  s.n = n;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double a = 1.0 + gap;
  for (int i = -2; i <= 2; i++)
    for (int j = -2; j <= 2; j++)
      for (int k = -2; k <= 2; k++) {
        if (i * i + j * j + k * k > 2) continue;    // centre, 6 faces, 12 edges: 19 spheres
        s.add(a * i + 0.2 * gap * U(rng), a * j + 0.2 * gap * U(rng), a * k + 0.2 * gap * U(rng),
              1.0, 1.0);
      }
  const int N = s.count();
  double mean[3] = {0, 0, 0};
  for (int i = 0; i < N; i++) {
    double r = 0;
    for (int c = 0; c < 3; c++) r += s.x[3 * i + c] * s.x[3 * i + c];
    r = std::sqrt(r);
    const double size = 1.0 + noise * U(rng);    // radial: normal lubrication gives no
    for (int c = 0; c < 3; c++) {    // tangential resistance to sideways loads
      s.load[3 * i + c] = r > 0 ? -size * s.x[3 * i + c] / r : 0.0;
      mean[c] += s.load[3 * i + c] / N;
    }
  }
  for (int i = 0; i < N; i++)
    for (int c = 0; c < 3; c++) s.load[3 * i + c] -= mean[c];
  return s;
}

}    // namespace squeeze_test

#endif
