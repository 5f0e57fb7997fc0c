# The seed's combination "standing + face look-at": in-place turning toward a wide look-at offset.
description: "standing with face look-at: turn to a target 90 degrees to the left"
behavior: humanoid
start: {pose: standing, cost: stand}
seconds: 8
commands:
  - {set: look_target, value: [0, 5, 1.4]}
  - {weight: stand.face_look_at, value: 1}
  # face_forward (torso, pelvis and feet aligned) is lifted so that the body may twist; at 0.5 the robot
  # sometimes falls.
  - {weight: stand.face_forward, value: 0}
# In lockstep an iteration takes 35 ms of robot time, no less than the median `hmpc bench plan --scenario turn`
# measures on 2 vCPU AMD EPYC (30 ms, BENCHMARKS.md).
planning: {max_substep: 0.01, fd_stride: 1, line_search_batch: 2, lockstep_iteration: 0.035}
measure: {kind: turn, target: look_target}
pass:
  fell: false
  final_heading_error_deg: {max: 10}
