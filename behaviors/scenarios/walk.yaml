# The seed's walking (section V-B.3): the four-state cycle of steps and stances to a goal, then standing.
description: walk to a goal 3 m ahead, then stand
behavior: humanoid
start: {pose: standing, cost: walk}
seconds: 20
commands:
  - {set: goal, value: [3, 0, 0]}
# Single support, as the shuffle plans it. In lockstep an iteration takes 5 ms of robot time: the walk reaches
# its goal only with a fresh plan that often (with 10 ms it falls after about 14 s, with 20 ms after about 6 s),
# a planner far faster than a 2-core machine's.
planning: {max_substep: 0.01, fd_stride: 1, sweeps: 5, lockstep_iteration: 0.005}
measure: {kind: walk, target: goal}
pass:
  fell: false
  reached_goal: true
  goal_error_m: {max: 0.3}
  time_to_goal_s: {max: 7.5}
