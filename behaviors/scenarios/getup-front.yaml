# The seed's getting up (section V-C.1), from the front: all fours, kneel, crouch, stand.
description: "get up from lying on the front: all fours, kneel, crouch, stand"
behavior: humanoid
start: {pose: lying_on_front, cost: lying}
seconds: 10
# In lockstep an iteration takes 5 ms of robot time: with 20 ms the robot does not get past the bear stance.
# Every knot differentiated and the line search two rollouts at a time, as standing plans. The costs on the
# feet plan in 10 ms substeps of their own (the `upright` class in behaviors/humanoid.yaml).
planning: {fd_stride: 1, line_search_batch: 2, lockstep_iteration: 0.005}
measure: {kind: get_up}
pass:
  stood_up: true
  time_to_stand_s: {max: 10}
  standing_at_end: true
