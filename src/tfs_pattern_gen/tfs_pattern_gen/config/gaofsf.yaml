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

# GA set-up (table 4.2): M = 150, T = 250. Operator counts per generation
# follow GAOT's proportions (Houck et al., which implements Michalewicz's
# operators of eqs 3.28-3.37), scaled to M = 150; crossover counts are pairs.
ga:
  pop_size: 150
  generations: 250
  selection: normgeom      # normalised geometric ranking; "roulette" = fitness-proportional
  selection_q: 0.08        # GAOT default probability of picking the best
  nonuniform_b: 3.0        # shape parameter b of eq 3.30
  heuristic_retries: 3     # t of the heuristic crossover (eqs 3.35-3.37)
  elitism: 1
  counts:
    simple_crossover: 4
    arithmetic_crossover: 4
    heuristic_crossover: 4
    uniform_mutation: 8
    boundary_mutation: 4
    nonuniform_mutation: 8
    multi_nonuniform_mutation: 12
