# GAOFSF defaults (thesis ch. 3.2-3.3, tables 4.2, 4.5, 4.6, 6.1).
# Units (core/fitness.py): f1 (op1) N m s, f2 (op1) s, velocity terms (f3 op1, f1 op2) cm/s,
# f2, f3 (op2) m; s1 SI, s2 mm summed over samples, s3 cm/s, s4 mm, s5 ms.
fitness:
  common:
    c_max: 1400.0          # section 4.2: "C_max value is just set at 1400"
    h_min_m: 0.02          # chosen: H_min of eq 3.22 (x_sym peaks at 42 mm)
    step_tol_m: 0.005      # chosen: "within a small specified value" (eq 3.24)
    touchdown_tol_s: 0.005 # chosen: idem (eq 3.25)
    switch_window: 0.2     # chosen: samples near lift-off / touch-down left out of s2, s3
    n_samples: 80          # samples per step
    extend: 0.3            # window past the planned touch-down, fraction of Ts
    # Feasibility terms (ours, core/fitness.py docstring): what a soft stance controller
    # (eq 4.3) can walk. Without them the GA's patterns met every s_i and fell in 2 s.
    s3_window: 0.05        # chosen: s3 (swing foot backward) checked from 5 % of Ts after lift-off
    land_knee_max_rad: 0.25  # chosen: touch-down knee flexion beyond c_k (x_sym 0.18)
    cg_rise_max_m: 0.025   # chosen: CG height range normal to the terrain over a step (x_sym 19 mm)
    zmp_margin_m: 0.01     # chosen: f_zmp, planned ZMP outside the stance foot-print (mean, mm)
    p_feasibility: [20, 20, 0]  # weights of f_land (centi-rad), f_rise (mm), f_zmp (mm; op2_down only)
  op1:                     # table 4.2 (flat, symmetric x_sym)
    w: [10, 10, 10]
    p: [60, 20, 20, 20, 70]
    a_min: 0.0             # eq 3.20: a_min = b_min = 0 for symmetric motion
    a_max: 1.0             # chosen: |S+| - |S-| within 1 N m s
    b_min: 0.0
    b_max: 0.05            # chosen: t_m within 50 ms of Ts / 2 (x_sym: 13 ms)
  op2:                     # table 4.5 (up-slope); table 4.6 (down-slope) in op2_down
    w: [50, 10, 40]
    p: [15, 50, 20, 30, 500]
  op2_down:                # table 4.6
    w: [50, 20, 30]
    p: [15, 80, 20, 30, 800]
    # f_zmp on: the down-slope plan's ZMP ran 0.1-0.17 m ahead of the toe; the robot tipped
    # onto its toes and ran away (1.2-2 m/s). Not for op2 (up-slope): its best plans keep the
    # ZMP behind the heel early in the step (f_zmp > 0 always), and the up-slope is not solved.
    p_feasibility: [20, 20, 100]
  op2_3d:                  # table 6.1 (f4 of the frontal plane not in this sagittal model)
    w: [50, 5, 10]
    p: [15, 80, 20, 30, 800]

# Gene bounds; t1, t2 as fractions of Ts. Chosen around the printed patterns
# (eqs 4.5, 4.23, 4.24): A1 > 0 (thigh back), B1 < 0 (thigh forward), C1 > 0.
bounds:
  common:
    A1: [0.05, 0.6]
    A2: [-0.2, 0.2]
    A3: [-0.1, 0.1]
    A4: [-0.1, 0.1]
    A5: [-0.05, 0.05]
    B1: [-0.6, -0.05]
    B2: [-0.3, 0.2]
    B3: [-0.1, 0.1]
    B4: [-0.1, 0.1]
    B5: [-0.05, 0.05]
    C1: [0.1, 0.8]
    C2: [-0.3, 0.3]
    C3: [-0.15, 0.15]
    C4: [-0.15, 0.15]
    C5: [-0.1, 0.1]
    c_h: [-0.3, 0.3]
    c_k: [0.0, 0.3]
    t1: [0.0, 0.3]
    t2: [0.4, 0.9]
  op1:
    c_k: [0.0, 0.0]        # section 4.2: "c_k = 0" for the symmetric pattern

# GA set-up (table 4.2): M = 150, T = 250, the thesis's operator set (eqs 3.28-3.37).
# Parameters are ours (the thesis gives none); tuned on seeds 11-14 of the flat op1
# x_sym problem, see README-numbers.md. What made the GA stall on some seeds:
# * selection pressure: normalised geometric ranking with GAOT's q = 0.08 puts ~90 %
#   of the parents among the best ~28 of 150, so the population collapses into the
#   first feasible basin found (seeds ending at 620-900). q = 0.01 (best member drawn
#   with p ~ 0.013, worst ~ 0.003) keeps the basins alive; seeds then end 1289-1315;
# * budget use: the old counts changed 44 of 150 members a generation, the other ~106
#   were clones re-evaluated for nothing; now the counts hand every member to exactly
#   one operator per generation (150 = 2 x 35 crossover members + 80 mutations);
# * non-uniform shape b = 6 (GAOT 3): smaller steps earlier, so fine tuning of the
#   touch-down / step-length constraints does not wait for the last 50 generations;
# * heuristic crossover used stale fitness (of members already changed by another
#   operator that generation) to decide which parent is better; it now runs first, on
#   unchanged members. Retries t = 3 (GAOT); more retries or more heuristic pairs
#   did not help.
# Counts are per generation for counts_pop members, scaled for other population sizes.
ga:
  pop_size: 150
  generations: 250
  selection: normgeom      # normalised geometric ranking; "roulette" = fitness-proportional
  selection_q: 0.01        # probability of the best rank (GAOT default 0.08: premature convergence)
  nonuniform_b: 6.0        # shape parameter b of eq 3.30 (GAOT 3)
  heuristic_retries: 3     # t of the heuristic crossover (eqs 3.35-3.37)
  elitism: 1
  counts_pop: 150
  counts:                  # crossovers in pairs: 2 x (15 + 10 + 10) + 80 mutations = 150 members
    heuristic_crossover: 15
    simple_crossover: 10
    arithmetic_crossover: 10
    multi_nonuniform_mutation: 30
    nonuniform_mutation: 30
    uniform_mutation: 15
    boundary_mutation: 5
