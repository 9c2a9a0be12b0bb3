# The stride-frequency agent (thesis 5.1.1, table 5.2); every field of StrideAgentConfig may be set.
# Table 5.2's values where it gives them; the rest are our readings (core/stride_agent.py).
omega_min_rad_s: 2.9
omega_max_rad_s: 7.0
omega_step_rad_s: 0.001
width_theta_p_rad: 0.02
width_v_p_mps: 0.1
width_f_t_n: 0.1
width_omega_rad_s: 0.1
layers: 128
alpha: 0.25
gamma: 0.5
