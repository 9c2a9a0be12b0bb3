# The frontal balance agents (thesis 6.3.1 table 6.2, strategy c1; 7.2 table 7.1, strategy phi).
# Every field of BalanceAgentConfig (core/balance_agent.py) may be set, in `common` or per strategy.
common:
  action_step: 0.001
  width_theta_rad: 0.02
  width_theta_dot_rad_s: 0.2
  width_action: 0.01
  layers: 128
  alpha: 0.25
  r1: 2.5
  # eq 6.13's bounds: from our pre-learning search (`tfs train balance --prelearn`), not the
  # thesis's 0.01 rad / 0.2 rad/s, which mark most of this robot's basic steps as failures.
  bound_theta_rad: 0.05
  bound_theta_dot_rad_s: 0.4
  fail_reward: -5.0
  # learning off: the greedy choice among actions at least this much of whose CMAC fields are
  # trained (else the basic pattern's). 0.5 let once-tried large actions through (the shipped phi
  # policy fell at 120 s after phi 0.032, tried once); 0.95 walks the same weights 300 s.
  known_fraction: 0.95
c1:
  action_max: 0.02   # d c1 in {0.001 n : -0.02 <= 0.001 n <= 0.02} (table 6.2)
phi:
  action_max: 0.05   # phi in {0.001 n : -0.05 <= 0.001 n <= 0.05} (table 7.1)
