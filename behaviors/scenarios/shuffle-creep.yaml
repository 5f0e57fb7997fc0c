# The seed's combination "in-place shuffle + head reach": slow walking (about 5 mm/s) forward, the head drawn
# toward a target 1 m ahead and the stances' foot placement following the capture point's lead. A head-reach
# weight of 10 creeps less; 30 falls.
description: "in-place shuffle with head reach: creep toward a head target 1 m ahead"
behavior: humanoid
start: {pose: standing, cost: l_stance}
seconds: 12
commands:
  - {set: head_target, value: [1, 0, 1.4]}
  - {weight: l_stance.head_reach, value: 20}
  - {weight: r_stance.head_reach, value: 20}
planning: {max_substep: 0.01, fd_stride: 1, sweeps: 5}
measure: {kind: creep, target: head_target}
pass:
  fell: false
  progress_m: {min: 0.04}
