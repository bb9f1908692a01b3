/* -*- c++ -*- ----------------------------------------------------------
   squeeze-powerlaw: the stable mode's linear solver: the Newton systems H p = -g by conjugate
   gradients, preconditioned with symmetric 3x3-block Gauss-Seidel where the loops run in order
   and with 3x3-block Jacobi in parallel; the products, blocks and sweeps they take.
   SPDX-License-Identifier: GPL-2.0-or-later

   Included by squeeze_implicit.h (the definitions of ImplicitSolver's CG members).
------------------------------------------------------------------------- */

#ifndef SQUEEZE_IMPLICIT_CG_H
#define SQUEEZE_IMPLICIT_CG_H

namespace squeeze {

// one atom's block B (xx yy zz xy xz yz) plus its masses w, held rows and columns replaced by
// the identity, as a full matrix
SQUEEZE_FUNCTION void mass_block(const double *B, const double *w, double M[3][3])
{
  const double F[3][3] = {{B[0], B[3], B[4]}, {B[3], B[1], B[5]}, {B[4], B[5], B[2]}};
  for (int a = 0; a < 3; a++)
    for (int b2 = 0; b2 < 3; b2++)
      M[a][b2] = (w[a] == 0.0 || w[b2] == 0.0) ? (a == b2 ? 1.0 : 0.0) : F[a][b2];
  for (int a = 0; a < 3; a++)
    if (w[a] != 0.0) M[a][a] += w[a];
}

// a symmetric block's (xx yy zz xy xz yz) rows and columns of the held components set to 0
SQUEEZE_FUNCTION void zero_held(double *B, const double *w)
{
  for (int a = 0; a < 3; a++)
    if (w[a] == 0.0) B[a] = 0.0;
  if (w[0] == 0.0 || w[1] == 0.0) B[3] = 0.0;
  if (w[0] == 0.0 || w[2] == 0.0) B[4] = 0.0;
  if (w[1] == 0.0 || w[2] == 0.0) B[5] = 0.0;
}

// the same block replaced by its inverse
SQUEEZE_FUNCTION void invert_block(double *B, const double *w)
{
  double M[3][3];
  mass_block(B, w, M);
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
  // a held component's row and column 0: B maps onto the free components only
  zero_held(B, w);
}

// out = H w over the owned atoms (w needs its ghosts); returns w . out (global)
template <class Exec, class Comm>
inline double ImplicitSolver<Exec, Comm>::product(const double *w, double *out)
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

// 3x3 blocks of H per owned atom, inverted (held rows and columns: 0); in order also the
// blocks themselves (symmetric Gauss-Seidel). A pair of an atom with its own image adds
// nothing to H (its two ends move together) and nothing to the block.
template <class Exec, class Comm> inline void ImplicitSolver<Exec, Comm>::build_preconditioner()
{
  Exec::fit(block, 6 * static_cast<std::size_t>(nall));
  double *Bl = Exec::data(block);
  const double *H = Exec::data(hot);
  const int *F = Exec::data(first), *I = Exec::data(incidence), *IJ = Exec::data(hot_atoms);
  atoms_for_each(
      true, SQUEEZE_LAMBDA(const int a) {
        double sum[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        for (int x = F[a]; x < F[a + 1]; x++) {
          if (IJ[I[x] ^ 1] == a) continue;
          const double *e = H + 4 * (I[x] >> 1);
          const double b[6] = {e[0] * e[0], e[1] * e[1], e[2] * e[2],
                               e[0] * e[1], e[0] * e[2], e[1] * e[2]};
          for (int c = 0; c < 6; c++) sum[c] += e[3] * b[c];
        }
        for (int c = 0; c < 6; c++) Bl[6 * a + c] = sum[c];
      });
  comm.reverse(Bl, 6);
  const double *m = mdt;
  const bool raw = Exec::in_order;
  if (raw) Exec::fit(block_raw, 6 * static_cast<std::size_t>(nlocal));
  double *Br = raw ? Exec::data(block_raw) : nullptr;
  atoms_for_each(
      false, SQUEEZE_LAMBDA(const int i) {
        if (raw) {
          double M[3][3];
          mass_block(Bl + 6 * i, m + 3 * i, M);
          const double sym[6] = {M[0][0], M[1][1], M[2][2], M[0][1], M[0][2], M[1][2]};
          for (int c = 0; c < 6; c++) Br[6 * i + c] = sym[c];
          zero_held(Br + 6 * i, m + 3 * i);
        }
        invert_block(Bl + 6 * i, m + 3 * i);
      });
}

// CG's vectors for the owned and ghost atoms, and the direction p = 0
template <class Exec, class Comm> inline void ImplicitSolver<Exec, Comm>::fit_cg_vectors()
{
  const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
  Exec::fit(r, n3);
  Exec::fit(z, n3);
  Exec::fit(d, n3);
  Exec::fit(q, n3);
  Exec::assign(p, n3, 0.0);
}

// a . b of one atom's three components. A sum over the atoms adds one term per atom: a chain of
// one addition's latency per atom (per component, the sums of CG's dot products waited three)
SQUEEZE_FUNCTION double dot3(const double *a, const double *b)
{
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

// o = B a for a symmetric block B (xx yy zz xy xz yz)
SQUEEZE_FUNCTION void block_times(const double *B, const double *a, double *o)
{
  o[0] = B[0] * a[0] + B[3] * a[1] + B[4] * a[2];
  o[1] = B[3] * a[0] + B[1] * a[1] + B[5] * a[2];
  o[2] = B[4] * a[0] + B[5] * a[1] + B[2] * a[2];
}

// Symmetric Gauss-Seidel over this rank's atoms of the solve, in the sweep order below, with
// H = L + D + U + E: D its 3x3 blocks, L and U its blocks between two of this rank's atoms
// (U = L^T), E those of the pairs with a ghost (block Jacobi between ranks). An off-diagonal
// block of pair t is -s e e^T (s its Newton slope); held components are 0 (the inverted blocks
// have no rows or columns for them). The sweeps run in order: in_order policies only (the
// Kokkos policy keeps block Jacobi).
//
// The sweeps' order and lists. The order: this rank's atoms of the solve by colour, then
// index, a colour being the first that none of an atom's neighbours before it took (greedy):
// atoms of one colour share no pair, so a sweep never waits for the atom it has just written
// (in index order, neighbours follow each other, and each atom waited for the last). Per atom
// in that order (h), its entries of the pairs to atoms before and after it on this rank:
// sweep_list[sweep_first[2 h] .. sweep_first[2 h + 1]) and [.. sweep_first[2 h + 2]), as
// (other atom, t). Once per solve (the pairs stay, their slopes change); also the pairs with a
// ghost, whose blocks are E's.
template <class Exec, class Comm> inline void ImplicitSolver<Exec, Comm>::build_sweep_lists()
{
  const int *F = Exec::data(first), *I = Exec::data(incidence), *IJ = Exec::data(hot_atoms),
            *CA = Exec::data(coupled_atoms);
  const int n = all_atoms ? nlocal : ncoupled_own;
  Exec::assign(sweep_rank, static_cast<std::size_t>(nlocal), -1);
  Exec::fit(sweep_order, static_cast<std::size_t>(n));
  int *rank = Exec::data(sweep_rank), *order = Exec::data(sweep_order);
  // the colours (in rank for now) and the atoms per colour
  int count[64] = {0};
  for (int h = 0; h < n; h++) {
    const int a = all_atoms ? h : CA[h];
    unsigned long long taken = 0;
    for (int x = F[a]; x < F[a + 1]; x++) {
      const int b = IJ[I[x] ^ 1];
      if (b < nlocal && rank[b] >= 0) taken |= 1ull << rank[b];
    }
    int colour = 0;
    while (colour < 63 && ((taken >> colour) & 1ull)) ++colour;    // (64: shared, still valid)
    rank[a] = colour;
    ++count[colour];
  }
  for (int c = 0, start = 0; c < 64; c++) {
    const int atoms = count[c];
    count[c] = start;
    start += atoms;
  }
  for (int h = 0; h < n; h++) {
    const int a = all_atoms ? h : CA[h];
    order[count[rank[a]]++] = a;
  }
  for (int h = 0; h < n; h++) rank[order[h]] = h;
  Exec::assign(sweep_first, 2 * static_cast<std::size_t>(n) + 1, 0);
  int *SF = Exec::data(sweep_first);
  int entries = 0;
  for (int h = 0; h < n; h++) {
    const int a = order[h];
    SF[2 * h] = entries;
    int before = 0;
    for (int x = F[a]; x < F[a + 1]; x++) {
      const int b = IJ[I[x] ^ 1];
      if (b == a || b >= nlocal) continue;
      before += rank[b] < h;
      ++entries;
    }
    SF[2 * h + 1] = SF[2 * h] + before;
  }
  SF[2 * n] = entries;
  Exec::fit(sweep_list, 2 * static_cast<std::size_t>(entries));
  int *SL = Exec::data(sweep_list);
  for (int h = 0; h < n; h++) {
    const int a = order[h];
    int lo = SF[2 * h], up = SF[2 * h + 1];
    for (int x = F[a]; x < F[a + 1]; x++) {
      const int b = IJ[I[x] ^ 1];
      if (b == a || b >= nlocal) continue;
      int &at = rank[b] < h ? lo : up;
      SL[2 * at] = b;
      SL[2 * at + 1] = I[x] >> 1;
      ++at;
    }
  }
  Exec::fit(cross, static_cast<std::size_t>(nactive));
  int *X = Exec::data(cross);
  ncross = 0;
  for (int t = 0; t < nactive; t++)
    if (IJ[2 * t] >= nlocal || IJ[2 * t + 1] >= nlocal) X[ncross++] = t;
  double ghost_pairs = ncross;
  comm.sum(&ghost_pairs, 1);
  any_cross = ghost_pairs > 0.0;
  sweep_lists_ready = true;
}

// out = (D + L)^-1 (in + add) (add may be null), forward in the sweep order; out may be in
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::sweep_lower(const double *in, const double *add,
                                                    double *out)
{
  const double *Bl = Exec::data(block), *H = Exec::data(hot);
  const int *SF = Exec::data(sweep_first), *SL = Exec::data(sweep_list),
            *order = Exec::data(sweep_order);
  exec.for_each(
      all_atoms ? nlocal : ncoupled_own, SQUEEZE_LAMBDA(const int h) {
        const int a = order[h];
        double acc[3];
        for (int c = 0; c < 3; c++) acc[c] = in[3 * a + c] + (add ? add[3 * a + c] : 0.0);
        for (int x = SF[2 * h]; x < SF[2 * h + 1]; x++) {
          const double *e = H + 4 * SL[2 * x + 1], *ob = out + 3 * SL[2 * x];
          const double w = e[3] * (e[0] * ob[0] + e[1] * ob[1] + e[2] * ob[2]);
          for (int c = 0; c < 3; c++) acc[c] += w * e[c];
        }
        block_times(Bl + 6 * a, acc, out + 3 * a);
      });
}

// out = (D + U)^-1 in, backward in the sweep order (out may be in); upper = U out where not null
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::sweep_upper(const double *in, double *out, double *upper)
{
  const double *Bl = Exec::data(block), *H = Exec::data(hot);
  const int *SF = Exec::data(sweep_first), *SL = Exec::data(sweep_list),
            *order = Exec::data(sweep_order);
  const int n = all_atoms ? nlocal : ncoupled_own;
  exec.for_each(
      n, SQUEEZE_LAMBDA(const int k) {
        const int h = n - 1 - k, a = order[h];
        double ua[3] = {0.0, 0.0, 0.0};
        for (int x = SF[2 * h + 1]; x < SF[2 * h + 2]; x++) {
          const double *e = H + 4 * SL[2 * x + 1], *ob = out + 3 * SL[2 * x];
          const double w = e[3] * (e[0] * ob[0] + e[1] * ob[1] + e[2] * ob[2]);
          for (int c = 0; c < 3; c++) ua[c] -= w * e[c];
        }
        const double acc[3] = {in[3 * a] - ua[0], in[3 * a + 1] - ua[1], in[3 * a + 2] - ua[2]};
        block_times(Bl + 6 * a, acc, out + 3 * a);
        if (upper)
          for (int c = 0; c < 3; c++) upper[3 * a + c] = ua[c];
      });
}

// out = D in with the blocks themselves; returns in . out (global)
template <class Exec, class Comm>
inline double ImplicitSolver<Exec, Comm>::scale_by_blocks(const double *in, double *out)
{
  const double *Br = Exec::data(block_raw);
  Sums<1> s;
  atoms_sum(
      SQUEEZE_LAMBDA(const int a, Sums<1> &acc) {
        block_times(Br + 6 * a, in + 3 * a, out + 3 * a);
        acc.v[0] += dot3(in + 3 * a, out + 3 * a);
      },
      s);
  comm.sum(s.v, 1);
  return s.v[0];
}

// out = E w over the owned atoms (w needs its ghosts; out is summed from its ghosts)
template <class Exec, class Comm>
inline void ImplicitSolver<Exec, Comm>::cross_product(double *w, double *out)
{
  comm.forward(w, 3);
  atoms_for_each(
      true, SQUEEZE_LAMBDA(const int a) {
        for (int c = 0; c < 3; c++) out[3 * a + c] = 0.0;
      });
  const double *H = Exec::data(hot);
  const int *IJ = Exec::data(hot_atoms), *X = Exec::data(cross), *A = Exec::data(active);
  const ImplicitPair *P = pairs;
  exec.for_each(
      ncross, SQUEEZE_LAMBDA(const int h) {
        const int t = X[h], i = IJ[2 * t], j = IJ[2 * t + 1];
        const double *e = H + 4 * t, *wi = w + 3 * i, *wj = w + 3 * j;
        const double si = e[3] * (e[0] * wi[0] + e[1] * wi[1] + e[2] * wi[2]);
        const double sj = e[3] * (e[0] * wj[0] + e[1] * wj[1] + e[2] * wj[2]);
        for (int c = 0; c < 3; c++) out[3 * i + c] -= sj * e[c];
        if (P[A[t]].to_j)
          for (int c = 0; c < 3; c++) out[3 * j + c] -= si * e[c];
      });
  comm.reverse(out, 3);
}

// p = -H^-1 g by conjugate gradients preconditioned with symmetric Gauss-Seidel,
// M = (D + L) D^-1 (D + U), which takes half the iterations of block Jacobi on the stiff
// networks of the stable mode. In Eisenstat's form: CG on (D + L)^-1 H (D + U)^-1 with the
// preconditioner D, whose product is t + (D + L)^-1 (U t + E t), t = (D + U)^-1 d: two sweeps
// and no product over the pairs. Stops where the transformed residual's D-norm has fallen by
// eta.
template <class Exec, class Comm>
inline int ImplicitSolver<Exec, Comm>::newton_direction_sgs(double eta, int max_cg)
{
  const std::size_t n3 = 3 * static_cast<std::size_t>(nall);
  build_preconditioner();
  if (!sweep_lists_ready) build_sweep_lists();
  fit_cg_vectors();
  Exec::fit(sweep_vec, n3);
  Exec::fit(ghost_terms, n3);
  double *R = Exec::data(r), *Z = Exec::data(z), *D = Exec::data(d), *Q = Exec::data(q),
         *T = Exec::data(sweep_vec), *Et = Exec::data(ghost_terms), *Pv = Exec::data(p);
  const double *G = Exec::data(g);
  dofs_for_each(SQUEEZE_LAMBDA(const int k) { Z[k] = -G[k]; });
  sweep_lower(Z, nullptr, R);    // the transformed right-hand side
  double rz = scale_by_blocks(R, Z);
  const double r0 = std::sqrt(rz);
  int it = 0;
  if (r0 > 0.0) {
    dofs_for_each(SQUEEZE_LAMBDA(const int k) { D[k] = Z[k]; });
    while (it < max_cg) {
      ++it;
      ++passes;
      sweep_upper(D, T, Q);    // T = t, Q = U t
      if (any_cross) cross_product(T, Et);
      sweep_lower(Q, any_cross ? Et : nullptr, Q);
      Sums<1> s;
      atoms_sum(
          SQUEEZE_LAMBDA(const int a, Sums<1> &acc) {
            for (int c = 0; c < 3; c++) Q[3 * a + c] += T[3 * a + c];
            acc.v[0] += dot3(D + 3 * a, Q + 3 * a);
          },
          s);
      comm.sum(s.v, 1);
      if (!(s.v[0] > 0.0)) break;
      const double alpha = rz / s.v[0];
      dofs_for_each(SQUEEZE_LAMBDA(const int k) {
        Pv[k] += alpha * D[k];
        R[k] -= alpha * Q[k];
      });
      const double rz_new = scale_by_blocks(R, Z);
      if (std::sqrt(rz_new) <= eta * r0) break;
      const double beta = rz_new / rz;
      rz = rz_new;
      dofs_for_each(SQUEEZE_LAMBDA(const int k) { D[k] = Z[k] + beta * D[k]; });
    }
  }
  sweep_upper(Pv, Pv, nullptr);    // back from the transformed unknowns
  return it;
}

// out = B^-1 in with the inverted blocks (held components 0); returns the sums in.out, in.in.
// With x: first the CG step x += alpha dx, in -= alpha din, in the same pass over the atoms.
template <class Exec, class Comm>
inline Sums<2> ImplicitSolver<Exec, Comm>::precondition(double *in, double *out, double alpha,
                                                        double *x, const double *dx,
                                                        const double *din)
{
  const double *Bl = Exec::data(block);
  const bool step = x != nullptr;
  Sums<2> s;
  atoms_sum(
      SQUEEZE_LAMBDA(const int i, Sums<2> &acc) {
        double *a = in + 3 * i;
        if (step)
          for (int c = 0; c < 3; c++) {
            x[3 * i + c] += alpha * dx[3 * i + c];
            a[c] -= alpha * din[3 * i + c];
          }
        double *o = out + 3 * i;
        block_times(Bl + 6 * i, a, o);    // (0 in held components: B has no rows for them)
        for (int c = 0; c < 3; c++) {
          acc.v[0] += a[c] * o[c];
          acc.v[1] += a[c] * a[c];
        }
      },
      s);
  comm.sum(s.v, 2);
  return s;
}

// p = -H^-1 g by preconditioned CG to relative residual eta; returns the iterations
template <class Exec, class Comm>
inline int ImplicitSolver<Exec, Comm>::newton_direction(double eta, int max_cg)
{
  if (Exec::in_order) return newton_direction_sgs(eta, max_cg);
  build_preconditioner();
  fit_cg_vectors();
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

}    // namespace squeeze

#endif
