# Planar (sagittal) robot of HOAP-I size (issue #11). HOAP-I is not tabulated in the
# thesis; public Fujitsu HOAP-1 spec: 48 cm, 6 kg. Link lengths and the mass split come
# from HOAP-2's public simulation model (Webots Hoap2.proto, 7.16 kg in all; reading-notes
# section 4), masses scaled by 6 / 7.16 = 0.838.
# Per leg HOAP-2: hip yaw 0.039 + hip block 0.439 (= 0.48), thigh 0.173, shank 0.286,
# ankle 0.171, foot 0.157 kg. Mapping to the planar model:
#   thigh = 0.17 * 0.838 = 0.1425 kg, shank = 0.29 * 0.838 = 0.243 kg,
#   foot  = (ankle 0.17 + foot 0.16) * 0.838 = 0.2765 kg (the ankle block sits below the
#           ankle pitch axis and pitches with the foot),
#   hip block (0.48 * 0.838 = 0.40 kg a leg) is above the hip pitch axis: trunk.
#   trunk = 6 - 2 * (0.1425 + 0.243 + 0.2765) = 4.676 kg ("the rest").
# Inertias m l^2 / 12 (uniform links; foot: uniform block of sole length x ankle height).
name: hoap_planar
trunk:
  mass_kg: 4.676
  # chosen: 0.48 m overall - 0.235 m of leg (0.10 + 0.10 + 0.035) = 0.245 m
  length_m: 0.245
  inertia_kg_m2: 0.02339   # 4.676 * 0.245^2 / 12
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
  inertia_kg_m2: 0.0002318 # m (0.094^2 + 0.035^2) / 12
  toe_length_m: 0.055      # sole 0.094 m long (HOAP-2 model); ankle 55 / 39 mm from toe / heel (chosen)
  heel_length_m: 0.039
  height_m: 0.035          # HOAP-2 model: ankle about 0.035 m above the sole
  width_m: 0.062           # HOAP-2 model sole width
  com_offset_x_m: 0.008    # chosen: middle of the sole (0.055 - 0.039) / 2
  com_height_m: 0.0175     # chosen: half the ankle height
  contact_radius_m: 0.004  # chosen: small against the foot
hip_spacing_m: 0.078       # HOAP-2 model: hip axes 0.078 m apart
# Torque limits: 9 N m per joint (HOAP-2 model value, not a spec). Ranges as nusbip.
# Damping: nusbip's 0.1 scaled down (chosen): torque scale M g L is 18x smaller (11.8 vs 212 N m).
# Armature (reflected rotor inertia, chosen): HOAP's joints are small DC motors behind ~100:1
# gears; a rotor of ~1e-7 kg m^2 (e.g. a 17 mm coreless motor, 0.9 g cm^2) times 100^2 gives
# ~1e-3 kg m^2, 3-8x the thigh/shank link inertias. With 1e-4 instead, MuJoCo's soft knee
# stop (default solreflimit) let the loaded stance knee hyperextend 0.08-0.15 rad and the
# robot fell in < 1 s (issue #11 notes); at 1e-3 it walks.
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
