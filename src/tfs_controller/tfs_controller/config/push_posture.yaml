# The push posture (core/push_posture.py): a sensed backward push walked as its equivalent up-slope
# through the pattern's slope regressions (thesis 5.3, eqs 5.16-5.17). Every field of
# PushPostureConfig may be set; README "Learning" has what these values walk.
gain: 1.25          # the equivalent slope of gain x f (the observer reads pushes about a fifth low)
filter_s: 0.08      # time constant of the sensed force's first-order filter (s)
threshold_n: 8.0    # a filtered force below this is no push (N)
hold_s: 0.3         # the posture is kept this long after the push is no longer sensed (s)
backward_only: true # forward pushes the basic pattern walks through by itself
