// Checker for in.two-spheres: the LAMMPS force on each pair against eq. (1) of squeeze_core.h with
// f(n, c) from the core's reference evaluator, and, for n = 1, against Reynolds' limit
// (3/2) pi mu R^2 V / s0. Writes a table for the plot; exit 1 on failure.
//   check_forces DUMP n K tolerance table.dat
// SPDX-License-Identifier: GPL-2.0-or-later
#include "squeeze_core.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char **argv)
{
  if (argc != 6) {
    std::fprintf(stderr, "usage: check_forces DUMP n K tolerance table.dat\n");
    return 2;
  }
  const double n = std::atof(argv[2]), K = std::atof(argv[3]), tol = std::atof(argv[4]);
  std::ifstream in(argv[1]);
  std::string line;
  std::map<int, std::vector<double>> atoms;    // id -> x radius vx fx
  bool in_atoms = false;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) { in_atoms = true; continue; }
    if (line.rfind("ITEM:", 0) == 0) { in_atoms = false; continue; }
    if (!in_atoms) continue;
    std::istringstream w(line);
    int id;
    double x, r, vx, fx;
    if (w >> id >> x >> r >> vx >> fx) atoms[id] = {x, r, vx, fx};
  }
  std::FILE *table = std::fopen(argv[5], "w");
  std::fprintf(table, "# gap/R  F_lammps  F_formula  rel_error  F_reynolds(n=1)  F_lammps/scale  F_formula/scale  F_reynolds/scale, scale = K V^n R^(2-n)\n");
  double worst = 0.0, worst_reynolds = 0.0;
  int pairs = 0;
  for (int k = 1; 2 * k <= static_cast<int>(atoms.size()); k++) {
    const auto &a = atoms[2 * k - 1], &b = atoms[2 * k];
    const double R1 = a[1], R2 = b[1];
    const double R = 2.0 * R1 * R2 / (R1 + R2);
    const double s0 = b[0] - a[0] - R1 - R2;
    const double V = a[2] - b[2];    // approach speed: sphere 1 at lower x moves towards +x
    const double c = squeeze::film_parameter(R, R, s0);
    const double f = squeeze::film_integral_reference(n, c);
    const double F = 2.0 * squeeze::PI * K * std::pow((2.0 * n + 1.0) / n, n) * std::pow(V, n) *
                     std::pow(R, n + 3.0) / std::pow(s0, 2.0 * n + 1.0) * f;
    const double F_lmp = -a[3];    // repulsive: sphere 1 is pushed towards -x
    const double rel = std::fabs(F_lmp - F) / F;
    worst = std::fmax(worst, rel);
    const double reynolds = 1.5 * squeeze::PI * K * R * R * V / s0;
    if (n == 1.0 && s0 < 1e-3 * R) worst_reynolds = std::fmax(worst_reynolds, std::fabs(F_lmp / reynolds - 1.0));
    const double scale = K * std::pow(V, n) * std::pow(R, 2.0 - n);    // F / scale depends on s0/R only
    std::fprintf(table, "%.6e %.10e %.10e %.3e %.10e %.10e %.10e %.10e\n", s0 / R, F_lmp, F, rel, reynolds,
                 F_lmp / scale, F / scale, reynolds / scale);
    ++pairs;
  }
  std::fclose(table);
  bool ok = pairs == 40 && worst <= tol;
  std::printf("  n = %-4g %d pairs, gaps 1e-4 .. 0.45: max rel. error of LAMMPS force vs formula %.2e (limit %.0e) %s\n",
              n, pairs, worst, tol, worst <= tol ? "ok" : "FAILED");
  if (n == 1.0) {
    // relative corrections to Reynolds are O(s0/R): below 1e-3 here
    const bool r_ok = worst_reynolds < 3e-3;
    std::printf("  n = 1   Newtonian limit, gaps < 1e-3 R: max |F / (3/2 pi mu R^2 V/s0) - 1| = %.2e (limit 3e-3) %s\n",
                worst_reynolds, r_ok ? "ok" : "FAILED");
    ok = ok && r_ok;
  }
  return ok ? 0 : 1;
}
