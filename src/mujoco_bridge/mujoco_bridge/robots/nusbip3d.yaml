# NUSBIP-I in 3D (issue #12; thesis section 7.2, fig. 7.8): table 4.1 (nusbip.yaml, whose
# notes hold for every sagittal number here) with hip yaw, hip roll and ankle roll added.
# The frontal inertias and the hip spacing are not in the thesis: chosen, and said so below.
# (planar original:) NUSBIP-I, sagittal-plane model (thesis table 4.1, "Geometrical and inertial
# properties of NUSBIP-I"; reading-notes section 4).
#
# Conventions (reading-notes section 1): all hinge axes +y, x forward, z up.
# Hip positive = thigh points backward, knee positive = flexion (0 = fully
# extended, a hard stop), foot pitch = hip + knee + ankle (MuJoCo sense:
# positive pitch turns the toe down).
# Inertias are about the pitch (y) axis through the link CoM, kg m^2.
# Values marked "chosen" are not given by the thesis.
name: nusbip3d
model: 3d

trunk:
  mass_kg: 12.0          # table 4.1
  length_m: 0.5          # table 4.1
  inertia_kg_m2: 0.97    # table 4.1
  # CoM above the hip axis. Chosen: mid-length; with the foot height below this
  # gives the thesis's standing trunk CG height 0.925 m (section 5.1.2):
  # 0.075 + 0.3 + 0.3 + 0.25 = 0.925.
  com_offset_m: 0.25

thigh:
  mass_kg: 6.0           # table 4.1
  length_m: 0.3          # table 4.1
  inertia_kg_m2: 0.04546 # table 4.1
  # Chosen: mid-length; table 4.1's inertia equals m l^2 / 12 (0.045), i.e. a
  # uniform link, whose CoM is at its middle.
  com_offset_m: 0.15

shank:
  mass_kg: 5.0           # table 4.1
  length_m: 0.3          # table 4.1
  inertia_kg_m2: 0.038   # table 4.1 (m l^2 / 12 = 0.0375: uniform link)
  com_offset_m: 0.15     # chosen: mid-length, as for the thigh

foot:
  mass_kg: 1.0           # table 4.1
  inertia_kg_m2: 0.03012 # table 4.1
  toe_length_m: 0.15     # table 4.1: sole extends 0.15 m ahead of the ankle
  heel_length_m: 0.10    # table 4.1: and 0.10 m behind it
  # Ankle axis above the sole. The thesis is silent; chosen so that the
  # standing trunk CG height is the thesis's 0.925 m (see trunk.com_offset_m).
  height_m: 0.075
  # Lateral spacing of the inner/outer contact points. Chosen (sagittal model,
  # only needs to keep the foot from rolling visually and to separate the legs).
  width_m: 0.10
  # CoM ahead of the ankle: chosen, middle of the sole (0.15 - 0.10) / 2.
  com_offset_x_m: 0.025
  # CoM height above the sole: chosen, half the ankle height.
  com_height_m: 0.0375
  # Radius of the 4 contact spheres: chosen, small against the foot size.
  contact_radius_m: 0.01

# Lateral distance between the two hip axes. Chosen. In 3D it sets the lateral sway: the CoM
# crosses half of it each step, over a sole 0.10 m wide. With the planar file's 0.20 m the GA's
# nusbip3d_op2 fell after 5 steps (tfs walk --robot nusbip3d --pattern nusbip3d_op2 --v0 0.8,
# 30 s); with 0.16 m it walks the 30 s (41 steps, a one-step limit cycle).
hip_spacing_m: 0.16
frontal:
  trunk_width_m: 0.30      # chosen: hip spacing plus 0.1 m
  inertia:
    # Chosen. Trunk: roll equal to table 4.1's pitch inertia (a trunk as wide as deep in mass
    # distribution), yaw a 0.30 x 0.14 m section, m (w^2 + d^2) / 12 = 0.11, raised to 0.3 for
    # the arms a real trunk carries.
    trunk: {roll_kg_m2: 0.97, yaw_kg_m2: 0.3}
    # Thigh and shank: slender rods (roll = pitch, table 4.1), yaw m r^2 / 2 with r = 0.05 / 0.045 m.
    thigh: {roll_kg_m2: 0.04546, yaw_kg_m2: 0.0075}
    shank: {roll_kg_m2: 0.038, yaw_kg_m2: 0.005}
    # Foot: table 4.1's pitch inertia (0.03012) is far above a 0.25 x 0.10 x 0.075 m block's
    # (0.0052); roll chosen 0.005 and yaw 0.03 so MuJoCo's triangle inequality holds.
    foot: {roll_kg_m2: 0.005, yaw_kg_m2: 0.03}

# Joint ranges, torque limits, damping and armature are not in the thesis
# (its actuators are ideal torque sources; it caps the sum of joint torques
# at 400 N m in section 5.1.3). Chosen values:
joints:
  hip:
    range_rad: [-1.6, 1.0]     # flexion (thigh forward) is negative
    torque_limit_nm: 100.0
    damping_nm_s_rad: 0.1      # small: the thesis models no joint friction
    armature_kg_m2: 0.01       # reflected rotor inertia; also steadies the integrator
  knee:
    range_rad: [0.0, 2.4]      # 0 = full extension, a hard stop
    torque_limit_nm: 100.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.01
  ankle:
    range_rad: [-0.9, 0.9]
    torque_limit_nm: 60.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.005
  # 3D joints: chosen, as the sagittal ones (ranges +-0.5 rad yaw, +-0.6 rad roll).
  hip_yaw:
    range_rad: [-0.5, 0.5]
    torque_limit_nm: 100.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.01
  hip_roll:
    range_rad: [-0.6, 0.6]
    torque_limit_nm: 100.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.01
  ankle_roll:
    range_rad: [-0.6, 0.6]
    torque_limit_nm: 60.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.005

# Controller gains: free-form, not used by the model; the thesis gives none.
# gains:
#   stance_hip_kp: 0.0
