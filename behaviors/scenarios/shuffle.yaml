# The seed's in-place shuffle (section V-B.2): left and right stance, each handing over to the other after 800 ms.
description: "in-place shuffle: left and right stance every 800 ms"
behavior: humanoid
start: {pose: standing, cost: l_stance}
seconds: 6
# Single support holds only with 10 ms dynamics, every knot differentiated and up to 5 sweeps per iteration.
planning: {max_substep: 0.01, fd_stride: 1, sweeps: 5}
measure: {kind: shuffle}
pass:
  fell: false
  single_support_phases: {min: 6}
