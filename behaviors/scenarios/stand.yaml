# The seed's standing (section V-B.1), pushed from random directions: the main job of scripts/demo.sh.
description: stand on both feet, pushed every 2 s
behavior: stand
start: {pose: standing}
seconds: 10
pushes: {every: 2, force: 50, duration: 0.1}
# 10 ms dynamics and every knot differentiated: with one Euler step per knot interval and every other knot's
# derivatives interpolated, some pushes topple the robot. The line search rolls its steps out two at a time:
# most iterations take one of the first two, so an iteration costs less. In lockstep an iteration takes 30 ms
# of robot time: `hmpc bench plan --scenario stand` measures a median of 23-26 ms on 2 vCPU AMD EPYC
# (BENCHMARKS.md), and a lockstep run charges no less than that.
planning: {max_substep: 0.01, fd_stride: 1, line_search_batch: 2, lockstep_iteration: 0.03}
pass:
  fell: false
