#!/usr/bin/python3
# Drag factor X(n) of a rigid sphere (diameter d = 2a) translating at speed U through an UNBOUNDED
# power-law fluid in creeping flow (stress = K gdot^(n-1) 2D, gdot = sqrt(2 D:D)):
#     F = 3 pi K d^(2-n) U^n X(n),     X(1) = 1 (Stokes).
# Principle: minimum dissipation. Over divergence-free axisymmetric fields that obey no slip on the
# sphere and tend to the uniform stream at infinity, the true field minimises the integral of
# gdot^(n+1) dV, and at the minimum F U = K * integral. Every trial field therefore bounds X from
# ABOVE, and a Ritz minimisation over nested bases decreases monotonically towards X. The values
# printed are these upper bounds, converged in the basis: the table shows X on the finest basis,
# on the next-coarser one and the relative change between them. Quadrature error is far below
# that change (checked by refining the grids), but it means the bound is numerical, not rigorous.
# Discretisation (a = U = K = 1): psi = (1/2) r^2 sin^2(theta) [1 + sum_k P_2k(mu) h_k(r)],
#     h_k(r) = r^-beta Q_k(1/r),  beta = 2/n - 1,
# with Q_k polynomials in x = 1/r, Q(1) = Q'(1) = 0 (no slip) except for the k = 0 term that
# cancels the stream on the sphere. beta is the far-field decay of the disturbance velocity:
# the force crosses every enclosing sphere, so stress ~ r^-2, gdot ~ r^(-2/n), u' ~ r^(1-2/n).
# For n = 1 (beta = 1) the Stokes field lies in the basis. The functional is convex; it is
# minimised by Newton's method with a backtracking line search (analytic gradient and Hessian)
# on a composite Gauss-Legendre grid in t = x^min(beta,1) times Gauss-Legendre in theta.
# Validated for 0.2 <= n < 2 (basis change and grid refinement both below 1e-4 relative).
# --fit: least-squares fit of ln X = a ln(2-n) + sum_{k=1..6} b_k (n-1)^k on 0.2 <= n <= 1.9
# (X(1) = 1 exactly; (2-n)^a carries the vanishing drag as n -> 2), printed with its maximum
# relative deviation from the computed values and as a LAMMPS equal-style expression.
#   /usr/bin/python3 bench/drag-factor.py [--n LIST] [--csv FILE] [--fit]
# Exit status 1 if n = 1 does not reproduce X = 1 within 1e-8 (always checked), 2 if a Newton
# solve did not converge.
# SPDX-License-Identifier: GPL-2.0-or-later
import os

# One BLAS thread: the matrices are small, and the ctest machine is shared with a build.
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from numpy.polynomial import legendre as npleg  # noqa: E402

# (angular modes, radial polynomials) per basis, nested so that X decreases along the list.
SIZES = ((3, 6), (5, 10), (7, 14))
# Radii at which radial quadrature panels start: the near field varies on the scale of a.
RBREAKS = (1.03, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0)


def gauss01(m):
    z, w = npleg.leggauss(m)
    return 0.5 * (z + 1.0), 0.5 * w


def radial_grid(beta, panels_uniform, points):
    """Nodes x = 1/r and weights for the integral of f(x) r^(-2/n) dr over r in (1, inf).

    r^(-2/n) dr = ds/beta with s = x^beta, and with the far-field scaling factored out of gdot
    (see RitzProblem) the integrand is O(1) as s -> 0: the slow decay for n > 1 costs nothing.
    The integrand is a function of x = s^(1/beta): smooth in s for beta < 1 (integrate in s), a
    branch point at s = 0 for beta > 1 (integrate in x there, where the weight is x^(beta-1)).
    """
    tau = min(beta, 1.0)
    br = set(np.linspace(0.0, 1.0, panels_uniform + 1))
    br.update(r ** (-tau) for r in RBREAKS)
    br = np.array(sorted(br))
    keep = [br[0]]
    for v in br[1:]:
        if v - keep[-1] > 1e-3:
            keep.append(v)
    keep[-1] = 1.0
    br = np.array(keep)
    z, w = gauss01(points)
    lo, hi = br[:-1, None], br[1:, None]
    t = (lo + (hi - lo) * z).ravel()
    wt = ((hi - lo) * w).ravel()
    wt = wt * t ** (beta / tau - 1.0) / tau     # ds/beta with s = t^(beta/tau)
    return t ** (1.0 / tau), wt


class RitzProblem:
    """Dissipation of psi = (1/2) r^2 (1-mu^2) [1 + H], H = base + sum_c coef_c phi_c.

    Everything is in reduced form: strain components are multiplied by r^(1+beta), so each basis
    function contributes O(1) values at every radius and gdot^(n+1) r^2 dr = ghat^(n+1) ds/beta.
    For a separable term H = r^-beta Q(x) L(mu) (D = x d/dx):
        Dhat_rr = -(beta Q + DQ) A,           A  = mu L - (1-mu^2) L'/2
        Dhat_tt = Bh C + Q A,                 C  = (1-mu^2) L' - mu L,  Bh = Q - (beta Q + DQ)/2
        Dhat_pp = Q A - mu L Bh               (the three sum to zero: divergence-free)
        Dhat_rt = sin(theta)/2 [((1+beta) Bh + D Bh) L - Q A'],  A' = (1 + l(l+1)/2) L + mu L'
    from u_r = -(1/r^2) dpsi/dmu, u_theta = -(1/(r sin theta)) dpsi/dr.
    """

    def __init__(self, n, nk, nr, nth=40, panels=8, points=12):
        self.n = n
        self.beta = beta = 2.0 / n - 1.0
        x, wt = radial_grid(beta, panels, points)
        # Radial factors (Q, DQ, DDQ). Q_j = (1-x)^2 P_j(2x-1) meets Q(1) = Q'(1) = 0; the base
        # Q = ax + bx^2 has Q(1) = -1 (cancels the stream) and r h' = 0 at r = 1.
        b = beta + 1.0
        a = -1.0 - b
        rad = [(a * x + b * x * x, x * (a + 2 * b * x), x * (a + 4 * b * x))]
        z = 2.0 * x - 1.0
        F, F1, F2 = (1 - x) ** 2, -2.0 * (1 - x), 2.0
        for j in range(nr):
            cj = np.zeros(j + 1)
            cj[j] = 1.0
            P0 = npleg.legval(z, cj)
            P1 = 2.0 * npleg.legval(z, npleg.legder(cj, 1))
            P2 = 4.0 * npleg.legval(z, npleg.legder(cj, 2))
            q1 = F1 * P0 + F * P1
            q2 = F2 * P0 + 2 * F1 * P1 + F * P2
            rad.append((F * P0, x * q1, x * q1 + x * x * q2))
        radf = []
        for Q, DQ, DDQ in rad:
            hr = -(beta * Q + DQ)
            Bh = Q + 0.5 * hr
            DBh = DQ - 0.5 * (beta * DQ + DDQ)
            radf.append((Q, hr, Bh, (1.0 + beta) * Bh + DBh))
        # Gauss in theta rather than mu: at the sphere's poles gdot^2 ~ (r-1)^2 + theta^2, which
        # is smooth in theta but has a square-root branch in mu.
        th, wth = gauss01(nth)
        th = 0.5 * np.pi * th
        wth = 0.5 * np.pi * wth * np.sin(th)
        mu, sn = np.cos(th), np.sin(th)
        ang = []
        for k in range(nk):
            l = 2 * k
            cl = np.zeros(l + 1)
            cl[l] = 1.0
            L = npleg.legval(mu, cl)
            Lp = npleg.legval(mu, npleg.legder(cl))
            ang.append((L, mu * L - 0.5 * (1 - mu * mu) * Lp,
                        (1.0 + 0.5 * l * (l + 1)) * L + mu * Lp, (1 - mu * mu) * Lp - mu * L))
        r2 = np.sqrt(2.0)

        def strain(rf, af):
            # components scaled so that |e|^2 = ghat^2 = 2 (Drr^2 + Dtt^2 + Dpp^2 + 2 Drt^2)
            Q, hr, Bh, R4 = rf
            L, A, Ap, C = af
            o = np.outer
            return np.stack([r2 * o(hr, A), r2 * (o(Bh, C) + o(Q, A)),
                             r2 * (o(Q, A) - o(Bh, mu * L)),
                             sn * (o(R4, L) - o(Q, Ap))], axis=-1).reshape(-1, 4)

        self.e0 = strain(radf[0], ang[0])
        self.B = np.stack([strain(radf[1 + j], ang[k]) for k in range(nk) for j in range(nr)],
                          axis=-1)
        self.Bf = self.B.reshape(-1, self.B.shape[2])
        # fore-aft symmetry: mu in (0, 1) counted twice, 2 pi from the azimuth
        self.W = 4.0 * np.pi * np.outer(wt, wth).ravel()
        self.nk, self.nr = nk, nr
        self.scale = 3.0 * np.pi * 2.0 ** (2.0 - n)   # X = dissipation / (3 pi d^(2-n)), d = 2
        self.converged = True
        self.iters = 0

    def value(self, c, derivs=True):
        n = self.n
        e = self.e0 + self.B @ c
        g2 = np.maximum(np.einsum("qa,qa->q", e, e), 1e-300)
        f = float(self.W @ g2 ** (0.5 * (n + 1)))
        if not derivs:
            return f
        w1 = self.W * (n + 1) * g2 ** (0.5 * (n - 1))
        Be = np.einsum("qa,qac->qc", e, self.B)
        grad = w1 @ Be
        # Hessian of |e|^(n+1): (n+1)|e|^(n-1) [B^T B + (n-1) B^T e e^T B / |e|^2]; the bracket has
        # eigenvalues 1 and n, so it stays positive definite for shear thinning too.
        hess = (self.Bf * np.repeat(w1, 4)[:, None]).T @ self.Bf
        hess += (Be * (w1 * (n - 1) / g2)[:, None]).T @ Be
        return f, grad, hess

    def minimise(self, c0=None, tol=1e-14, maxit=100):
        c = np.zeros(self.B.shape[2]) if c0 is None else c0.copy()
        f, g, h = self.value(c)
        for it in range(maxit):
            try:
                d = -np.linalg.solve(h, g)
            except np.linalg.LinAlgError:
                d = -np.linalg.lstsq(h, g, rcond=None)[0]
            dec = -g @ d
            if dec < tol * f:
                break
            step = 1.0
            while True:
                ft = self.value(c + step * d, False)
                if ft <= f - 0.25 * step * dec:
                    break
                step *= 0.5
                if step < 1e-10:
                    break
            if step < 1e-10:
                # rounding floor: accept if the decrement is already negligible
                self.converged = dec < 1e-9 * f
                break
            c = c + step * d
            f, g, h = self.value(c)
        else:
            self.converged = False
        self.iters = it
        return c, f / self.scale


def drag_factor(n, sizes=SIZES):
    """X on each basis in sizes; coefficients carried over (bases are nested)."""
    out, c, prev, ok = [], None, None, True
    for nk, nr in sizes:
        prob = RitzProblem(n, nk, nr)
        if c is not None:
            pk, pr = prev
            cc = np.zeros(nk * nr)
            for k in range(pk):
                cc[k * nr:k * nr + pr] = c[k * pr:(k + 1) * pr]
            c = cc
        c, X = prob.minimise(c)
        ok = ok and prob.converged
        out.append(X)
        prev = (nk, nr)
    return out, ok


def fit(ns, xs, nb):
    """ln X = a ln(2-n) + sum_{k=1..nb} b_k (n-1)^k; both terms vanish at n = 1."""
    ns, xs = np.asarray(ns), np.asarray(xs)
    M = np.column_stack([np.log(2.0 - ns)] + [(ns - 1.0) ** k for k in range(1, nb + 1)])
    coef = np.linalg.lstsq(M, np.log(xs), rcond=None)[0]
    dev = np.exp(M @ coef) / xs - 1.0
    return coef, float(np.max(np.abs(dev)))


def lammps_expr(coef):
    a, b = coef[0], coef[1:]
    # Horner in (v_n-1.0): only products, since x^y with x = 0 is an error in LAMMPS.
    poly = "%.10g" % b[-1]
    for bk in b[-2::-1]:
        poly = "%.10g+(v_n-1.0)*(%s)" % (bk, poly)
    return "exp(%.10g*ln(2.0-v_n)+(v_n-1.0)*(%s))" % (a, poly)


def main():
    ap = argparse.ArgumentParser(description="Drag factor X(n) of a sphere in an unbounded "
                                 "power-law fluid (Ritz upper bounds, converged in the basis).")
    ap.add_argument("--n", default=",".join("%.1f" % (0.2 + 0.1 * i) for i in range(18)),
                    help="comma-separated flow indices, 0.2 <= n < 2 (default 0.2,...,1.9)")
    ap.add_argument("--csv", help="write the table to this CSV file")
    ap.add_argument("--fit", action="store_true",
                    help="fit a closed expression for X(n) on 0.2 <= n <= 1.9 (step 0.05)")
    args = ap.parse_args()
    ns = [float(v) for v in args.n.split(",") if v.strip()]
    if any(not 0.0 < v < 2.0 for v in ns):
        sys.exit("n must lie in (0, 2): no finite drag for n >= 2 in an unbounded fluid")
    if any(v < 0.2 for v in ns):
        print("warning: below n = 0.2 the quadrature and Newton tolerances are not converged "
              "(relative errors ~1e-4 at n = 0.15, ~1e-3 at n = 0.1)", file=sys.stderr)
    status = 0

    rows = []
    hdr = "%6s %14s %14s %10s %7s" % ("n", "X", "X_coarser", "rel_change", "seconds")
    print("# Ritz upper bounds; bases (angular modes, radial polynomials) = %s" % (SIZES,))
    print(hdr)
    for n in ns:
        t0 = time.time()
        xs, ok = drag_factor(n)
        dt = time.time() - t0
        rel = xs[-1] / xs[-2] - 1.0
        rows.append((n, xs[-1], xs[-2], rel, dt))
        print("%6.3f %14.10f %14.10f %10.2e %7.2f%s" % (n, xs[-1], xs[-2], rel, dt,
                                                      "" if ok else "  NOT CONVERGED"))
        if not ok:
            status = 2
    # Stokes field is in the basis and the functional is quadratic: X must be 1 to rounding.
    x1 = drag_factor(1.0, SIZES[:1])[0][0]
    print("# check n = 1: |X - 1| = %.2e" % abs(x1 - 1.0))
    if abs(x1 - 1.0) > 1e-8:
        print("ERROR: n = 1 does not reproduce the Stokes drag", file=sys.stderr)
        status = 1
    if args.csv:
        with open(args.csv, "w") as fh:
            fh.write("n,X,X_coarser,rel_change,seconds\n")
            for r in rows:
                fh.write("%.4f,%.12g,%.12g,%.4e,%.3f\n" % r)

    if args.fit:
        lo, hi, nb = 0.2, 1.9, FIT_TERMS
        grid = np.round(np.arange(lo, hi + 1e-9, 0.05), 10)
        have = {round(r[0], 10): r[1] for r in rows}
        xs = [have[g] if g in have else drag_factor(g)[0][-1] for g in grid]
        coef, dev = fit(grid, xs, nb)
        print("# fit on %.2f <= n <= %.2f (%d values): ln X = a ln(2-n) + sum_k b_k (n-1)^k"
              % (lo, hi, len(grid)))
        print("a  = %.10f" % coef[0])
        for k, bk in enumerate(coef[1:], 1):
            print("b%d = %.10f" % (k, bk))
        print("max relative deviation = %.2e;  fit dX/dn at n = 1 = %.4f"
              % (dev, coef[1] - coef[0]))
        print("variable X equal \"%s\"" % lammps_expr(coef))
    return status


FIT_TERMS = 6

if __name__ == "__main__":
    sys.exit(main())
