# Fujitsu HOAP-I, 3D (issue #12; thesis chapters 6-7). HOAP-I is not tabulated in the thesis.
# Public Fujitsu HOAP-1 spec: 48 cm tall, 6 kg, 20 DOF (6 per leg). Link lengths and the mass
# split come from HOAP-2's public simulation model (Webots Hoap2.proto, 7.16 kg in all;
# reading-notes section 4), masses scaled to 6 kg by 6 / 7.16 = 0.838. The sagittal numbers are
# those of examples/hoap_planar.yaml (same derivation, repeated here so the file stands alone):
#   thigh = 0.17 x 0.838 = 0.1425 kg, shank = 0.29 x 0.838 = 0.243 kg,
#   foot  = (ankle 0.17 + foot 0.16) x 0.838 = 0.2765 kg (the ankle block sits below the ankle
#           pitch and roll axes and moves with the foot),
#   hip block (yaw 0.039 + block 0.439 = 0.48 x 0.838 = 0.40 kg a leg) lumped in the trunk:
#   trunk = 6 - 2 x (0.1425 + 0.243 + 0.2765) = 4.676 kg ("the rest", arms and head lumped in).
# Sagittal inertias m l^2 / 12 (uniform links). Roll and yaw inertias: chosen, uniform solids
# (below). Joints: 9 N m each (HOAP-2 model value, not a spec).
name: hoap1
model: 3d
trunk:
  mass_kg: 4.676
  length_m: 0.245          # chosen: 0.48 m overall - 0.235 m of leg (0.10 + 0.10 + 0.035)
  inertia_kg_m2: 0.02339   # pitch: 4.676 x 0.245^2 / 12
  com_offset_m: 0.1225     # chosen: mid-length
thigh:
  mass_kg: 0.1425          # HOAP-2 0.173 (rounded 0.17) x 0.838
  length_m: 0.10           # HOAP-2 model
  inertia_kg_m2: 0.0001188 # m l^2 / 12
  com_offset_m: 0.05
shank:
  mass_kg: 0.243           # HOAP-2 0.286 (rounded 0.29) x 0.838
  length_m: 0.10           # HOAP-2 model
  inertia_kg_m2: 0.0002025 # m l^2 / 12
  com_offset_m: 0.05
foot:
  mass_kg: 0.2765          # (ankle 0.17 + foot 0.16) x 0.838
  inertia_kg_m2: 0.0002318 # pitch: m (0.094^2 + 0.035^2) / 12
  toe_length_m: 0.055      # sole 0.094 m long (HOAP-2 model); ankle 55 / 39 mm from toe / heel (chosen)
  heel_length_m: 0.039
  height_m: 0.035          # HOAP-2 model: ankle about 0.035 m above the sole
  width_m: 0.062           # HOAP-2 model sole width
  com_offset_x_m: 0.008    # chosen: middle of the sole (0.055 - 0.039) / 2
  com_height_m: 0.0175     # chosen: half the ankle height
  contact_radius_m: 0.004  # chosen: small against the foot
hip_spacing_m: 0.078       # HOAP-2 model: hip axes 0.078 m apart
frontal:
  trunk_width_m: 0.16      # chosen: the hip spacing plus the hip blocks (HOAP-1 photos: about as wide as deep x 1.6)
  inertia:
    # Chosen: uniform solids. Trunk: a 0.245 x 0.16 x 0.10 m box (height x width x depth):
    # roll m (h^2 + w^2) / 12, yaw m (w^2 + d^2) / 12.
    trunk: {roll_kg_m2: 0.03337, yaw_kg_m2: 0.01387}
    # Thigh and shank: slender rods (roll = pitch), yaw m r^2 / 2 with r = 0.02 m.
    thigh: {roll_kg_m2: 0.0001188, yaw_kg_m2: 0.0000285}
    shank: {roll_kg_m2: 0.0002025, yaw_kg_m2: 0.0000486}
    # Foot: a 0.094 x 0.062 x 0.035 m block: roll m (w^2 + h^2) / 12, yaw m (l^2 + w^2) / 12.
    foot: {roll_kg_m2: 0.0001168, yaw_kg_m2: 0.0002922}
# Ranges: chosen, as hoap_planar for the sagittal joints; +-0.6 rad of roll, +-0.5 of yaw.
# Damping and armature: as hoap_planar (chosen; see its notes: a 1e-3 kg m^2 reflected rotor
# inertia keeps the loaded knee on its stop).
joints:
  hip:
    range_rad: [-1.6, 1.0]
    torque_limit_nm: 9.0
    damping_nm_s_rad: 0.005
    armature_kg_m2: 0.001
  knee:
    range_rad: [0.0, 2.4]
    torque_limit_nm: 9.0
    damping_nm_s_rad: 0.005
    armature_kg_m2: 0.001
  ankle:
    range_rad: [-0.9, 0.9]
    torque_limit_nm: 9.0
    damping_nm_s_rad: 0.005
    armature_kg_m2: 0.001
  hip_yaw:
    range_rad: [-0.5, 0.5]
    torque_limit_nm: 9.0
    damping_nm_s_rad: 0.005
    armature_kg_m2: 0.001
  hip_roll:
    range_rad: [-0.6, 0.6]
    torque_limit_nm: 9.0
    damping_nm_s_rad: 0.005
    armature_kg_m2: 0.001
  ankle_roll:
    range_rad: [-0.6, 0.6]
    torque_limit_nm: 9.0
    damping_nm_s_rad: 0.005
    armature_kg_m2: 0.001
# Sagittal gains: those `tfs fit src/mujoco_bridge/mujoco_bridge/robots/examples/hoap_planar.yaml
# --terrain flat --seed 0 --optimizer cmaes` found (gain search) for the planar HOAP-size robot, whose
# sagittal numbers are hoap1's. The frontal gains (eqs 6.4-6.7) follow walking3d's rule.
gains:
  stance_pitch_kp_nm_rad: 33.572567
  stance_pitch_kd_nm_s_rad: 7.618525
  stance_knee_kp_nm_rad: 17.898149
  stance_knee_kd_nm_s_rad: 1.101197
  stance_ankle_kp_nm_rad: 64.432865
  stance_ankle_kd_nm_s_rad: 6.635042
  swing_hip_kp_nm_rad: 23.584799
  swing_hip_kd_nm_s_rad: 0.617943
  swing_knee_kp_nm_rad: 3.898258
  swing_knee_kd_nm_s_rad: 0.682348
  swing_ankle_kp_nm_rad: 2.091737
  swing_ankle_kd_nm_s_rad: 0.020429
gains_source: "tfs fit (search) of examples/hoap_planar.yaml"
