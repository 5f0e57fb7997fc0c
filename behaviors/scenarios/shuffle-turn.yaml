# The seed's combination "in-place shuffle + face look-at": gradual turning. The stances' orientation term and
# the face look-at both pull toward the target.
description: "in-place shuffle with face look-at: turn gradually toward a target 90 degrees to the left"
behavior: humanoid
start: {pose: standing, cost: l_stance}
seconds: 8
commands:
  - {set: look_target, value: [0, 5, 1.4]}
  - {weight: l_stance.face_look_at, value: 1}
  - {weight: r_stance.face_look_at, value: 1}
planning: {max_substep: 0.01, fd_stride: 1, sweeps: 5}
measure: {kind: turn, target: look_target}
pass:
  fell: false
  final_heading_error_deg: {max: 50}
