# Issue #11 variant: lighter links, inertias scaled with mass.
# Copy of robots/nusbip.yaml (thesis table 4.1) with only the fields below changed
# (project issue #11 variants); every other field and its source as in nusbip.yaml.
# Changed: trunk.mass_kg = 8.0, thigh.mass_kg = 4.0, shank.mass_kg = 3.0, trunk.inertia_kg_m2 = 0.6, thigh.inertia_kg_m2 = 0.03, shank.inertia_kg_m2 = 0.0225
name: light
trunk:
  mass_kg: 8.0
  length_m: 0.5
  inertia_kg_m2: 0.6
  com_offset_m: 0.25
thigh:
  mass_kg: 4.0
  length_m: 0.3
  inertia_kg_m2: 0.03
  com_offset_m: 0.15
shank:
  mass_kg: 3.0
  length_m: 0.3
  inertia_kg_m2: 0.0225
  com_offset_m: 0.15
foot:
  mass_kg: 1.0
  inertia_kg_m2: 0.03012
  toe_length_m: 0.15
  heel_length_m: 0.1
  height_m: 0.075
  width_m: 0.1
  com_offset_x_m: 0.025
  com_height_m: 0.0375
  contact_radius_m: 0.01
hip_spacing_m: 0.2
joints:
  hip:
    range_rad:
    - -1.6
    - 1.0
    torque_limit_nm: 100.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.01
  knee:
    range_rad:
    - 0.0
    - 2.4
    torque_limit_nm: 100.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.01
  ankle:
    range_rad:
    - -0.9
    - 0.9
    torque_limit_nm: 60.0
    damping_nm_s_rad: 0.1
    armature_kg_m2: 0.005
