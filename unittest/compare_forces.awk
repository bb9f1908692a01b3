# awk -f compare_forces.awk REF.dump OTHER.dump: per-atom force comparison of two sorted LAMMPS
# custom dumps (id fx fy fz); exit 1 when |df| > tol (|f| + tol max|f|) for any atom.
# tol: -v tol=T (default 1e-12).
BEGIN { if (tol == "") tol = 1e-12 }
FNR == 1 { file++ }
/^ITEM: ATOMS/ { atoms[file] = 1; next }
/^ITEM:/ { atoms[file] = 0; next }
atoms[file] && NF == 4 {
  if (file == 1) { fx[$1] = $2; fy[$1] = $3; fz[$1] = $4; m = sqrt($2*$2 + $3*$3 + $4*$4); if (m > fmax) fmax = m }
  else {
    n++; dx = $2 - fx[$1]; dy = $3 - fy[$1]; dz = $4 - fz[$1]
    d = sqrt(dx*dx + dy*dy + dz*dz); m = sqrt(fx[$1]^2 + fy[$1]^2 + fz[$1]^2)
    rel = d / (m + tol * fmax); if (rel > worst) worst = rel
    if (d > tol * (m + fmax * tol)) bad++
  }
}
END { printf "%d atoms, max relative difference %.3g, %d above %g\n", n, worst, bad, tol; exit (bad > 0 || n == 0) }
