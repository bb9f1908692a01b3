/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the coupled implicit lubrication step of `stable yes`.
   SPDX-License-Identifier: GPL-2.0-or-later

   Header-only and free of LAMMPS, like squeeze_core.h; the pair style supplies the pairs, the
   masses and the communication (Comm below), the core tests a serial Comm. The pairs' dampers
   and the gap guard: squeeze_damper.h; the split: squeeze_implicit_split.h; Newton and the line
   search: squeeze_implicit_newton.h; the Newton systems' preconditioned CG:
   squeeze_implicit_cg.h; the serial loops: squeeze_exec.h.

   Step. With every force but lubrication known, v* is the velocity of the next drift that those
   forces alone give (velocity Verlet: v* = v(n-1/2) + dt f_other / m). Geometry is frozen at the
   step's positions: pair p = (i, j) has the unit normal e = (x_i - x_j) / r and the approach
   speed V = -(v_i - v_j) . e. The new velocities v = v* + u solve one backward-Euler step of
   m dv/dt = f_other + sum_p F_p(V_p) (+e on i, -e on j), i.e. they minimise the convex
     Phi(u) = sum_dof (m / dt) u^2 / 2 + sum_p D_p(V_p(u)),   D_p' = F_p,                  (1)
   D_p = A |V|^(n+1) / (n+1) (the linear law, A vreg^(n-1) V^2 / 2, below vreg). Phi is strictly
   convex (the mass term), so the minimum is unique, and it is found by Newton's method with a
   line search (Phi is C^1; its Hessian is capped where dF/dV = n F / V diverges as V -> 0 for
   n < 1 without vreg) and preconditioned conjugate gradients for the Newton systems (symmetric
   3x3-block Gauss-Seidel where the loops run in order, block Jacobi in parallel), matrix-free:
   every product or sweep is a loop over the pairs.
   The lubrication force of pair p is then F_p(V_p(v)): with it the integrator's next drift is v.

   Properties (exact at the solution, to the solver tolerance in practice):
   - kinetic energy: KE(v) - KE(v*) = -dt sum_p F_p V_p - sum m |u|^2 / 2 <= 0, since F V >= 0:
     lubrication never raises the kinetic energy over what the other forces give;
   - momentum: every pair's force acts with opposite signs on its two atoms;
   - a held degree of freedom (infinite mass: no integrator moves the atom, or a fix sets its
     force) is not an unknown: u = 0 there.
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_H
#define SQUEEZE_IMPLICIT_H

#include "squeeze_damper.h"
#include "squeeze_exec.h"

#include <cmath>
#include <vector>

namespace squeeze {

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
      atom_coupled, block_raw, sweep_vec, ghost_terms;
  typename Exec::IVec first, incidence, cursor, active, hot_atoms, coupled_atoms, cross,
      sweep_first, sweep_list, sweep_order, sweep_rank;
};

template <class Exec, class Comm> class ImplicitSolver {
 public:
  using Vec = typename Exec::Vec;
  using IVec = typename Exec::IVec;

  ImplicitSolver(ImplicitPair *pairs_, int npairs_, int nlocal_, int nall_, const double *mdt_,
                 Comm &comm_, ImplicitWorkspace<typename Exec::Storage> &work,
                 const Exec &exec_ = Exec()) :
      pairs(pairs_),
      npairs(npairs_), nlocal(nlocal_), nall(nall_), mdt(mdt_), comm(comm_), exec(exec_), g(work.g),
      p(work.p), r(work.r), z(work.z), d(work.d), q(work.q), block(work.block),
      pair_value(work.pair_value), share(work.share), gext(work.gext), levels(work.levels),
      hot(work.hot), pair_vec(work.pair_vec), first(work.first), incidence(work.incidence),
      cursor(work.cursor), active(work.active), hot_atoms(work.hot_atoms),
      atom_coupled(work.atom_coupled), coupled_atoms(work.coupled_atoms), block_raw(work.block_raw),
      sweep_vec(work.sweep_vec), ghost_terms(work.ghost_terms), cross(work.cross),
      sweep_first(work.sweep_first), sweep_list(work.sweep_list), sweep_order(work.sweep_order),
      sweep_rank(work.sweep_rank)
  {
  }

  // start (owned atoms, or nullptr): where Newton starts instead of u's last drift, which the
  // split still takes for the explicit pairs' speeds
  ImplicitStats solve(double *u, const ImplicitSettings &set, const double *start = nullptr)
  {
    ImplicitStats st;
    const double *m = mdt;
    exec.for_each(
        3 * nlocal, SQUEEZE_LAMBDA(const int k) {
          if (m[k] == 0.0) u[k] = 0.0;
        });
    comm.forward(u, 3);
    partition(u, set.stiff_only);
    if (start) {
      exec.for_each(
          3 * nlocal, SQUEEZE_LAMBDA(const int k) { u[k] = m[k] == 0.0 ? 0.0 : start[k]; });
      comm.forward(u, 3);
    }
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

  // the split of the pairs into explicit and coupled ones (squeeze_implicit_split.h)
  void partition(const double *u, bool stiff_only);
  void collect_coupled();
  void build_incidence(bool with_pair_data);
  void pack_pair_data();
  void find_coupled_atoms(double *u);

  // Newton, PCG and the line search over the coupled pairs (squeeze_implicit_newton.h,
  // squeeze_implicit_cg.h)
  void solve_coupled(double *u, const ImplicitSettings &set, ImplicitStats &st);
  void newton_rounds(double *u, const ImplicitSettings &set, ImplicitStats &st);
  struct GradientAt {
    double residual, phi, slope;    // the relative residual, Phi, g . w (gradient's w)
  };
  // what the first gradient of a solve also sums: Phi(0)'s pair terms, the nonlinear dampers
  struct StartTerms {
    double phi_zero = 0.0, nonlinear = 0.0;
  };
  GradientAt gradient(const double *u, const double *w = nullptr, StartTerms *start = nullptr);
  GradientAt newton_step(double *u, const GradientAt &at);
  void move_along_p(double *u, double by);
  double product(const double *w, double *out);
  void build_preconditioner();
  void fit_cg_vectors();
  Sums<2> precondition(double *in, double *out, double alpha = 0.0, double *x = nullptr,
                       const double *dx = nullptr, const double *din = nullptr);
  int newton_direction(double eta, int max_cg);
  int newton_direction_sgs(double eta, int max_cg);
  void build_sweep_lists();
  void sweep_lower(const double *in, const double *add, double *out);
  void sweep_upper(const double *in, double *out, double *upper);
  void cross_product(double *w, double *out);
  double scale_by_blocks(const double *in, double *out);
  void line_values(const double *u, const double *w, double alpha, double &phi, double &dphi,
                   bool fresh = false);
  double line_search(const double *u, double phi0, double d0, double phi, double dphi);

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
  // The symmetric Gauss-Seidel preconditioner (in_order only): the blocks of H themselves, the
  // sweep's vector, the terms of the pairs with a ghost (which the sweeps leave out: the block
  // Jacobi part between ranks), and those pairs (t)
  Vec &block_raw, &sweep_vec, &ghost_terms;
  IVec &cross, &sweep_first, &sweep_list, &sweep_order, &sweep_rank;
  int ncross = 0;
  bool any_cross = false, sweep_lists_ready = false;
  int ncoupled_own = 0, ncoupled_all = 0;
  bool all_atoms = true;    // every atom takes part: the loops run over index ranges, not the list
  double uncoupled_sq = 0.0;             // sum of X^2 over the other atoms' free degrees of freedom
  double pair_counts[2] = {0.0, 0.0};    // pairs and coupled pairs, global (weighted)
  int nactive = 0;
  int passes = 0;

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

  // 1e-3 of the RMS approach speed (the split's sums: squares, number)
  void set_speed_floor(const Sums<2> &speeds)
  {
    speed_floor = speeds.v[1] > 0.0 ? 1e-3 * std::sqrt(speeds.v[0] / speeds.v[1]) : 0.0;
  }
  double speed_floor = 0.0;      // n < 1: the Newton matrix takes dF/dV at no lower speed (times
  double last_residual = 1.0;    // the relative residual of the last iterate)
};

}    // namespace squeeze

#include "squeeze_implicit_split.h"
#include "squeeze_implicit_cg.h"
#include "squeeze_implicit_newton.h"

#endif
