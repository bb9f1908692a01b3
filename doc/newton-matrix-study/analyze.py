#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Preconditioners for the stable mode's Newton matrix H = M/dt + sum_p k_p a_p a_p^T, read from
a file that dump.patch makes (one rank, periodic images mapped to their owned atoms by tag).

Prints CG iterations to a relative residual of 1e-10 (random right-hand side) with: block-Jacobi
(the shipped preconditioner); two-level with the rigid-body modes of cubic aggregates, smoothed
0-2 times (smoothed aggregation), multiplicative; the pair-space (dual) form with Jacobi; and the
fill and flops of a sparse direct factorization.
  python3 analyze.py matrix.txt [box length, default 10]
Needs numpy and scipy (Debian: python3-numpy python3-scipy)."""
import sys
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl
from scipy.sparse.csgraph import connected_components

lines = open(sys.argv[1]).read().split("\n")
box = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
nlocal, npairs = map(int, lines[0].split())
atoms = np.array([list(map(float, l.split())) for l in lines[1 : 1 + nlocal]])
index_of_tag = {int(t): k for k, t in enumerate(atoms[:, 0])}
mdt = atoms[:, 1]  # m / dt (x component; the scene holds no atom)
pos = np.mod(atoms[:, 4:7], box)
n = 3 * nlocal

pi, pj, k_w, normals = [], [], [], []
for l in lines[1 + nlocal : 1 + nlocal + npairs]:
    f = l.split()
    pi.append(index_of_tag[int(f[0])])
    pj.append(index_of_tag[int(f[1])])
    weight = 1.0 if int(f[2]) else 0.5  # newton off: a pair held by two ranks
    normals.append(list(map(float, f[3:6])))
    k_w.append(float(f[6]) * weight)
pi, pj, k_w, normals = np.array(pi), np.array(pj), np.array(k_w), np.array(normals)

# a_p: +e on i, -e on j (rows: pairs, columns: degrees of freedom)
rows = np.repeat(np.arange(npairs), 6)
cols = np.stack([3 * pi, 3 * pi + 1, 3 * pi + 2, 3 * pj, 3 * pj + 1, 3 * pj + 2], 1).ravel()
vals = np.concatenate([normals, -normals], 1).ravel()
Apairs = sp.csr_matrix((vals, (rows, cols)), shape=(npairs, n))
H = (sp.diags(np.repeat(mdt, 3)) + Apairs.T @ sp.diags(k_w) @ Apairs).tocsr()

stiffness = k_w / mdt[0]
print("atoms %d pairs %d  k dt / m: max %.3g median %.3g" % (nlocal, npairs, stiffness.max(),
                                                             np.median(stiffness)))
for threshold in (1, 10, 100):
    s = stiffness > threshold
    graph = sp.coo_matrix((np.ones(s.sum()), (pi[s], pj[s])), shape=(nlocal, nlocal))
    _, label = connected_components(graph, directed=False)
    sizes = np.bincount(label)
    print("  pairs with k dt / m > %g: %d, largest cluster %d atoms" % (threshold, s.sum(),
                                                                         sizes.max()))


def pcg(matrix, apply, size, tol=1e-10, maxit=20000):
    b = np.random.default_rng(1).standard_normal(size)
    x, r = np.zeros(size), b.copy()
    z = apply(r)
    d, rz, r0 = z.copy(), r @ z, np.linalg.norm(r)
    for it in range(1, maxit + 1):
        q = matrix @ d
        alpha = rz / (d @ q)
        x += alpha * d
        r -= alpha * q
        if np.linalg.norm(r) <= tol * r0:
            return it
        z = apply(r)
        rz_new = r @ z
        d = z + (rz_new / rz) * d
        rz = rz_new
    return maxit


blocks = [np.linalg.inv(H[3 * a : 3 * a + 3, 3 * a : 3 * a + 3].toarray()) for a in range(nlocal)]
Dinv = sp.block_diag(blocks, format="csr")
print("block-Jacobi: CG iterations %d" % pcg(H, lambda r: Dinv @ r, n))
scaled = sp.block_diag([np.linalg.cholesky(b) for b in blocks]).T @ H @ sp.block_diag(
    [np.linalg.cholesky(b) for b in blocks])
ev = np.linalg.eigvalsh(scaled.toarray())
print("  condition number %.3g" % (ev[-1] / ev[0]))


def rigid_modes(h, rotations):
    """tentative prolongator: translations (and rotations) of cubic aggregates of side ~h"""
    bins = int(round(box / h))
    cell = np.floor(pos / (box / bins)).astype(int) % bins
    _, agg = np.unique(cell[:, 0] + bins * (cell[:, 1] + bins * cell[:, 2]), return_inverse=True)
    R, C, V = [], [], []
    d = 6 if rotations else 3
    for g in range(agg.max() + 1):
        members = np.where(agg == g)[0]
        centre = pos[members].mean(0)
        for a in members:
            r = pos[a] - centre
            cross = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
            for q in range(3):
                R.append(3 * a + q), C.append(d * g + q), V.append(1.0)
                for s in range(3 if rotations else 0):  # v = w x r = -[r]x w
                    R.append(3 * a + q), C.append(d * g + 3 + s), V.append(-cross[q, s])
    return sp.csr_matrix((V, (R, C)), shape=(n, d * (agg.max() + 1)))


for h, rotations, smoothing in [(h, r, s) for h in (3.34, 2.5, 2.0) for r in (False, True)
                                for s in (0, 1, 2)]:
    P = rigid_modes(h, rotations)
    for _ in range(smoothing):
        P = (P - (2.0 / 3.0) * (Dinv @ (H @ P))).tocsr()
    coarse = (P.T @ H @ P).toarray()
    try:
        coarse_inv = np.linalg.inv(coarse)
    except np.linalg.LinAlgError:
        print("two-level h %.2f rotations %d smoothing %d: coarse matrix singular"
              % (h, rotations, smoothing))
        continue

    def two_level(r, P=P, coarse_inv=coarse_inv):
        # coarse correction, block-Jacobi on the rest, coarse correction (symmetric)
        x = P @ (coarse_inv @ (P.T @ r))
        x = x + Dinv @ (r - H @ x)
        return x + P @ (coarse_inv @ (P.T @ (r - H @ x)))

    print("two-level, %s of aggregates of side %.2f (%d coarse unknowns), smoothing %d: "
          "CG iterations %d" % ("rigid modes" if rotations else "translations", h,
                                coarse.shape[0], smoothing, pcg(H, two_level, n)))

S = (sp.diags(1.0 / k_w) + Apairs @ sp.diags(1.0 / np.repeat(mdt, 3)) @ Apairs.T).tocsr()
dS = S.diagonal()
print("pair-space (dual) form, Jacobi: CG iterations %d" % pcg(S, lambda r: r / dS, npairs))
ev = np.linalg.eigvalsh((sp.diags(dS ** -0.5) @ S @ sp.diags(dS ** -0.5)).toarray())
print("  condition number %.3g" % (ev[-1] / ev[0]))

# mixed: the stiff pairs (k dt / m > theta) in the pair space, the rest block-Jacobi; the inner
# Schur complement solved exactly, to see the best this split can do, and its conditioning
for theta in (10, 100):
    stiff = stiffness > theta
    if not stiff.any():
        continue
    As, Ks = Apairs[stiff], k_w[stiff]
    Hsoft = (sp.diags(np.repeat(mdt, 3)) + Apairs[~stiff].T @ sp.diags(k_w[~stiff]) @
             Apairs[~stiff]).tocsr()
    Dsoft = sp.block_diag([np.linalg.inv(Hsoft[3 * a : 3 * a + 3, 3 * a : 3 * a + 3].toarray())
                           for a in range(nlocal)], format="csr")
    Schur = (sp.diags(1.0 / Ks) + As @ Dsoft @ As.T).tocsc()
    Schur_lu = spl.splu(Schur)

    def mixed(r, Dsoft=Dsoft, As=As, Schur_lu=Schur_lu):
        y = Dsoft @ r
        return y - Dsoft @ (As.T @ Schur_lu.solve(As @ y))

    dSchur = Schur.diagonal()
    ev = np.linalg.eigvalsh((sp.diags(dSchur ** -0.5) @ Schur @ sp.diags(dSchur ** -0.5)).toarray())
    print("mixed, %d pairs with k dt / m > %g in the pair space, exact inner solve: CG iterations "
          "%d; the inner matrix's condition number (Jacobi) %.3g" % (stiff.sum(), theta,
                                                                     pcg(H, mixed, n),
                                                                     ev[-1] / ev[0]))

lu = spl.splu(H.tocsc(), permc_spec="MMD_AT_PLUS_A", options=dict(SymmetricMode=True))
L = lu.L.tocsc()
counts = np.diff(L.indptr).astype(float)
print("sparse direct (minimum degree): nnz(L) %d (%.1fx nnz(H)), about %.2g flops per "
      "factorization" % (L.nnz, L.nnz / H.nnz, (counts ** 2).sum()))
