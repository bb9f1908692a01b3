---
lammps_version: 29 Sep 2021
date_generated: Tue Dec 15 00:00:00 2026
epsilon: 5e-13
skip_tests: single
prerequisites: ! |
  atom sphere
  pair squeeze/powerlaw
pre_commands: ! ""
post_commands: ! ""
input_file: in.squeeze-close
pair_style: squeeze/powerlaw
pair_coeff: ! |
  * * 1e-4 1.5 0.5 smin 1e-4 film ratio 0.7
extract: ! |
  K 2
  n 2
natoms: 24
init_vdwl: 0
init_coul: 0
init_stress: ! |-
  0 0 0 0 0 0
init_forces: ! |2
run_vdwl: 0
run_coul: 0
run_stress: ! |-
  0 0 0 0 0 0
run_forces: ! |2
...
