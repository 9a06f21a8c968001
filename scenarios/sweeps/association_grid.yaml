# The association gates swept over the six paper-like scenarios, two seeds each:
# 1 default + 4 x 4 grid settings = 17 settings x 6 scenarios x 2 seeds = 204 cells.
# mrio sweep scenarios/sweeps/association_grid.yaml --out build/sweep_association --jobs 2
scenarios:
  - ../t1_lab_circle.yaml
  - ../t2_lab_sharp_turns.yaml
  - ../t3_lab_s_curves.yaml
  - ../t4_corridor_line.yaml
  - ../t5_corridor_turnaround.yaml
  - ../t6_office_mixed.yaml
seeds: [11, 12]
variant: milli-rio
parameters:
  association.max_value_m2: [0.04, 0.25, 1.0, 4.0]
  association.max_lateral_m2: [0.01, 0.09, 0.36, 1.0]
