# GAOFSF defaults (thesis ch. 3.2-3.3, tables 4.2, 4.5, 4.6, 6.1).
#
# Two readings of the fitness (core/fitness.py docstring):
# * op1, op2: the thesis's. Every term in SI units (the thesis states none) except f2 of op1,
#   in percent of the step period (table 4.3's b_min = 6 must be a mild asymmetry of f2: in
#   seconds no f2 reaches 6, in ms x_sym's own 13 ms would already count as asymmetric). The
#   thesis's x_sym (eq 4.5) then scores 1314 here against the thesis's 1309.
# * op1_walkable, op2_walkable: the project's earlier variant, kept because it walks better
#   (README "Where we depart from the thesis"): units that give every term tens to hundreds of
#   points and the feasibility terms f_land, f_rise, f_zmp. The `walkable` block applies to every
#   *_walkable section.
# A section is picked by the objective code, or by --weights (e.g. op2_down, table 4.6); the
# walkable objectives read "<section>_walkable".
fitness:
  common:
    c_max: 1400.0          # section 4.2: "C_max value is just set at 1400"
    h_min_m: 0.02          # chosen: H_min of eq 3.22 (x_sym peaks at 42 mm)
    step_tol_m: 0.005      # chosen: "within a small specified value" (eq 3.24)
    touchdown_tol_s: 0.005 # chosen: idem (eq 3.25)
    switch_window: 0.2     # chosen: samples near lift-off / touch-down left out of s2, s3
    n_samples: 80          # samples per step
    extend: 0.3            # window past the planned touch-down, fraction of Ts
    # SI units (factor 1): velocities m/s, s2 m summed over samples, s3 m/s, s4 m, s5 s.
    velocity_unit: 1.0
    s2_unit: 1.0
    s3_unit: 1.0
    s4_unit: 1.0
    s5_unit: 1.0
    s1_f2_unit: 1.0
    p_feasibility: [0, 0, 0]
  walkable:
    # Units so every term weighs tens to hundreds of points: velocities (eq 3.16) in cm/s,
    # s2 and s4 in mm, s3 in cm/s, s5 and the t_m terms of s1 in ms.
    velocity_unit: 100.0
    s2_unit: 1000.0
    s3_unit: 100.0
    s4_unit: 1000.0
    s5_unit: 1000.0
    s1_f2_unit: 1000.0
    # Feasibility terms (ours, core/fitness.py docstring): what a soft stance controller
    # (eq 4.3) can walk. Without them the GA's patterns met every s_i and fell in 2 s.
    s3_window: 0.05        # chosen: s3 (swing foot backward) checked from 5 % of Ts after lift-off
    land_knee_max_rad: 0.25  # chosen: touch-down knee flexion beyond c_k (x_sym 0.18)
    cg_rise_max_m: 0.025   # chosen: CG height range normal to the terrain over a step (x_sym 19 mm)
    zmp_margin_m: 0.01     # chosen: f_zmp, planned ZMP outside the stance foot-print (mean, mm)
    knee_stop_rad: 0.0     # f_knee: planned knee never beyond full extension (every knee range starts at 0)
    land_knee_rate_max: 0.2  # f_land_rate: |knee rate| / omega_h at touch-down (x_sym 0.176; falls 0.22-0.61)
    # weights of f_land (centi-rad), f_rise (mm), f_zmp (mm; op2_down only), f_knee (centi-rad) and
    # f_land_rate (hundredths; op1 only: the slope patterns land faster, 0.28 and 0.42, and walk)
    p_feasibility: [20, 20, 0]
  op1:                     # table 4.2 (flat, symmetric x_sym)
    w: [10, 10, 10]
    p: [60, 20, 20, 20, 70]
    f2_percent_of_step: true  # f2 in % of Ts (see the top of this file)
    a_min: 0.0             # eq 3.20: a_min = b_min = 0 for symmetric motion
    a_max: 10.0            # chosen: where table 4.3's asymmetric patterns begin (a_min = 10 N m s)
    b_min: 0.0
    b_max: 6.0             # chosen: idem, table 4.3's b_min = 6 (% of Ts; x_sym 1.8)
  asym1:                   # table 4.3 (flat, asymmetric Category 1: uniform speed, uneven end posture)
    w: [10, 10, 10]
    p: [60, 20, 20, 20, 70]
    f2_percent_of_step: true
    a_min: 10.0            # table 4.3: "a_min = 10, b_min = 6"
    a_max: 1000.0          # no upper level is given: none
    b_min: 6.0
    b_max: 1000.0
  asym2:                   # table 4.4 (flat, Category 2: V_B1 != V_B2 in f3, --speed-after; + f5)
    w: [10, 10, 10, 10]    # f1, f2, f3 and Op2's f5 (eq 3.17: end posture symmetric)
    p: [60, 20, 20, 20, 70]
    f2_percent_of_step: true
    a_min: 10.0
    a_max: 1000.0
    b_min: 6.0
    b_max: 1000.0
  op2:                     # table 4.5 (up-slope)
    w: [50, 10, 40]
    p: [15, 50, 20, 30, 500]
  op2_down:                # table 4.6 (down-slope)
    w: [50, 20, 30]
    p: [15, 80, 20, 30, 800]
  op2_3d:                  # table 6.1 (3D, HOAP-I): w = [50, 5, 10, 100], p = [15, 80, 20, 30, 800]
    w: [50, 5, 10]         # f1-f3; on a planar robot (--weights op2_3d) these alone
    p: [15, 80, 20, 30, 800]
    # A 3D robot's (model: 3d) frontal terms, core/fitness_3d.py; a planar robot ignores them.
    frontal:
      w4: 100              # table 6.1: f4, int |tau_ar| dt over the single-support step (N m s)
      f4_unit: 1.0
      # Table 6.1's weights are HOAP-I's: another robot's f4 is counted in HOAP-I's terms, times
      # (6 kg x 0.078 m) / (its mass x its hip spacing), the ratio of the ankle torques that hold
      # each CG on its midline (core/fitness_3d.py, scaled_to_robot_3d; nusbip3d, 36 kg: 0.065 at
      # 0.2 m, 0.081 at 0.16 m).
      f4_reference_mass_kg: 6.0
      f4_reference_hip_spacing_m: 0.078
      f4_signed: false     # true: |int tau_ar dt|, eq 3.19 as printed (core/fitness_3d.py docstring)
      # Ours (core/fitness_3d.py docstring): f_zmp_y, frontal ZMP off the stance sole (mm, mean over
      # the inner step), and f_lat_switch, lateral CG velocity jump at the support switch (cm/s
      # beyond lat_switch_tol_m_s). x_HOAP scores 0 on both; 10 points a mm or a cm/s is what
      # 0.1 N m s of f4 costs.
      zmp_y_margin_m: 0.0
      lat_switch_tol_m_s: 0.01
      p_frontal: [10, 10]
  op1_walkable:
    w: [10, 10, 10]
    p: [60, 20, 20, 20, 70]
    a_min: 0.0
    a_max: 1.0             # chosen: |S+| - |S-| within 1 N m s
    b_min: 0.0
    b_max: 0.05            # chosen: t_m within 50 ms of Ts / 2 (x_sym: 13 ms); f2 itself in s
    p_feasibility: [20, 20, 0, 20, 20]
  asym1_walkable:          # table 4.3's levels, f2 in % of Ts as there
    w: [10, 10, 10]
    p: [60, 20, 20, 20, 70]
    f2_percent_of_step: true
    s1_f2_unit: 1.0
    a_min: 10.0
    a_max: 1000.0
    b_min: 6.0
    b_max: 1000.0
    # Ours: the end posture Category 1 is defined by, | |x+| - |x-| | >= 50 mm (eq 3.17; x_asym1
    # 65 mm, x_sym 17 mm), in mm in s1. Without it the levels above were met symmetrically.
    end_asym_min_m: 0.05
    p_feasibility: [20, 20, 0, 20, 20]
  asym2_walkable:          # table 4.4's, f5 in mm
    w: [10, 10, 10, 10]
    p: [60, 20, 20, 20, 70]
    f2_percent_of_step: true
    s1_f2_unit: 1.0
    f5_unit: 1000.0
    a_min: 10.0
    a_max: 1000.0
    b_min: 6.0
    b_max: 1000.0
    p_feasibility: [20, 20, 0, 20, 20]
  op2_walkable:
    w: [50, 10, 40]
    p: [15, 50, 20, 30, 500]
  op2_down_walkable:
    w: [50, 20, 30]
    p: [15, 80, 20, 30, 800]
    # f_zmp on: the down-slope plan's ZMP ran 0.1-0.17 m ahead of the toe; the robot tipped
    # onto its toes and ran away (1.2-2 m/s). Not for op2 (up-slope): its best plans keep the
    # ZMP behind the heel early in the step (f_zmp > 0 always).
    p_feasibility: [20, 20, 100]
  op2_3d_walkable:          # table 6.1 with the walkable units and feasibility terms (3D: + f4, as op2_3d)
    w: [50, 5, 10]
    p: [15, 80, 20, 30, 800]
    frontal:
      w4: 100
      f4_unit: 1.0
      f4_reference_mass_kg: 6.0
      f4_reference_hip_spacing_m: 0.078
      f4_signed: false
      zmp_y_margin_m: 0.0
      lat_switch_tol_m_s: 0.01
      p_frontal: [10, 10]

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
  # 3D (core/fitness_3d.py): the hip-roll TFS D1..D5 of eq 6.8, around eq 6.9's x_HOAP
  # (D1 = 0.2298, D2..D5 within 0.005): D1 >= 0 moves the trunk over the stance foot; 0.45 rad
  # is three quarters of the robots' +-0.6 rad hip-roll range.
  frontal:
    D1: [0.0, 0.45]
    D2: [-0.05, 0.05]
    D3: [-0.05, 0.05]
    D4: [-0.03, 0.03]
    D5: [-0.03, 0.03]
  op1_walkable:            # on top of op1's
    # t2 >= Ts / 2 on flat ground (x_sym 0.61): with f_land_rate on, the plans touching down at
    # 0.44-0.47 Ts were the ones left that walked poorly (README "Bring your own robot"). The
    # thesis's down-slope pattern lands at 0.44 Ts (eq 4.24), so op2 keeps 0.4.
    t2: [0.5, 0.9]

# GA set-up (table 4.2): M = 150, T = 250, fitness-proportional selection (section 3.3.1 and
# after eq 3.27: "based on probabilities, not ranking"), the operator set of the objective's
# table: table 4.2 (op1) three crossovers and multi-non-uniform, uniform and boundary
# mutation; tables 4.5-4.6 (op2) the same without boundary mutation. Plain non-uniform
# mutation (eq 3.30) is in no table's set; it can be given a count here.
# The operator counts, b, t and elitism are ours (the thesis gives none). Every member
# gets exactly one operator per generation (150 = 2 x 35 crossover members + 80 mutations);
# the heuristic crossover runs first, on unchanged members (it is the one operator that reads
# fitness). Ranking selection ("normgeom", normalised geometric, q) is selectable; it was the
# default before and suits the walkable objectives (README-numbers.md).
# Counts are per generation for counts_pop members, scaled for other population sizes.
ga:
  pop_size: 150
  generations: 250
  selection: roulette      # fitness-proportional; "normgeom" = normalised geometric ranking
  selection_q: 0.01        # normgeom only: probability of the best rank
  nonuniform_b: 6.0        # shape parameter b of eq 3.30 (GAOT 3)
  heuristic_retries: 3     # t of the heuristic crossover (eqs 3.35-3.37)
  elitism: 1               # the best k of a generation replace the worst k of the next
  counts_pop: 150
  counts:                  # table 4.2 (op1): crossovers in pairs, 2 x (15 + 10 + 10) + 80 = 150
    heuristic_crossover: 15
    simple_crossover: 10
    arithmetic_crossover: 10
    multi_nonuniform_mutation: 50
    uniform_mutation: 20
    boundary_mutation: 10
  counts_op2_3d:           # table 6.1 (3D op2): table 4.2's six operators, boundary mutation included
    heuristic_crossover: 15
    simple_crossover: 10
    arithmetic_crossover: 10
    multi_nonuniform_mutation: 50
    uniform_mutation: 20
    boundary_mutation: 10
  counts_op2:              # tables 4.5, 4.6 (op2): no boundary mutation
    heuristic_crossover: 15
    simple_crossover: 10
    arithmetic_crossover: 10
    multi_nonuniform_mutation: 55
    uniform_mutation: 25
