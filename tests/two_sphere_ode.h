/* Exact two-sphere trajectories for the stability checks: the relative normal motion of two
   spheres under a constant approaching load F0,
     ds/dt = -V,   m_eff dV/dt = F0 - F_squeeze(s, V),
   integrated by classical RK4 with a step far below the pair's relaxation time (adaptive), using
   the reference f(n, c). Independent of LAMMPS and of the stable mode it checks.
   SPDX-License-Identifier: GPL-2.0-or-later */
#ifndef SQUEEZE_TWO_SPHERE_ODE_H
#define SQUEEZE_TWO_SPHERE_ODE_H

#include "squeeze_pair.h"

#include <cmath>
#include <vector>

namespace squeeze_test {

struct TwoSpheres {
  double K = 1.0, n = 1.0;         // fluid
  double R1 = 1.0, R2 = 1.0;       // radii
  double m1 = 1.0, m2 = 1.0;       // masses
  double smin = 0.0, vreg = 0.0;   // as in pair_coeff (smin: the evaluated gap's floor)
  double film_ratio = 1.0;         // B = film_ratio * R (immersed: 1)
  double F0 = 0.0;                 // load pushing the spheres together
  // f(n, c) for the ODE: the reference evaluator, or a fast form accurate to rounding (OCTAVE,
  // 2e-14) where the ODE needs millions of evaluations
  const squeeze::FilmForm *form = nullptr;

  double m_eff() const { return m1 * m2 / (m1 + m2); }
  // 1/R = 1/(2 R1) + 1/(2 R2), eq. (4): typed here, not taken from the pair code it checks
  double R() const { return 1.0 / (0.5 / R1 + 0.5 / R2); }

  // signed squeeze force on the relative motion (> 0 opposes approach V > 0): eq. (1) typed out
  // (gap floor max(smin, 1e-9 R), linear law below vreg), in logarithms so that SI-sized inputs
  // stay in range; only f(n, c) is shared with the code under test, and f is checked against
  // the reference on its own (tests/test_shipped_files.cpp)
  double squeeze(double s, double V) const
  {
    const double R = this->R(), B = film_ratio * R;
    const double s0 = std::fmax(s, std::fmax(smin, 1e-9 * R));
    const double c = B * B / (R * s0);
    const double f = form ? squeeze::film_integral(*form, c) : squeeze::film_integral_reference(n, c);
    const double speed = std::fabs(V);
    if (speed == 0.0) return 0.0;
    const double log_law = speed < vreg ? std::log(speed) + (n - 1.0) * std::log(vreg) : n * std::log(speed);
    const double log_pre = n == 0.0 ? 0.0 : n * std::log((2.0 * n + 1.0) / n);
    const double F = 2.0 * 3.14159265358979323846 * K * f *
        std::exp(log_pre + log_law + (n + 3.0) * std::log(B) - (2.0 * n + 1.0) * std::log(s0));
    return V >= 0 ? F : -F;
  }

  // terminal approach speed at gap s, where the squeeze force balances the load (bisection)
  double terminal_speed(double s) const
  {
    double lo = 0.0, hi = 1.0;
    while (squeeze(s, hi) < F0) hi *= 2.0;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (squeeze(s, mid) < F0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  // gap and speed at the times `at` (ascending), from (s, V) at t = 0
  // (stops early, leaving NaN, once the gap is below stop_gap)
  std::vector<double> gaps(double s, double V, const std::vector<double> &at,
                           std::vector<double> *speeds = nullptr, double stop_gap = -INFINITY) const
  {
    std::vector<double> out;
    double t = 0.0;
    const double m = m_eff();
    auto rhs = [&](double ss, double vv, double &ds, double &dv) {
      ds = -vv;
      dv = (F0 - squeeze(ss, vv)) / m;
    };
    const double v_scale = std::fabs(V);
    for (double target : at) {
      while (t < target) {
        if (F0 == 0.0 && std::fabs(V) <= 1e-13 * v_scale) {
          // n < 1 stops a free approach in finite time: at rest, it stays at rest
          V = 0.0;
          t = target;
          break;
        }
        // a step of 1/50 of the relaxation time m_eff / (n F / V), and of 1/1000 of the gap's
        // closing time
        const double Fs = std::fabs(squeeze(s, V));
        const double tau_now = (Fs > 0 && n > 0) ? m * std::fabs(V) / (n * Fs) : INFINITY;
        double h = std::fmin(0.02 * tau_now, target - t);
        h = std::fmin(h, 1e-3 * std::fmax(s, 1e-12) / std::fmax(std::fabs(V), 1e-300));
        if (!(h > 0)) h = target - t;
        double k1s, k1v, k2s, k2v, k3s, k3v, k4s, k4v;
        rhs(s, V, k1s, k1v);
        rhs(s + 0.5 * h * k1s, V + 0.5 * h * k1v, k2s, k2v);
        rhs(s + 0.5 * h * k2s, V + 0.5 * h * k2v, k3s, k3v);
        rhs(s + h * k3s, V + h * k3v, k4s, k4v);
        s += h * (k1s + 2 * k2s + 2 * k3s + k4s) / 6;
        V += h * (k1v + 2 * k2v + 2 * k3v + k4v) / 6;
        t += h;
      }
      out.push_back(s);
      if (speeds) speeds->push_back(V);
      if (s < stop_gap) {
        out.resize(at.size(), NAN);
        break;
      }
    }
    return out;
  }
};

}    // namespace squeeze_test

#endif
