# The seed's hand reach on the standing cost: the right hand to a target in reach.
description: "standing with right-hand reach: the hand to a target in front at chest height"
behavior: humanoid
start: {pose: standing, cost: stand}
seconds: 5
commands:
  - {set: right_hand_target, value: [0.45, -0.15, 1.2]}
  - {weight: stand.right_hand_reach, value: 10}
# In lockstep an iteration takes 35 ms of robot time, no less than the median `hmpc bench plan --scenario reach`
# measures on 2 vCPU AMD EPYC (28 ms, BENCHMARKS.md).
planning: {max_substep: 0.01, fd_stride: 1, line_search_batch: 2, lockstep_iteration: 0.035}
measure: {kind: reach, target: right_hand_target}
pass:
  fell: false
  hand_error_m: {max: 0.05}
