#!/usr/bin/env python3
# Writes data.squeeze-close: 24 spheres in 12 isolated pairs whose surface gaps span the film
# parameter c = R/s0 from 3 to 1e9 (immersed film) and include two overlaps, so that the YAML
# cases reach the OCTAVE far field, the table's last octaves, the gap floor and smin. Random
# radii, orientations and velocities; deterministic (fixed seed); coordinates to 1e-15 so that
# a gap of 5e-10 survives. Usage: python3 make_data_close.py > data.squeeze-close
import math
import random
random.seed(20261215)
gaps = [0.3, 0.06, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 5e-10, -1e-3, -0.05]
L, spacing = 12.0, 4.0
atoms, vels = [], []
k = 0
for p, gap in enumerate(gaps):
    r1, r2 = random.uniform(0.4, 0.525), random.uniform(0.4, 0.525)
    e = [random.gauss(0, 1) for _ in range(3)]
    norm = math.sqrt(sum(c * c for c in e))
    centre = [spacing * (p % 3) + 2.0, spacing * ((p // 3) % 3) + 2.0, spacing * (p // 9) + 2.0]
    dist = r1 + r2 + gap
    for r, sign in ((r1, -0.5), (r2, 0.5)):
        k += 1
        x = [centre[d] + sign * dist * e[d] / norm for d in range(3)]
        atoms.append(f"{k} {1 + (k % 2)} {2 * r:.15f} 1.0 {x[0]:.15f} {x[1]:.15f} {x[2]:.15f}")
        v = [random.uniform(-1, 1) for _ in range(3)]
        vels.append(f"{k} {v[0]:.6f} {v[1]:.6f} {v[2]:.6f} 0.0 0.0 0.0")
print("LAMMPS data file: sphere pairs at small gaps for squeeze/powerlaw tests (make_data_close.py)\n")
print(f"{len(atoms)} atoms\n2 atom types\n")
print(f"0.0 {L:.6f} xlo xhi\n0.0 {L:.6f} ylo yhi\n0.0 {L:.6f} zlo zhi\n")
print("Atoms # sphere\n")
print("\n".join(atoms))
print("\nVelocities\n")
print("\n".join(vels))
