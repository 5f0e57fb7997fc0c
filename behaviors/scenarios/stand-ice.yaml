description: standing with the right foot on ice (friction 0.05), pushed 60 N from three sides
behavior: stand
start: {pose: standing}
seconds: 6
pushes:
  - {at: 1, force: 60, direction: [0, -1]}
  - {at: 3, force: 60, direction: [1, 0]}
  - {at: 5, force: 60, direction: [0, 1]}
ground_patches:
  - {center: [0.03, -0.11], half_size: [0.3, 0.09], friction: 0.05}
planning: {max_substep: 0.01, fd_stride: 1, line_search_batch: 2, lockstep_iteration: 0.03}
pass:
  fell: false
