# The seed's combination "stand + hand reach forces a step toward a target out of reach": `stand` hands over
# to the walking cycle while the target is more than 0.65 m from the centre of mass. The arm is 0.62 m from
# shoulder to hand, so a hand within 2 cm of a target 1 m ahead has stepped toward it.
description: "standing with right-hand reach to a target 1 m ahead, out of reach: step toward it"
behavior: humanoid
start: {pose: standing, cost: stand}
seconds: 6
commands:
  - {set: right_hand_target, value: [1.0, -0.15, 1.2]}
  - {weight: stand.right_hand_reach, value: 10}
# The steps are single support: planned as walk.yaml plans them.
planning: {max_substep: 0.01, fd_stride: 1, sweeps: 5, lockstep_iteration: 0.005}
measure: {kind: reach, target: right_hand_target}
pass:
  fell: false
  hand_error_m: {max: 0.02}
