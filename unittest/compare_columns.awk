# awk -v tol=T -f compare_columns.awk REF.dump OTHER.dump: the largest absolute difference of the
# per-atom columns after the id of two sorted LAMMPS custom dumps; exit 1 above tol (or no atoms).
FNR == 1 { file++ }
/^ITEM: ATOMS/ { atoms[file] = 1; next }
/^ITEM:/ { atoms[file] = 0; next }
atoms[file] && NF > 1 {
  if (file == 1) { for (k = 2; k <= NF; k++) ref[$1, k] = $k }
  else { n++; for (k = 2; k <= NF; k++) { d = $k - ref[$1, k]; if (d < 0) d = -d; if (d > worst) worst = d } }
}
END { printf "%d atoms, largest difference %.3g (limit %g)\n", n, worst, tol; exit (worst > tol || n == 0) }
