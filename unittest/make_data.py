#!/usr/bin/env python3
# Writes data.squeeze: 27 polydisperse spheres (two types) on a jittered cubic lattice in a
# periodic box, with random velocities, so that most neighbour gaps fall inside gapcut = 0.5 and
# none overlap (smallest gap 0.04). Deterministic (fixed seed). Usage: python3 make_data.py > data.squeeze
import random
random.seed(20260514)
a, m = 1.25, 3          # lattice spacing, cells per side
L = a * m
atoms, vels = [], []
k = 0
for ix in range(m):
    for iy in range(m):
        for iz in range(m):
            k += 1
            d = random.uniform(0.8, 1.05)
            t = 1 if k % 3 else 2
            x = [(c + 0.5) * a + random.uniform(-0.08, 0.08) for c in (ix, iy, iz)]
            atoms.append(f"{k} {t} {d:.6f} 1.0 {x[0]:.6f} {x[1]:.6f} {x[2]:.6f}")
            v = [random.uniform(-1, 1) for _ in range(3)]
            vels.append(f"{k} {v[0]:.6f} {v[1]:.6f} {v[2]:.6f} 0.0 0.0 0.0")
print("LAMMPS data file: polydisperse spheres for squeeze/powerlaw tests (make_data.py)\n")
print(f"{len(atoms)} atoms\n2 atom types\n")
print(f"0.0 {L:.6f} xlo xhi\n0.0 {L:.6f} ylo yhi\n0.0 {L:.6f} zlo zhi\n")
print("Atoms # sphere\n")
print("\n".join(atoms))
print("\nVelocities\n")
print("\n".join(vels))
