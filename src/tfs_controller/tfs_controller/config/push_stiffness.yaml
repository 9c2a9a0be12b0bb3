# The push stiffness reflex (core/push_stiffness.py, beyond the thesis): the stance knee's eq 4.3
# gains taken stance_knee_scale times while the push-force observer senses a push. Every field of
# PushStiffnessConfig may be set; README "Learning" has what these values walk.
stance_knee_scale: 1.75  # kp and kd together (kp alone or kd alone did not help, README)
filter_s: 0.08           # time constant of the sensed force's first-order filter (s)
threshold_n: 8.0         # a filtered force below this is no push (N)
hold_s: 0.5              # the stiff knee is kept this long after the push is no longer sensed (s)
