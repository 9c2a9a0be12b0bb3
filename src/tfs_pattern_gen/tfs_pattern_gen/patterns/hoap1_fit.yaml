# hoap1's own 3D walking pattern (issue #12): the sagittal genes and omega_h of the pattern that
# `tfs fit src/mujoco_bridge/mujoco_bridge/robots/examples/hoap_planar.yaml --terrain flat --seed 0
# --optimizer cmaes` found for the planar HOAP-size robot (the same sagittal numbers as hoap1; GAOFSF
# op1_walkable, cmaes, seed 1; converging v0 0.1-0.65 m/s there), with the frontal D1..D5 of x_hoap
# (thesis eq 6.9), eq 6.8 with R = 1, c = 0. Genes: [D1..D5, A1..A5, B1..B5, C1..C5, c_h, c_k, t1, t2].
name: hoap1_fit
source: "tfs fit of examples/hoap_planar.yaml (sagittal), thesis eq 6.9 (frontal D)"
robot: hoap1
terrain: flat
objective: op1_walkable
omega_h_rad_s: 7.015879
chromosome: [0.2298, -0.0002, -0.0042, 0.0003, 0.0001, 0.346573, -0.121009, 0.053684, -0.015603, 0.004863, -0.373841, -0.185698, -0.091113, -0.012703, -0.00043, 0.297057, 0.234175, 0.047058, -0.116909, -0.086432, -0.071916, 0.0, 0.111923, 0.260452]
