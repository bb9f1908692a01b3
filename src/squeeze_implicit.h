/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the coupled implicit lubrication step of `stable yes` (issue 9).
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS, like squeeze_core.h; the pair style supplies the pairs, the
   masses and the communication (Comm below), the core tests a serial Comm.

   Step. With every force but lubrication known, v* is the velocity of the next drift that those
   forces alone give (velocity Verlet: v* = v(n-1/2) + dt f_other / m). Geometry is frozen at the
   step's positions: pair p = (i, j) has the unit normal e = (x_i - x_j) / r and the approach
   speed V = -(v_i - v_j) . e. The new velocities v = v* + u solve one backward-Euler step of
   m dv/dt = f_other + sum_p F_p(V_p) (+e on i, -e on j), i.e. they minimise the convex
     Phi(u) = sum_dof (m / dt) u^2 / 2 + sum_p D_p(V_p(u)),   D_p' = F_p,                  (1)
   D_p = A |V|^(n+1) / (n+1) (the linear law, A vreg^(n-1) V^2 / 2, below vreg). Phi is strictly
   convex (the mass term), so the minimum is unique, and it is found by Newton's method with a
   line search (Phi is C^1; its Hessian is capped where dF/dV = n F / V diverges as V -> 0 for
   n < 1 without vreg) and preconditioned (3x3 block-Jacobi) conjugate gradients for the Newton
   systems, matrix-free: every product is a loop over the pairs.
   The lubrication force of pair p is then F_p(V_p(v)): with it the integrator's next drift is v.

   Split (stiff_only, the default). Most pairs of a suspension are not stiff at the step: their
   damping rate is far below m / dt. Those are stepped explicitly, as the plain mode steps them
   (F_p at the speed of the last drift), where a bound on their rates makes that step free of
   overshoot (partition() below); only the others are unknowns of (1), with the explicit forces
   as loads.
   The pair loops of Newton and CG then run over the stiff pairs alone, and the stiff clusters,
   not the whole packing, set the CG iterations. With stiff_only false every pair is coupled.

   Properties (exact at the solution, to the solver tolerance in practice):
   - kinetic energy: KE(v) - KE(v*) = -dt sum_p F_p V_p - sum m |u|^2 / 2 <= 0, since F V >= 0:
     lubrication never raises the kinetic energy over what the other forces give;
   - momentum: every pair's force acts with opposite signs on its two atoms;
   - a held degree of freedom (infinite mass: no integrator moves the atom, or a fix sets its
     force) is not an unknown: u = 0 there.

   Gap guard: while a gap is above the floor, no step may close it below half the floor. The
   constraint V_p <= (gap - keep) / dt is added to (1) by an augmented Lagrangian,
     + (1 / (2 rho)) [max(0, lambda + rho (V - V_max))^2 - lambda^2],
   whose multiplier lambda is raised until every guarded pair keeps its gap (target
   V_max = (gap - 0.75 floor) / dt, accepted at (gap - 0.5 floor) / dt). Its force
   max(0, lambda + rho (V - V_max)) only opposes an approach, so it adds no kinetic energy.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_H
#define SQUEEZE_IMPLICIT_H

#include "squeeze_core.h"

#include <cmath>
#include <vector>

namespace squeeze {

/* ----------------------------------------------------------------------
   A pair's damper at its frozen gap: F(V) = sign(V) A phi(|V|), phi(s) = s^n for s >= vreg and
   s vreg^(n-1) below (matched at vreg), with its potential D and slope dF/dV
------------------------------------------------------------------------- */

struct DamperLaw {
  double A = 0.0;       // force per unit speed^n (prefactor f(n, c) B^(n+3) / s0^(2n+1))
  double n = 1.0;       // flow index
  double vreg = 0.0;    // linear law below this speed
  double lin = 0.0;     // A vreg^(n-1): slope of the linear law
};

SQUEEZE_FUNCTION DamperLaw damper_law(double A, double n, double vreg)
{
  DamperLaw L;
  L.A = A;
  L.n = n;
  L.vreg = vreg;
  if (vreg > 0.0) L.lin = A * std::pow(vreg, n - 1.0);
  return L;
}

// s^n with the flow indices a scene is likely to use done without std::pow
SQUEEZE_FUNCTION double damper_pow(double s, double n)
{
  if (n == 1.0) return s;
  if (n == 0.5) return std::sqrt(s);
  if (n == 1.5) return s * std::sqrt(s);
  return std::pow(s, n);
}

// F(V), signed: > 0 on approach (V > 0)
SQUEEZE_FUNCTION double damper_force(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  const double F = s < L.vreg ? L.lin * s : L.A * damper_pow(s, L.n);
  return V >= 0.0 ? F : -F;
}

// dF/dV >= 0 (INFINITY at V = 0 for n < 1 without vreg)
SQUEEZE_FUNCTION double damper_slope(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return L.lin;
  if (s > 0.0) return L.n * L.A * damper_pow(s, L.n) / s;
  return L.n < 1.0 ? INFINITY : (L.n == 1.0 ? L.A : 0.0);
}

// A vreg^(n+1) (1/2 - 1/(n+1)), which makes D continuous at vreg (computed where needed: the
// pair records that the solver streams stay small)
SQUEEZE_FUNCTION double damper_offset(const DamperLaw &L)
{
  return L.vreg > 0.0 ? L.lin * L.vreg * L.vreg * (0.5 - 1.0 / (L.n + 1.0)) : 0.0;
}

// D(V) = integral_0^|V| F, convex and even
SQUEEZE_FUNCTION double damper_potential(const DamperLaw &L, double V)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return 0.5 * L.lin * s * s;
  return L.A * damper_pow(s, L.n) * s / (L.n + 1.0) + damper_offset(L);
}

// D(V) from F = damper_force(L, V), without a second power: |F| |V| / (n+1) + offset above vreg
SQUEEZE_FUNCTION double damper_potential_from_force(const DamperLaw &L, double V, double F)
{
  const double s = std::fabs(V);
  if (s < L.vreg) return 0.5 * L.lin * s * s;
  return std::fabs(F) * s / (L.n + 1.0) + damper_offset(L);
}

/* ----------------------------------------------------------------------
   The coupled solve
------------------------------------------------------------------------- */

// One pair of the coupled step: 136 bytes, which every pass over the pairs streams (near
// tau_min the split's passes over all pairs are most of a step's cost); what follows from other
// members (the pair's weight, the guard's penalty, the Newton cap) is not stored.
struct ImplicitPair {
  int i = 0, j = 0;           // local atom indices; j may be a ghost
  signed char to_j = 1;       // 1: this rank adds the pair's terms to j (j owned, or newton on)
  signed char coupled = 1;    // 1: an unknown of the coupled solve; 0: stepped explicitly
  signed char pinned = 0;     // 1: kept in the coupled solve (its explicit step broke the guard)
  double e[3] = {0, 0, 0};    // unit normal (x_i - x_j) / r
  DamperLaw law;
  double vstar = 0.0;            // approach speed that the other forces alone give
  double v_max = INFINITY;       // gap guard: target bound on V (INFINITY: no guard)
  double v_accept = INFINITY;    // gap guard: accepted bound on V
  double lambda = 0.0;           // gap guard: multiplier
  double mu_dt = INFINITY;       // reduced mass / dt: scales the guard's penalty and the cap
  // per iterate; an explicit pair's speed is that of the last drift, and its force F there
  double speed = 0.0;         // V at the current iterate
  double last_speed = 0.0;    // V at the iterate before (n < 1: sign changes)
  double force = 0.0;         // F(V) + guard force: > 0 repulsive; the result

  // the pair's share in global sums: 1/2 where two ranks hold it (newton off, j a ghost)
  SQUEEZE_FUNCTION double weight() const { return to_j ? 1.0 : 0.5; }
  // the guard's penalty, 100 mu / dt: stiff against the pair's inertia, mild for CG
  SQUEEZE_FUNCTION double rho() const { return 100.0 * mu_dt; }
  // the largest slope the Newton matrix takes, 1e12 mu / dt: far above any that changes the step
  SQUEEZE_FUNCTION double k_cap() const { return 1e12 * mu_dt; }
};

struct ImplicitSettings {
  double tol = 1e-10;        // relative residual |grad Phi| / (|m u / dt| + |sum of pair forces|)
  int max_newton = 50;       // Newton iterations per guard round
  int max_cg = 2000;         // CG iterations per Newton system
  int max_guard = 30;        // guard rounds (multiplier updates)
  bool stiff_only = true;    // only the pairs that the explicit step cannot take are coupled
};

struct ImplicitStats {
  int newton = 0, cg = 0, guard_rounds = 0;
  double residual = 0.0;
  bool converged = true;
  int guard_violations = 0;    // pairs that still close below half the floor (0 when converged)
  double pairs = 0.0, coupled_pairs = 0.0;    // all pairs, and those in the coupled solve
  int passes = 0;    // passes over the coupled pairs (gradients, products, line points): the cost
};

// Guard terms of a pair at approach speed V: its force and slope
SQUEEZE_FUNCTION double guard_force(const ImplicitPair &p, double V)
{
  if (!(p.v_max < INFINITY)) return 0.0;
  const double t = p.lambda + p.rho() * (V - p.v_max);
  return t > 0.0 ? t : 0.0;
}

SQUEEZE_FUNCTION double guard_potential(const ImplicitPair &p, double V)
{
  if (!(p.v_max < INFINITY)) return 0.0;
  const double t = guard_force(p, V);
  return (t * t - p.lambda * p.lambda) / (2.0 * p.rho());
}

// The stiffest damping that the stable mode takes for n < 1: below the speed at which the power
// law's secant rate F / V reaches STOP_RATIO mu / dt (the pair would relax in dt / 1e4, and one
// backward-Euler step takes 1e4 off its speed either way) the law is linear at that rate.
// Without it the rate A |V|^(n-1) is unbounded as pairs stop, Newton's steps no longer reduce
// the force residual, and the forces of the unconverged iterate can raise the kinetic energy. A
// 19-sphere cluster (n = 0.5, vreg 0, no load) moving at random at 100 tau_min of its start
// (ImplicitTrajectory.ShearThinningClusterComesToRestConverged) left 64 of 200 solves
// unconverged, and its kinetic energy rose in a step; with a ratio of 1e8 75, 1e6 40, 1e4
// none (11 Newton iterations per solve). A 1000-sphere suspension coming to rest at 100 tau_min
// (bench/in.stable-cost) left 37 of 60 unconverged (residuals up to 0.96) and its kinetic
// energy rose 20x between two reports; 1e4: none. The price: a loaded pair whose quasi-static
// speed is below that speed, at dt above n 1e4 of its tau, moves at the linear law's speed.
constexpr double STOP_RATIO = 1e4;

// A pair's damping dF/dV as the stable mode takes it (reduced mass mu): for n < 1 at most the
// linear law's STOP_RATIO mu / dt; the relaxation time that both styles report
SQUEEZE_FUNCTION double implicit_damping(double damping, double n, double mu, double dt)
{
  const double most = STOP_RATIO * mu / dt;
  return n < 1.0 && damping > most ? most : damping;
}

// The solve's settings of a pair (its law set) with surface gap `gap`, gap floor `floor` and
// reduced mass mu (the free atom's mass where the other is held): the gap guard while the gap is
// above the floor (penalty ImplicitPair::rho()), the scale of the Newton matrix's cap (k_cap()),
// and for n < 1 the linear law below the speed of STOP_RATIO (where it exceeds vreg).
SQUEEZE_FUNCTION void implicit_pair_settings(ImplicitPair &p, double gap, double floor, double mu,
                                             double dt)
{
  // one division (hoisted out of a loop over pairs with the same dt), not three per pair
  const double per_dt = 1.0 / dt;
  p.mu_dt = mu * per_dt;
  if (gap > floor) {
    p.v_max = (gap - 0.75 * floor) * per_dt;
    p.v_accept = (gap - 0.5 * floor) * per_dt;
  }
  if (p.law.n < 1.0 && p.law.A > 0.0) {
    // A v^(n-1) = STOP_RATIO mu / dt
    const double rate = STOP_RATIO * p.mu_dt, ratio = p.law.A / rate;
    const double v = p.law.n == 0.5 ? ratio * ratio : std::pow(ratio, 1.0 / (1.0 - p.law.n));
    if (v > p.law.vreg) {
      p.law.vreg = v;
      p.law.lin = rate;
    }
  }
}

// Approach speed -(w_i - w_j) . e that the per-atom velocities w give the pair
SQUEEZE_FUNCTION double pair_approach(const ImplicitPair &q, const double *w)
{
  const double *wi = w + 3 * q.i, *wj = w + 3 * q.j;
  return -((wi[0] - wj[0]) * q.e[0] + (wi[1] - wj[1]) * q.e[1] + (wi[2] - wj[2]) * q.e[2]);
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
  using Vec = std::vector<double>;
  using IVec = std::vector<int>;
  static constexpr bool in_order = true;
  static double *data(Vec &v) { return v.data(); }
  static int *data(IVec &v) { return v.data(); }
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
  static int fetch_add(int &a, int value)
  {
    const int old = a;
    a += value;
    return old;
  }
};

#if defined(KOKKOS_LAMBDA)
#define SQUEEZE_LAMBDA KOKKOS_LAMBDA
#else
#define SQUEEZE_LAMBDA [=]
#endif

/* Comm must provide (the pair style: LAMMPS communication; tests: serial, no ghosts)
     void forward(double *data, int width);  // owners' values -> their ghost copies
     void reverse(double *data, int width);  // ghost entries added to their owners
     void sum(double *data, int count);      // global sums, in place
     void restrict_to(const double *flags);  // from here exchange only atoms with flag > 0
                                             // (nullptr: all); may ignore it and send all
   Arrays hold `width` values per atom, owned atoms first (nlocal), then ghosts (nall), in the
   memory Exec's loops run in. mdt[3 nlocal]: m / dt per degree of freedom, 0 for a held one.
   u[3 nall]: on entry the last drift's velocities minus v* (the explicit pairs' speeds and the
   initial guess; held entries 0; ghosts are filled here), on return the solution.
   pairs[npairs]: the pairs, whose speed and force the solve leaves at the solution.
   Widths: up to 3 forward and SPLIT_LEVELS (8) reverse.
   Every loop body is a lambda that sees locals only (the solver object stays on the host), so
   the members are public: CUDA's device lambdas may not sit in private member functions. */
// The solver's work vectors, kept by a caller that solves every step (no allocation per solve)
template <class Exec> struct ImplicitWorkspace {
  typename Exec::Vec g, p, r, z, d, q, block, pair_value, share, gext, levels, hot, pair_vec,
      atom_coupled;
  typename Exec::IVec first, incidence, cursor, active, hot_atoms, coupled_atoms;
};

template <class Exec, class Comm> class ImplicitSolver {
 public:
  using Vec = typename Exec::Vec;
  using IVec = typename Exec::IVec;

  ImplicitSolver(ImplicitPair *pairs_, int npairs_, int nlocal_, int nall_, const double *mdt_,
                 Comm &comm_, ImplicitWorkspace<Exec> &work, const Exec &exec_ = Exec()) :
      pairs(pairs_),
      npairs(npairs_), nlocal(nlocal_), nall(nall_), mdt(mdt_), comm(comm_), exec(exec_), g(work.g),
      p(work.p), r(work.r), z(work.z), d(work.d), q(work.q), block(work.block),
      pair_value(work.pair_value), share(work.share), gext(work.gext), levels(work.levels),
      hot(work.hot), pair_vec(work.pair_vec), first(work.first), incidence(work.incidence),
      cursor(work.cursor), active(work.active), hot_atoms(work.hot_atoms),
      atom_coupled(work.atom_coupled), coupled_atoms(work.coupled_atoms)
  {
  }

  ImplicitStats solve(double *u, const ImplicitSettings &set)
  {
    ImplicitStats st;
    const double *m = mdt;
    exec.for_each(
        3 * nlocal, SQUEEZE_LAMBDA(const int k) {
          if (m[k] == 0.0) u[k] = 0.0;
        });
    comm.forward(u, 3);
    partition(u, set.stiff_only);
    // a pair whose explicit step would close its gap too far joins the coupled solve, which is
    // then solved again (from its last solution); a few rounds at most, in practice one
    ImplicitPair *P = pairs;
    for (int attempt = 0;; ++attempt) {
      solve_coupled(u, set, st);
      if (!set.stiff_only) break;
      Sums<1> bad;
      exec.sum(
          npairs,
          SQUEEZE_LAMBDA(const int k, Sums<1> &acc) {
            ImplicitPair &q = P[k];
            if (q.coupled || !(q.v_accept < INFINITY)) return;
            if (q.vstar + pair_approach(q, u) > q.v_accept) {
              q.pinned = 1;
              acc.v[0] += q.weight();
            }
          },
          bad);
      comm.sum(bad.v, 1);
      if (bad.v[0] == 0.0) break;
      if (attempt == 3) {
        st.guard_violations += static_cast<int>(bad.v[0] + 0.5);
        break;
      }
      // the split of every other pair stays (pinning changes no rate and no budget); the loads
      // are gathered again over every pair's incidence lists
      int *A = Exec::data(active);
      exec.for_each(
          npairs, SQUEEZE_LAMBDA(const int k) {
            if (P[k].pinned) P[k].coupled = 1;
            A[k] = k;
          });
      nactive = npairs;
      if (!Exec::in_order) build_incidence(false);
      pair_counts[1] += bad.v[0];
      collect_coupled();
    }
    st.pairs = pair_counts[0];    // of the last partition
    st.coupled_pairs = pair_counts[1];
    st.passes = passes;
    return st;
  }

  // The split. A pair whose damping the explicit step takes without overshoot is stepped as the
  // plain mode steps it: its force is F(V) at the speed V of the last drift (u on entry), and it
  // enters the coupled problem as a constant load (gext). With c_p its damping rate (below),
  // the explicit pairs E together have (a a^T <= 2 (e e^T)_i + 2 (e e^T)_j for a pair's a)
  //   lambda_max(M^-1 C_E) <= 2 max_i sum_{p in E at i} c_p / m_i
  // so each atom's explicit pairs may spend a budget B_i = m_i / (2 dt): then dt lambda_max <= 1,
  // the explicit update (1 - dt M^-1 C_E) has no growing or oscillating mode, and it composes
  // with the coupled backward-Euler step (M + dt C_coupled)^-1 M, a contraction in the
  // kinetic-energy norm, into a contraction. An atom spends its budget on its softest pairs: it
  // admits the pairs below the largest threshold B_i 2^-l (l < SPLIT_LEVELS) whose rates sum
  // to at most B_i; a pair is explicit where both atoms admit it (ghosts: their owner's sums,
  // by reverse and forward communication). The rate is the larger of the secant F / V (the
  // kinetic-energy bound) and the slope dF/dV (no overshoot about a quasi-static state), at
  // the last drift's speed and at v*'s: a pair at rest that the loads set moving is stiff for
  // n > 1, one that they stop for n < 1. The speed of the force is the last drift's, not v*'s:
  // F(V*) would bias every quasi-static pair, whose speed the loads hold, by dt / tau, where the
  // explicit and the backward-Euler step both keep it. Pairs the guard must hold (speed above
  // v_max) and pinned pairs are coupled. The unknowns stay every atom's; only the pair loops
  // shrink.
  static constexpr int SPLIT_LEVELS = 8;

  // the split, at u on entry (the last drift's speeds), with the pairs' counts
  void partition(const double *u, bool stiff_only)
  {
    ImplicitPair *P = pairs;
    Exec::fit(active, static_cast<std::size_t>(npairs));    // every entry set below
    int *A = Exec::data(active);
    Sums<2> counts;    // pairs and coupled pairs (weighted)
    if (!stiff_only) {
      exec.sum(
          npairs,
          SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
            P[k].coupled = 1;
            P[k].pinned = 0;
            A[k] = k;
            acc.v[0] += P[k].weight();
          },
          counts);
      comm.sum(counts.v, 1);
      pair_counts[0] = pair_counts[1] = counts.v[0];
      Exec::assign(gext, 3 * static_cast<std::size_t>(nall), 0.0);
      nactive = npairs;
      build_incidence(true);
      return;
    }
    // the pairs' speeds of the last drift and their rates, and the budget m / (2 dt) per atom
    // (INFINITY: no degree of freedom free)
    Exec::fit(pair_value, static_cast<std::size_t>(npairs));    // every entry set below
    Exec::assign(share, static_cast<std::size_t>(nall), 0.0);
    // in order: the pairs add into the level sums; else every entry is set by a gather
    if (Exec::in_order)
      Exec::assign(levels, SPLIT_LEVELS * static_cast<std::size_t>(nall), 0.0);
    else
      Exec::fit(levels, SPLIT_LEVELS * static_cast<std::size_t>(nall));
    double *Rt = Exec::data(pair_value), *Bu = Exec::data(share), *Lv = Exec::data(levels);
    const double *m = mdt;
    exec.for_each(
        npairs, SQUEEZE_LAMBDA(const int k) {
          ImplicitPair &q = P[k];
          q.coupled = 1;
          q.pinned = 0;
          A[k] = k;
          const double V = q.vstar + pair_approach(q, u);
          q.speed = V;
          Rt[k] = explicit_rate(q.law, rate_speed(q.law, V, q.vstar));
        });
    nactive = npairs;
    if (!Exec::in_order) build_incidence(false);
    exec.for_each(
        nlocal, SQUEEZE_LAMBDA(const int i) {
          const double mi = fmax_(fmax_(m[3 * i], m[3 * i + 1]), m[3 * i + 2]);
          Bu[i] = mi == 0.0 ? INFINITY : 0.5 * mi;
        });
    comm.forward(Bu, 1);
    // per atom and level: the sum of its pairs' rates at or below B 2^-l, in pair order
    if (Exec::in_order) {
      exec.for_each(
          npairs, SQUEEZE_LAMBDA(const int k) {
            const ImplicitPair &q = P[k];
            add_to_levels(Lv + SPLIT_LEVELS * q.i, Rt[k], Bu[q.i]);
            if (q.to_j) add_to_levels(Lv + SPLIT_LEVELS * q.j, Rt[k], Bu[q.j]);
          });
    } else {
      // every pair is active here, so the incidence lists' t is the pair index k
      const int *F = Exec::data(first), *I = Exec::data(incidence);
      exec.for_each(
          nall, SQUEEZE_LAMBDA(const int a) {
            double sum[SPLIT_LEVELS];
            for (int l = 0; l < SPLIT_LEVELS; l++) sum[l] = 0.0;
            for (int x = F[a]; x < F[a + 1]; x++) add_to_levels(sum, Rt[I[x] >> 1], Bu[a]);
            for (int l = 0; l < SPLIT_LEVELS; l++) Lv[SPLIT_LEVELS * a + l] = sum[l];
          });
    }
    comm.reverse(Lv, SPLIT_LEVELS);
    // each owned atom's threshold, the largest whose sum fits its budget (0: none), to its ghosts
    exec.for_each(
        nlocal, SQUEEZE_LAMBDA(const int i) {
          const double budget = Bu[i];
          double threshold = 0.0, level = budget;
          if (!(budget < INFINITY)) threshold = INFINITY;
          for (int l = 0; l < SPLIT_LEVELS && threshold == 0.0; l++, level *= 0.5)
            if (Lv[SPLIT_LEVELS * i + l] <= budget) threshold = level;
          Bu[i] = threshold;
        });
    comm.forward(Bu, 1);
    exec.sum(
        npairs,
        SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
          ImplicitPair &q = P[k];
          const double V = q.speed;
          const bool explicit_ok =
              Rt[k] <= Bu[q.i] && Rt[k] <= Bu[q.j] && !(V > q.v_max) && !(q.vstar > q.v_max);
          const double w = q.weight();
          acc.v[0] += w;
          if (explicit_ok) {
            q.coupled = 0;
            q.force = damper_force(q.law, V);
          } else {
            acc.v[1] += w;
          }
        },
        counts);
    comm.sum(counts.v, 2);
    pair_counts[0] = counts.v[0];
    pair_counts[1] = counts.v[1];
    collect_coupled();
  }

  // the explicit pairs' loads and the list of the coupled pairs, with their incidence lists and
  // CG's pair data
  void collect_coupled()
  {
    ImplicitPair *P = pairs;
    int *A = Exec::data(active);
    // their loads, -sum of their forces on each atom (+e on i, -e on j), as the gradient adds,
    // in pair order
    double *X;
    if (Exec::in_order) {
      Exec::assign(gext, 3 * static_cast<std::size_t>(nall), 0.0);
      X = Exec::data(gext);
      exec.for_each(
          npairs, SQUEEZE_LAMBDA(const int k) {
            const ImplicitPair &q = P[k];
            if (q.coupled) return;
            for (int c = 0; c < 3; c++) X[3 * q.i + c] += -q.force * q.e[c];
            if (q.to_j)
              for (int c = 0; c < 3; c++) X[3 * q.j + c] += q.force * q.e[c];
          });
    } else {
      // the incidence lists are every pair's here (t = k)
      const int *F = Exec::data(first), *I = Exec::data(incidence);
      Exec::fit(gext, 3 * static_cast<std::size_t>(nall));    // every entry set below
      X = Exec::data(gext);
      exec.for_each(
          nall, SQUEEZE_LAMBDA(const int a) {
            double sum[3] = {0.0, 0.0, 0.0};
            for (int x = F[a]; x < F[a + 1]; x++) {
              const ImplicitPair &q = P[I[x] >> 1];
              if (q.coupled) continue;
              const double w = (I[x] & 1) ? q.force : -q.force;
              for (int c = 0; c < 3; c++) sum[c] += w * q.e[c];
            }
            for (int c = 0; c < 3; c++) X[3 * a + c] = sum[c];
          });
    }
    comm.reverse(X, 3);
    nactive = exec.scan(
        npairs, SQUEEZE_LAMBDA(const int k, int &partial, const bool final) {
          if (!P[k].coupled) return;
          if (final) A[partial] = k;
          partial += 1;
        });
    // all coupled: the lists are those built for the split, without CG's pair data yet
    if (nactive < npairs || Exec::in_order)
      build_incidence(true);
    else
      pack_pair_data();
  }

  // a pair's rate c into an atom's level sums: levels l with c <= budget 2^-l (the first few,
  // since the thresholds fall), added as 0 to the others: a fixed count, unrolled
  static SQUEEZE_FUNCTION void add_to_levels(double *sum, double c, double budget)
  {
    double threshold = budget;
    for (int l = 0; l < SPLIT_LEVELS; l++, threshold *= 0.5) sum[l] += c <= threshold ? c : 0.0;
  }

  // a damper's rate for the explicit step at speed V: the larger of the secant F / V and the
  // slope dF/dV (n times the secant for n > 1; the slope at V = 0)
  static SQUEEZE_FUNCTION double explicit_rate(const DamperLaw &L, double V)
  {
    const double s = std::fabs(V);
    if (s < L.vreg) return L.lin;    // the linear law: secant = slope
    if (!(s > 0.0)) return damper_slope(L, V);
    // the larger of A s^n / s and n A s^n / s, with one power (as damper_force and damper_slope
    // round them)
    const double power = damper_pow(s, L.n);
    return L.n > 1.0 ? L.n * L.A * power / s : L.A * power / s;
  }
  static SQUEEZE_FUNCTION double fmax_(double a, double b) { return a > b ? a : b; }
  // of two speeds, the one with the larger explicit rate: the rate grows with |V| for n > 1 and
  // falls for n < 1 (through vreg too, where it is the linear law's slope), so one power serves
  static SQUEEZE_FUNCTION double rate_speed(const DamperLaw &L, double V1, double V2)
  {
    const double s1 = std::fabs(V1), s2 = std::fabs(V2);
    if (L.n > 1.0) return s1 > s2 ? s1 : s2;
    return s1 < s2 ? s1 : s2;
  }

  // the Newton iterations with guard rounds over the coupled pairs
  void solve_coupled(double *u, const ImplicitSettings &set, ImplicitStats &st)
  {
    const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
    // g, the CG vectors and the blocks are read only where a pass over the solve's atoms wrote
    // them (their ghosts: by the exchanges); p is zero outside them, since u moves along it
    Exec::fit(g, n3);
    Exec::assign(p, n3, 0.0);
    Exec::fit(pair_value, static_cast<std::size_t>(npairs));    // set by a line's first point
    find_coupled_atoms(u);
    // no pair coupled on any rank: every atom's u is -X dt / m, which solves Phi exactly
    if (pair_counts[1] == 0.0) {
      st.residual = 0.0;
      st.converged = true;
      st.guard_violations = 0;
      return;
    }
    // from here every exchange serves the coupled pairs' atoms alone: where they are a list,
    // only theirs travel (every other ghost's values are never read; p is zero there)
    if (!all_atoms) comm.restrict_to(Exec::data(atom_coupled));
    newton_rounds(u, set, st);
    comm.restrict_to(nullptr);
  }

  // Newton's iterations and the guard rounds from u
  void newton_rounds(double *u, const ImplicitSettings &set, ImplicitStats &st)
  {
    const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
    const int *A = Exec::data(active);
    // One pass for three things. The guess or zero (v = v*) for the coupled atoms, whichever has
    // the lower Phi. The speed scale of the scene: RMS over the pairs of the approach speeds that
    // v* and u give. Whether Phi is quadratic (every coupled damper linear, n = 1; the guard is
    // piecewise quadratic): the Newton system is Phi's own, and one CG solve to the tolerance
    // ends the solve, where inexact Newton steps (CG to sqrt of the residual) would each pay a
    // gradient and a line search more.
    bool quadratic = false;
    {
      ++passes;
      const ImplicitPair *P = pairs;
      const double *m = mdt, *X = Exec::data(gext);
      // Phi(guess), Phi(0), speeds^2 with the guess and with zero, speeds, nonlinear dampers
      Sums<6> sp;
      Sums<1> sd;
      exec.sum(
          nactive,
          SQUEEZE_LAMBDA(const int t, Sums<6> &acc) {
            const ImplicitPair &qq = P[A[t]];
            const double V = qq.vstar + pair_approach(qq, u), V0 = qq.vstar;
            const double F = damper_force(qq.law, V), F0 = damper_force(qq.law, V0);
            acc.v[0] +=
                qq.weight() * (damper_potential_from_force(qq.law, V, F) + guard_potential(qq, V));
            acc.v[1] += qq.weight() *
                (damper_potential_from_force(qq.law, V0, F0) + guard_potential(qq, V0));
            acc.v[2] += qq.weight() * (qq.vstar * qq.vstar + V * V);
            acc.v[3] += qq.weight() * (qq.vstar * qq.vstar + V0 * V0);
            acc.v[4] += 2.0 * qq.weight();
            if (qq.law.n != 1.0) acc.v[5] += 1.0;
          },
          sp);
      dofs_sum(
          SQUEEZE_LAMBDA(const int k, Sums<1> &acc) {
            if (m[k] != 0.0) acc.v[0] += (0.5 * m[k] * u[k] + X[k]) * u[k];
          },
          sd);
      sp.v[0] += sd.v[0];
      comm.sum(sp.v, 6);
      const bool zero = sp.v[1] < sp.v[0];
      if (zero)
        atoms_for_each(
            true, SQUEEZE_LAMBDA(const int a) {
              for (int c = 0; c < 3; c++) u[3 * a + c] = 0.0;
            });
      const double speeds2 = zero ? sp.v[3] : sp.v[2];
      speed_floor = sp.v[4] > 0.0 ? 1e-3 * std::sqrt(speeds2 / sp.v[4]) : 0.0;
      last_residual = 1.0;
      quadratic = sp.v[5] == 0.0;
    }
    for (int round = 0; round <= set.max_guard; ++round) {
      st.guard_rounds = round;
      bool done = false;
      for (int it = 0; it < set.max_newton; ++it) {
        st.residual = gradient(u);
        last_residual = st.residual;
        if (st.residual <= set.tol) {
          done = true;
          break;
        }
        ++st.newton;
        // CG to the Newton step's own accuracy (sqrt of the residual: superlinear convergence),
        // never below what the tolerance needs (half of it, relative to the residual now)
        const double needed = 0.5 * set.tol / st.residual;
        const double eta =
            std::fmin(0.1, quadratic ? needed : std::fmax(needed, std::sqrt(st.residual)));
        st.cg += newton_direction(eta, set.max_cg);
        double *pd = Exec::data(p);
        comm.forward(pd, 3);
        const double alpha = line_search(u);
        exec.for_each(
            static_cast<int>(n3), SQUEEZE_LAMBDA(const int k) { u[k] += alpha * pd[k]; });
      }
      if (!done) st.residual = gradient(u);
      st.converged = st.residual <= set.tol;
      // gap guard: raise the multipliers of the pairs that close too far; done when none does
      ImplicitPair *P = pairs;
      Sums<1> viol;
      exec.sum(
          nactive,
          SQUEEZE_LAMBDA(const int t, Sums<1> &acc) {
            const ImplicitPair &q = P[A[t]];
            if (q.v_max < INFINITY && q.speed > q.v_accept) acc.v[0] += 1.0;
          },
          viol);
      comm.sum(viol.v, 1);
      st.guard_violations = static_cast<int>(viol.v[0]);
      if (st.guard_violations == 0 || round == set.max_guard) break;
      exec.for_each(
          nactive, SQUEEZE_LAMBDA(const int t) {
            ImplicitPair &q = P[A[t]];
            if (q.v_max < INFINITY) q.lambda = guard_force(q, q.speed);
          });
    }
  }

  ImplicitPair *pairs;
  const int npairs, nlocal, nall;
  const double *mdt;
  Comm &comm;
  Exec exec;
  Vec &g, &p, &r, &z, &d, &q, &block;    // gradient, Newton step, CG vectors, blocks
  Vec &pair_value;    // per pair: its rate (the split); its speed's rate along a line (by t)
  Vec &share, &gext, &levels;    // the split: budgets, explicit pairs' loads, level sums
  // The coupled pairs' data that CG reads, packed in their order t (pair active[t]): the pair
  // loops of products stream it instead of striding through ImplicitPair, and the gathers read
  // 3 values per pair. hot[4 t ..]: e and the Newton slope; hot_atoms[2 t ..]: i and j;
  // pair_vec[3 t ..]: the pair's term of a product or of the gradient, times e.
  Vec &hot, &pair_vec;
  // per atom (owned and ghost): its coupled pairs, incidence[first[a] .. first[a + 1]), as 2 t
  // where it is pair active[t]'s i and 2 t + 1 where it is its j and the pair adds to j (to_j),
  // in pair order; active[0 .. nactive): the coupled pairs, whose loops these are
  IVec &first, &incidence, &cursor, &active, &hot_atoms;
  // The atoms of the coupled pairs, on any rank (flag per atom, owned and ghost): the loops over
  // atoms and degrees of freedom run over these, coupled_atoms[0 .. ncoupled_own) owned, then
  // [ncoupled_own .. ncoupled_all) ghosts. Every other atom's Phi terms are m u^2 / (2 dt) + X u
  // alone, so its u = -X dt / m, set once; near tau_min, where few pairs are coupled, the CG
  // passes then cost what their pairs cost, not what all atoms do.
  Vec &atom_coupled;
  IVec &coupled_atoms;
  int ncoupled_own = 0, ncoupled_all = 0;
  bool all_atoms = true;    // every atom takes part: the loops run over index ranges, not the list
  double uncoupled_sq = 0.0;             // sum of X^2 over the other atoms' free degrees of freedom
  double pair_counts[2] = {0.0, 0.0};    // pairs and coupled pairs, global (weighted)
  int nactive = 0;
  int passes = 0;

  // the incidence lists of the active pairs, and (with_pair_data) CG's packed pair data
  void build_incidence(bool with_pair_data)
  {
    Exec::assign(first, static_cast<std::size_t>(nall) + 1, 0);
    Exec::assign(incidence, 2 * static_cast<std::size_t>(nactive), 0);
    int *F = Exec::data(first), *I = Exec::data(incidence);
    const int *A = Exec::data(active);
    const ImplicitPair *P = pairs;
    const int n = nall;
    exec.for_each(
        nactive, SQUEEZE_LAMBDA(const int t) {
          const int k = A[t];
          Exec::fetch_add(F[P[k].i], 1);
          if (P[k].to_j) Exec::fetch_add(F[P[k].j], 1);
        });
    exec.scan(
        n, SQUEEZE_LAMBDA(const int a, int &partial, const bool final) {
          const int count = F[a];
          if (final) {
            F[a] = partial;
            if (a == n - 1) F[n] = partial + count;
          }
          partial += count;
        });
    // fill (C: entries so far per atom), then sort each list
    Exec::assign(cursor, static_cast<std::size_t>(nall), 0);
    int *C = Exec::data(cursor);
    exec.for_each(
        nactive, SQUEEZE_LAMBDA(const int t) {
          const int k = A[t];
          I[F[P[k].i] + Exec::fetch_add(C[P[k].i], 1)] = 2 * t;
          if (P[k].to_j) I[F[P[k].j] + Exec::fetch_add(C[P[k].j], 1)] = 2 * t + 1;
        });
    exec.for_each(
        n, SQUEEZE_LAMBDA(const int a) {
          // insertion sort: the gathers add in pair order (t follows k), whatever order the
          // fill ran in
          for (int x = F[a] + 1; x < F[a + 1]; x++) {
            const int e = I[x];
            int y = x - 1;
            while (y >= F[a] && I[y] > e) {
              I[y + 1] = I[y];
              --y;
            }
            I[y + 1] = e;
          }
        });
    if (with_pair_data) pack_pair_data();
  }
  void pack_pair_data()
  {
    const int *A = Exec::data(active);
    const ImplicitPair *P = pairs;
    Exec::assign(hot, 4 * static_cast<std::size_t>(nactive), 0.0);
    Exec::assign(hot_atoms, 2 * static_cast<std::size_t>(nactive), 0);
    Exec::assign(pair_vec, 3 * static_cast<std::size_t>(nactive), 0.0);
    double *H = Exec::data(hot);
    int *IJ = Exec::data(hot_atoms);
    exec.for_each(
        nactive, SQUEEZE_LAMBDA(const int t) {
          const ImplicitPair &q = P[A[t]];
          for (int c = 0; c < 3; c++) H[4 * t + c] = q.e[c];
          IJ[2 * t] = q.i;
          IJ[2 * t + 1] = q.j;
        });
  }
  // Loops over the solve's atoms, f(a): owned, or owned and ghost; sums over the owned ones; and
  // loops and sums over their degrees of freedom, f(k). Over all atoms they are the plain index
  // ranges, as contiguous (and vectorisable) as without the list.
  template <class F> void atoms_for_each(bool ghosts, const F &f)
  {
    if (all_atoms) return exec.for_each(ghosts ? nall : nlocal, f);
    const int *CA = Exec::data(coupled_atoms);
    exec.for_each(
        ghosts ? ncoupled_all : ncoupled_own, SQUEEZE_LAMBDA(const int h) { f(CA[h]); });
  }
  template <class S, class F> void atoms_sum(const F &f, S &s)
  {
    if (all_atoms) return exec.sum(nlocal, f, s);
    const int *CA = Exec::data(coupled_atoms);
    exec.sum(
        ncoupled_own, SQUEEZE_LAMBDA(const int h, S &acc) { f(CA[h], acc); }, s);
  }
  template <class F> void dofs_for_each(const F &f)
  {
    if (all_atoms) return exec.for_each(3 * nlocal, f);
    const int *CA = Exec::data(coupled_atoms);
    exec.for_each(
        ncoupled_own, SQUEEZE_LAMBDA(const int h) {
          const int k = 3 * CA[h];
          f(k);
          f(k + 1);
          f(k + 2);
        });
  }
  template <class S, class F> void dofs_sum(const F &f, S &s)
  {
    if (all_atoms) return exec.sum(3 * nlocal, f, s);
    const int *CA = Exec::data(coupled_atoms);
    exec.sum(
        ncoupled_own,
        SQUEEZE_LAMBDA(const int h, S &acc) {
          const int k = 3 * CA[h];
          f(k, acc);
          f(k + 1, acc);
          f(k + 2, acc);
        },
        s);
  }

  // the atoms of the coupled pairs, and every other atom's u; u's ghosts forwarded. Where most
  // pairs are coupled, nearly every atom is one of theirs, and the loops run over all atoms
  // (without the three communications that finding them costs).
  void find_coupled_atoms(double *u)
  {
    uncoupled_sq = 0.0;
    all_atoms = pair_counts[1] > 0.5 * pair_counts[0];
    if (all_atoms) {
      ncoupled_own = nlocal;
      ncoupled_all = nall;
      return;
    }
    Exec::assign(coupled_atoms, static_cast<std::size_t>(nall), 0);
    int *CA = Exec::data(coupled_atoms);
    Exec::assign(atom_coupled, static_cast<std::size_t>(nall), 0.0);
    double *Fl = Exec::data(atom_coupled);
    const int *F = Exec::data(first);
    // an atom's own lists, then its ghosts' on every rank (newton off: its owner holds all of
    // its pairs, also those with a ghost)
    exec.for_each(
        nall, SQUEEZE_LAMBDA(const int a) { Fl[a] = F[a + 1] > F[a] ? 1.0 : 0.0; });
    if (pair_counts[1] > 0.0) {    // (none coupled on any rank: every flag is 0 already)
      comm.reverse(Fl, 1);
      comm.forward(Fl, 1);
    }
    ncoupled_own = exec.scan(
        nlocal, SQUEEZE_LAMBDA(const int i, int &partial, const bool final) {
          if (!(Fl[i] > 0.0)) return;
          if (final) CA[partial] = i;
          partial += 1;
        });
    const int own = ncoupled_own, nl = nlocal;
    const int ghosts = exec.scan(
        nall - nlocal, SQUEEZE_LAMBDA(const int h, int &partial, const bool final) {
          if (!(Fl[nl + h] > 0.0)) return;
          if (final) CA[own + partial] = nl + h;
          partial += 1;
        });
    ncoupled_all = own + ghosts;
    const double *m = mdt, *X = Exec::data(gext);
    Sums<1> sq;
    exec.sum(
        nlocal,
        SQUEEZE_LAMBDA(const int i, Sums<1> &acc) {
          if (Fl[i] > 0.0) return;
          for (int c = 0; c < 3; c++) {
            const int k = 3 * i + c;
            if (m[k] == 0.0) continue;
            u[k] = -X[k] / m[k];
            acc.v[0] += X[k] * X[k];
          }
        },
        sq);
    comm.sum(sq.v, 1);
    uncoupled_sq = sq.v[0];
    comm.forward(u, 3);
  }

  double speed_floor = 0.0;      // n < 1: the Newton matrix takes dF/dV at no lower speed (times
  double last_residual = 1.0;    // the relative residual of the last iterate)

  // gradient of Phi at u into g (owned), pair speeds, forces and Newton slopes; the relative
  // residual |g| / (|m u / dt| + |sum of pair forces|) over the free degrees of freedom
  double gradient(const double *u)
  {
    ++passes;
    double *G = Exec::data(g);
    ImplicitPair *P = pairs;
    // n < 1: dF/dV = n F / V diverges at V = 0, and Newton's steps for a pair whose speed is
    // near zero flip its sign from one iterate to the next (sqrt-like), or get trapped there.
    // Far from the solution (relative residual above 1e-2), and for a pair whose speed changed
    // sign since the last iterate, the Newton matrix takes the secant slope F / V instead,
    // which is larger than dF/dV for n < 1 and never reverses a pair's speed in the model (a
    // Picard step); otherwise dF/dV (quadratic convergence). Both with a floor on the speed,
    // 1e-3 of the RMS approach speed of all pairs times the residual.
    const double floor_now = speed_floor * (last_residual < 1.0 ? last_residual : 1.0);
    const bool far = last_residual > 1e-1;
    const int *A = Exec::data(active);
    double *H = Exec::data(hot), *T = Exec::data(pair_vec);
    exec.for_each(
        nactive, SQUEEZE_LAMBDA(const int t) {
          ImplicitPair &q = P[A[t]];
          const double V = q.vstar + pair_approach(q, u);
          q.speed = V;
          q.force = damper_force(q.law, V) + guard_force(q, V);
          const double Vm = std::fabs(V) < floor_now ? floor_now : std::fabs(V);
          double slope;
          if (q.law.n < 1.0) {
            // the secant also for a pair whose speed changed sign since the last iterate
            const bool secant = far || !(V * q.last_speed > 0.0);
            slope = secant ? damper_force(q.law, Vm) / Vm : damper_slope(q.law, Vm);
          } else {
            slope = damper_slope(q.law, V);
          }
          q.last_speed = V;
          if (!(slope <= q.k_cap())) slope = q.k_cap();
          if (q.v_max < INFINITY && q.lambda + q.rho() * (V - q.v_max) > 0.0) slope += q.rho();
          H[4 * t + 3] = slope;
          for (int c = 0; c < 3; c++) T[3 * t + c] = q.force * q.e[c];
        });
    // -sum of the pair forces on each atom (+e on i, -e on j)
    const int *F = Exec::data(first), *I = Exec::data(incidence);
    atoms_for_each(
        true, SQUEEZE_LAMBDA(const int a) {
          double sum[3] = {0.0, 0.0, 0.0};
          for (int x = F[a]; x < F[a + 1]; x++) {
            const double *fe = T + 3 * (I[x] >> 1);
            if (I[x] & 1)
              for (int c = 0; c < 3; c++) sum[c] += fe[c];
            else
              for (int c = 0; c < 3; c++) sum[c] -= fe[c];
          }
          for (int c = 0; c < 3; c++) G[3 * a + c] = sum[c];
        });
    comm.reverse(G, 3);
    const double *m = mdt, *X = Exec::data(gext);
    Sums<3> norms;    // |g|^2, |m u / dt|^2, |pair forces|^2
    dofs_sum(
        SQUEEZE_LAMBDA(const int k, Sums<3> &acc) {
          if (m[k] == 0.0) {
            G[k] = 0.0;
            return;
          }
          const double inertia = m[k] * u[k];
          const double pair_forces = G[k] + X[k];
          acc.v[1] += inertia * inertia;
          acc.v[2] += pair_forces * pair_forces;
          G[k] = pair_forces + inertia;
          acc.v[0] += G[k] * G[k];
        },
        norms);
    comm.sum(norms.v, 3);
    // the other atoms: g = 0, m u / dt = -X, pair forces X
    norms.v[1] += uncoupled_sq;
    norms.v[2] += uncoupled_sq;
    if (norms.v[0] == 0.0) return 0.0;
    return std::sqrt(norms.v[0]) / (std::sqrt(norms.v[1]) + std::sqrt(norms.v[2]));
  }

  // out = H w over the owned atoms (w needs its ghosts); returns w . out (global)
  double product(const double *w, double *out)
  {
    ++passes;
    const double *m = mdt, *H = Exec::data(hot);
    const int *IJ = Exec::data(hot_atoms);
    double *T = Exec::data(pair_vec);
    exec.for_each(
        nactive, SQUEEZE_LAMBDA(const int t) {
          const double *e = H + 4 * t;
          const double *wi = w + 3 * IJ[2 * t], *wj = w + 3 * IJ[2 * t + 1];
          const double approach =
              -((wi[0] - wj[0]) * e[0] + (wi[1] - wj[1]) * e[1] + (wi[2] - wj[2]) * e[2]);
          const double S = -e[3] * approach;    // slope * (w_i - w_j) . e
          for (int c = 0; c < 3; c++) T[3 * t + c] = S * e[c];
        });
    const int *F = Exec::data(first), *I = Exec::data(incidence);
    atoms_for_each(
        true, SQUEEZE_LAMBDA(const int a) {
          double sum[3] = {0.0, 0.0, 0.0};
          for (int x = F[a]; x < F[a + 1]; x++) {
            const double *se = T + 3 * (I[x] >> 1);
            if (I[x] & 1)
              for (int c = 0; c < 3; c++) sum[c] -= se[c];
            else
              for (int c = 0; c < 3; c++) sum[c] += se[c];
          }
          for (int c = 0; c < 3; c++) out[3 * a + c] = sum[c];
        });
    comm.reverse(out, 3);
    Sums<1> dot;
    dofs_sum(
        SQUEEZE_LAMBDA(const int k, Sums<1> &acc) {
          out[k] = m[k] == 0.0 ? 0.0 : out[k] + m[k] * w[k];
          acc.v[0] += w[k] * out[k];
        },
        dot);
    comm.sum(dot.v, 1);
    return dot.v[0];
  }

  // 3x3 blocks of H per owned atom, inverted (held rows and columns: identity)
  void build_preconditioner()
  {
    Exec::fit(block, 6 * static_cast<std::size_t>(nall));
    double *Bl = Exec::data(block);
    const double *H = Exec::data(hot);
    const int *F = Exec::data(first), *I = Exec::data(incidence);
    atoms_for_each(
        true, SQUEEZE_LAMBDA(const int a) {
          double sum[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
          for (int x = F[a]; x < F[a + 1]; x++) {
            const double *e = H + 4 * (I[x] >> 1);
            const double b[6] = {e[0] * e[0], e[1] * e[1], e[2] * e[2],
                                 e[0] * e[1], e[0] * e[2], e[1] * e[2]};
            for (int c = 0; c < 6; c++) sum[c] += e[3] * b[c];
          }
          for (int c = 0; c < 6; c++) Bl[6 * a + c] = sum[c];
        });
    comm.reverse(Bl, 6);
    const double *m = mdt;
    atoms_for_each(
        false, SQUEEZE_LAMBDA(const int i) { invert_block(Bl + 6 * i, m + 3 * i); });
  }

  // one atom's block B (xx yy zz xy xz yz) plus its masses w, replaced by its inverse
  static SQUEEZE_FUNCTION void invert_block(double *B, const double *w)
  {
    // full symmetric matrix, held rows/columns replaced by the identity
    double M[3][3] = {{B[0], B[3], B[4]}, {B[3], B[1], B[5]}, {B[4], B[5], B[2]}};
    for (int a = 0; a < 3; a++) {
      if (w[a] == 0.0) {
        for (int b2 = 0; b2 < 3; b2++) M[a][b2] = M[b2][a] = 0.0;
        M[a][a] = 1.0;
      } else {
        M[a][a] += w[a];
      }
    }
    // inverse of the SPD 3x3 by cofactors
    const double c00 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
    const double c01 = M[1][2] * M[2][0] - M[1][0] * M[2][2];
    const double c02 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
    const double det = M[0][0] * c00 + M[0][1] * c01 + M[0][2] * c02;
    const double inv = 1.0 / det;
    B[0] = c00 * inv;
    B[1] = (M[0][0] * M[2][2] - M[0][2] * M[2][0]) * inv;
    B[2] = (M[0][0] * M[1][1] - M[0][1] * M[1][0]) * inv;
    B[3] = c01 * inv;                                        // (1,0) = (0,1)
    B[4] = c02 * inv;                                        // (2,0)
    B[5] = (M[0][2] * M[1][0] - M[0][0] * M[1][2]) * inv;    // (2,1)
    if (!(det > 0.0) || !std::isfinite(inv)) {
      // degenerate (should not happen: the mass term is positive): plain Jacobi
      B[3] = B[4] = B[5] = 0.0;
      for (int a = 0; a < 3; a++) B[a] = 1.0 / M[a][a];
    }
  }

  // out = B^-1 in with the inverted blocks, held components 0; returns the sums in.out, in.in.
  // With x: first the CG step x += alpha dx, in -= alpha din, in the same pass over the atoms.
  Sums<2> precondition(double *in, double *out, double alpha = 0.0, double *x = nullptr,
                       const double *dx = nullptr, const double *din = nullptr)
  {
    const double *Bl = Exec::data(block), *m = mdt;
    const bool step = x != nullptr;
    Sums<2> s;
    atoms_sum(
        SQUEEZE_LAMBDA(const int i, Sums<2> &acc) {
          const double *B = Bl + 6 * i;
          double *a = in + 3 * i;
          if (step)
            for (int c = 0; c < 3; c++) {
              x[3 * i + c] += alpha * dx[3 * i + c];
              a[c] -= alpha * din[3 * i + c];
            }
          double *o = out + 3 * i;
          o[0] = B[0] * a[0] + B[3] * a[1] + B[4] * a[2];
          o[1] = B[3] * a[0] + B[1] * a[1] + B[5] * a[2];
          o[2] = B[4] * a[0] + B[5] * a[1] + B[2] * a[2];
          for (int c = 0; c < 3; c++) {
            if (m[3 * i + c] == 0.0) o[c] = 0.0;
            acc.v[0] += a[c] * o[c];
            acc.v[1] += a[c] * a[c];
          }
        },
        s);
    comm.sum(s.v, 2);
    return s;
  }

  // p = -H^-1 g by preconditioned CG to relative residual eta; returns the iterations
  int newton_direction(double eta, int max_cg)
  {
    const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
    build_preconditioner();
    Exec::fit(r, n3);
    Exec::fit(z, n3);
    Exec::fit(d, n3);
    Exec::fit(q, n3);
    Exec::assign(p, n3, 0.0);
    double *R = Exec::data(r), *Z = Exec::data(z), *D = Exec::data(d), *Q = Exec::data(q),
           *Pv = Exec::data(p);
    const double *G = Exec::data(g);
    dofs_for_each(SQUEEZE_LAMBDA(const int k) { R[k] = -G[k]; });
    Sums<2> s = precondition(R, Z);
    double rz = s.v[0];
    const double r0 = std::sqrt(s.v[1]);
    if (r0 == 0.0) return 0;
    dofs_for_each(SQUEEZE_LAMBDA(const int k) { D[k] = Z[k]; });
    int it = 0;
    while (it < max_cg) {
      ++it;
      comm.forward(D, 3);
      const double dq = product(D, Q);
      if (!(dq > 0.0)) break;
      const double alpha = rz / dq;
      s = precondition(R, Z, alpha, Pv, D, Q);
      if (std::sqrt(s.v[1]) <= eta * r0) break;
      const double beta = s.v[0] / rz;
      rz = s.v[0];
      dofs_for_each(SQUEEZE_LAMBDA(const int k) { D[k] = Z[k] + beta * D[k]; });
    }
    return it;
  }

  // Phi(u + alpha w) and its derivative in alpha (u, w with ghosts). The pairs' speeds at u are
  // those gradient(u) left; their rates along w are computed by the first call of a line
  // (fresh) and kept for its other points.
  void line_values(const double *u, const double *w, double alpha, double &phi, double &dphi,
                   bool fresh = false)
  {
    ++passes;
    const ImplicitPair *P = pairs;
    const double *m = mdt, *X = Exec::data(gext);
    const int *A = Exec::data(active);
    double *L = Exec::data(pair_value);
    Sums<2> sp, sd;
    exec.sum(
        nactive,
        SQUEEZE_LAMBDA(const int t, Sums<2> &acc) {
          const ImplicitPair &qq = P[A[t]];
          if (fresh) L[t] = pair_approach(qq, w);
          const double dV = L[t];
          const double V = qq.speed + alpha * dV;
          const double F = damper_force(qq.law, V);
          acc.v[0] +=
              qq.weight() * (damper_potential_from_force(qq.law, V, F) + guard_potential(qq, V));
          acc.v[1] += qq.weight() * (F + guard_force(qq, V)) * dV;
        },
        sp);
    dofs_sum(
        SQUEEZE_LAMBDA(const int k, Sums<2> &acc) {
          if (m[k] == 0.0) return;
          const double uk = u[k] + alpha * w[k];
          acc.v[0] += (0.5 * m[k] * uk + X[k]) * uk;    // with the explicit pairs' loads
          acc.v[1] += (m[k] * uk + X[k]) * w[k];
        },
        sd);
    double s[2] = {sp.v[0] + sd.v[0], sp.v[1] + sd.v[1]};
    comm.sum(s, 2);
    phi = s[0];
    dphi = s[1];
  }

  // step length along p. Phi is convex along the line, so its derivative tells on which side of
  // the minimum a point lies. The Newton step is taken where Phi is still descending there
  // (then Phi fell) or falls enough (Armijo); where it is still descending, the step is also
  // stretched (x4) while it descends: the Newton matrix overestimates dF/dV of a pair whose
  // speed crosses zero for n < 1, and its steps are then short. Where the Newton step passed the
  // minimum, secant steps on dPhi/dalpha go back. The derivative, a sum without cancellation,
  // still decides where rounding hides Phi's decrease near the solution.
  double line_search(const double *u)
  {
    // the slope at 0 is grad Phi . p (g is the gradient at u); Phi(u) only where Armijo needs it
    const double *G = Exec::data(g), *Pv = Exec::data(p);
    Sums<1> s0;
    dofs_sum(
        SQUEEZE_LAMBDA(const int k, Sums<1> &acc) { acc.v[0] += G[k] * Pv[k]; }, s0);
    comm.sum(s0.v, 1);
    const double d0 = s0.v[0];
    if (!(d0 < 0.0)) return 0.0;
    double alpha = 1.0, phi, dphi;
    line_values(u, Pv, alpha, phi, dphi, true);
    // the full step, where it reaches close to the minimum along the line (|dPhi| at most 0.1 of
    // its start: the strong Wolfe condition; Phi fell, since it still descends there). CG's
    // step on a quadratic Phi ends at the minimum, and stretching it would cost two passes more.
    if (dphi < 0.0 && dphi >= 0.1 * d0) return alpha;
    if (dphi < 0.0) {
      double lo = alpha, dlo = dphi;
      for (int k = 0; k < 12 && dphi < 0.0; ++k) {
        lo = alpha;
        dlo = dphi;
        alpha *= 4.0;
        line_values(u, Pv, alpha, phi, dphi);
      }
      if (dphi < 0.0) return alpha;
      const double next = lo + (alpha - lo) * dlo / (dlo - dphi);    // secant root in (lo, alpha)
      line_values(u, Pv, next, phi, dphi);
      return dphi <= 0.0 ? next : lo;
    }
    double phi0, slope0;
    line_values(u, Pv, 0.0, phi0, slope0);
    for (int k = 0; k < 60; ++k) {
      if (dphi <= 0.0 || phi <= phi0 + 1e-4 * alpha * d0) return alpha;
      double next = alpha * d0 / (d0 - dphi);    // root of the secant of dPhi on [0, alpha]
      if (!(next > 0.05 * alpha)) next = 0.05 * alpha;
      if (!(next < 0.95 * alpha)) next = 0.95 * alpha;
      alpha = next;
      line_values(u, Pv, alpha, phi, dphi);
    }
    return 0.0;
  }
};

}    // namespace squeeze

#endif
