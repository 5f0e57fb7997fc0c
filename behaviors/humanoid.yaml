# The seed's behaviors (section V) for MuJoCo's humanoid, as the class hierarchy of section IV-B:
#
#   common (V-A regularizers, V-D subtasks at weight 0)
#     standing (V-B.1) ........ stand (-> the walking cycle while a hand target is out of reach)
#     single_support (V-B.2) .. l_stance <-> r_stance (the in-place shuffle, every 800 ms)
#       walking (V-B.3) ....... walk -> left_stance -> right_step -> right_stance -> left_step -> left_stance ...
#                                 a stance near the goal -> halt -> stand
#     getting_up (V-C.1) ...... poses on_the_ground, on_all_fours, bear_stance, fold; costs from the front:
#                                 lying (face down) -> all_fours -> kneel (bear stance) -> crouch (fold) -> stand
#                               from the back:
#                                 lying (on the back) -> roll_over -> prone -> push_up (a plank)
#                                 -> kneel_from_back (bear stance) -> crouch_from_back (fold) -> stand; a push-up
#                                 that does not rise -> all_fours_from_back -> kneel_from_back; on the back again
#                                 before the bear stance -> roll_over
#
# Sizes: Atlas stood its pelvis at about 0.9 m and its torso at 1.2 m; this humanoid's torso stands at 1.28 m with
# straight legs, its feet 0.2 m apart. The seed's numbers are kept where they are relative (the 10 cm swing-foot
# clearance, the 800 ms shuffle) and scaled by about 1.05 where they are heights.
robot: humanoid/humanoid.xml
default_cost: stand
# The one-sided costs are written once: their mirror images swap left and right and flip the lateral direction.
mirror: {swap: [[left_, right_], [l_, r_]], negate: [lateral]}
description: Stand, shuffle, walk, turn, reach and get up.

parameters:
  stand_height: {value: 1.25, unit: m, min: 0.5, max: 1.6, description: torso height when standing}
  look_target: {value: [5, 0, 1.4], type: position, unit: m, description: face look-at and orientation target}
  head_target: {value: [1, 0, 1.4], type: position, unit: m, description: reach head-target}
  right_hand_target: {value: [0.4, -0.2, 1.1], type: position, unit: m}
  left_hand_target: {value: [0.4, 0.2, 1.1], type: position, unit: m}
  # The forearm's direction for the hand-orientation terms (the hands are spheres: the forearm orients them).
  right_hand_direction: {value: [1, 0, 0], type: vector}
  left_hand_direction: {value: [1, 0, 0], type: vector}
  goal: {value: [3, 0, 0], type: position, unit: m, description: where walking ends}
  step_length: {value: 0.24, unit: m, min: 0, max: 0.5, description: how far ahead of the stance foot a step lands}
  step_width: {value: 0.15, unit: m, min: 0.05, max: 0.4, description: how far beside the stance foot a step lands}
  step_clearance: {value: 0.08, unit: m, min: 0, max: 0.3, description: swing foot height in a step}
  walk_height: {value: 1.15, unit: m, min: 0.5, max: 1.6, description: torso height when walking}
  foot_target: {value: [0, 0, 0], type: position, unit: m, description: "swing foot target, set on each step"}
  shuffle_clearance: {value: 0.1, unit: m, min: 0, max: 0.3, description: swing foot above the stance foot}
  shuffle_width: {value: 0.15, unit: m, min: 0.05, max: 0.4, description: swing foot beside the stance foot}
  shuffle_placement_gain: {value: 6, min: 0, max: 20, description: "swing foot ahead of the stance foot per metre of the capture point's lead"}

residuals:
  right_foot_centre: pos(right_foot) + 0.035 * axis_x(right_foot)
  left_foot_centre: pos(left_foot) + 0.035 * axis_x(left_foot)
  feet_midpoint: 0.5 * (right_foot_centre + left_foot_centre)
  # Where the centre of mass would come to rest as a linear inverted pendulum of the standing height (0.85 m):
  # com + v sqrt(h / g). Balance measured here sees a fall coming before the centre of mass has moved.
  capture_point: subtree_com(torso) + 0.29 * subtree_linvel(torso)
  # The swing foot's lift in a shuffle stance, 0 to 1 over the stance's 0.8 s: down, up from 0.1 s to 0.3 s,
  # down again from 0.6 s to 0.75 s.
  swing_lift: clamp(min((time_in_cost - 0.1) / 0.2, (0.75 - time_in_cost) / 0.15), 0, 1)
  # The swing foot's lift in a walking step, 0 to 1 over the step's 0.4 s: up by 0.096 s, down from 0.264 s to
  # 0.368 s, so that it lands before the stance state takes over. Longer steps walk slower; 0.4 s steps need the
  # planner's 10 ms substeps and several sweeps per iteration to hold single support.
  step_lift: clamp(min(time_in_cost / 0.096, (0.368 - time_in_cost) / 0.104), 0, 1)
  # The landing's share of a walking step, 0 to 1 from 0.25 s to 0.35 s: the touchdown term's weight. A foot held
  # to the target over the whole step lands short of it: the early error, with the foot behind the stance foot,
  # dominates that term, and landing short is cheap.
  landing_phase: clamp((time_in_cost - 0.25) / 0.1, 0, 1)
  # How far the capture point leads a step, as a fraction of the way from the stance foot to foot_target: 0 when
  # the step starts, growing to 0.38 when the step ends (0.4 s). The robot falls toward where its foot will land
  # instead of stopping over the stance foot at every step.
  step_lead: 0.38 * clamp(time_in_cost / 0.4, 0, 1)
  # The robot's left in the ground plane, from the torso's heading.
  lateral: cross([0, 0, 1], heading(torso))
  # Unit direction from the torso to the look-at target, in the ground plane.
  to_look_target: normalize((look_target - pos(torso)).xy)
  # The torso's height as the fall exit of the costs on their feet reads it: 0.3 m above the torso on entering a
  # cost, coming down to it over the first 0.2 s, so that a get-up's `stand` may rise from a fold whose torso is
  # still low.
  torso_height_after_entry: pos(torso).z + 0.3 * clamp(1 - time_in_cost / 0.2, 0, 1)
  # The get-up's hand-overs, shared by the front's costs and the back's: how far the robot is from all fours
  # (knees down, torso at 0.55 m), from the bear stance (feet down, pelvis at 0.75 m), and from balance over
  # the feet (capture point and centre of mass).
  all_fours_offset: "[pos(right_shin).z - 0.08, pos(left_shin).z - 0.08, pos(torso).z - 0.55]"
  # A foot's centre height with its sole flat on the floor: the radius of the foot's capsules.
  sole_height: 0.027
  # The soles' heights over the floor (0 with both soles down).
  feet_height: "[right_foot_centre.z - sole_height, left_foot_centre.z - sole_height]"
  # The get-up aims its feet a little above the floor: a bear stance and a fold stand on soles that roll onto
  # their edges. Aimed at the floor itself (no lift), the back's get-up stands at fewer seeds (BENCHMARKS.md).
  getup_feet_lift: 0.003
  getup_feet_height: "[right_foot_centre.z - (sole_height + getup_feet_lift), left_foot_centre.z - (sole_height + getup_feet_lift)]"
  bear_stance_offset: "[getup_feet_height, pos(pelvis).z - 0.75]"
  balance_offset: "[(capture_point - feet_midpoint).xy, 1.33 * (subtree_com(torso) - feet_midpoint).xy]"
  # The back's get-up: the pelvis under its floor of 0.35 m (0 above it), and "on the back with the pelvis down"
  # (above 0 when the torso's forward axis points up and the pelvis is under 0.3 m).
  pelvis_below_floor: min(pos(pelvis).z - 0.35, 0)
  # Face down: the torso's and the pelvis's forward axes down (0 when they point straight down).
  face_down_axes: "[axis_x(torso).z + 1, axis_x(pelvis).z + 1]"
  # The hands' heights over the floor (their spheres touch it at 0.04 m).
  hands_height: "[pos(right_hand).z - 0.05, pos(left_hand).z - 0.05]"
  # A push-up plank, face down on the hands: the torso and the pelvis at 0.42 m, as a get-up from the front starts.
  plank_offset: "[pos(torso).z - 0.42, pos(pelvis).z - 0.42]"
  back_down: min(axis_x(torso).z - 0.5, 0.3 - pos(pelvis).z)

classes:
  common:
    abstract: true
    description: Regularizers every behavior has (V-A), and the subtasks the operator raises (V-D).
    terms:
      joint_torques: {residual: ctrl, norm: quadratic, weight: 0.1}
      joint_velocities: {residual: "qvel[6:]", norm: quadratic, weight: 0.02}
      pelvis_angular_velocity: {residual: angvel(pelvis), norm: quadratic, weight: 0.5}
      head_acceleration: {residual: linacc(head), norm: quadratic, weight: 0.005}
      # V-D: every cost has these at weight 0 until the operator raises them.
      face_look_at:
        residual: heading(torso).xy - to_look_target
        norm: {type: smooth_abs, a: 0.1}
        weight: {value: 0, max: 100}
        dormant: true
      right_hand_look_at:
        residual: axis_x(head) - normalize(pos(right_hand) - pos(head))
        norm: {type: smooth_abs, a: 0.1}
        weight: {value: 0, max: 100}
        dormant: true
      left_hand_look_at:
        residual: axis_x(head) - normalize(pos(left_hand) - pos(head))
        norm: {type: smooth_abs, a: 0.1}
        weight: {value: 0, max: 100}
        dormant: true
      head_reach:
        residual: pos(head) - head_target
        norm: {type: smooth_abs, a: 0.05}
        weight: {value: 0, max: 200}
        dormant: true
      right_hand_reach:
        residual: pos(right_hand) - right_hand_target
        norm: {type: smooth_abs, a: 0.05}
        weight: {value: 0, max: 200}
        dormant: true
      left_hand_reach:
        residual: pos(left_hand) - left_hand_target
        norm: {type: smooth_abs, a: 0.05}
        weight: {value: 0, max: 200}
        dormant: true
      right_hand_orientation:
        residual: normalize(pos(right_hand) - pos(right_lower_arm)) - right_hand_direction
        norm: {type: smooth_abs, a: 0.1}
        weight: {value: 0, max: 100}
        dormant: true
      left_hand_orientation:
        residual: normalize(pos(left_hand) - pos(left_lower_arm)) - left_hand_direction
        norm: {type: smooth_abs, a: 0.1}
        weight: {value: 0, max: 100}
        dormant: true

  upright:
    extends: common
    abstract: true
    description: What every cost on its feet shares (V-B).
    # Balance on the feet is planned in 10 ms dynamics substeps (the knot intervals run to 36 ms). The scenarios
    # on their feet set this for the whole planner; the get-ups plan their poses on the ground in whole intervals,
    # which they need, and without this their `stand` plans on coarse dynamics too, and a robot that has risen can
    # walk off and fall.
    planning: {max_substep: 0.01}
    terms:
      stand_upright:
        residual: "[axis_z(torso) - [0, 0, 1], axis_z(right_foot) - [0, 0, 1], axis_z(left_foot) - [0, 0, 1]]"
        norm: {type: smooth_abs, a: 0.1}
        weight: 10
      stand_height:
        residual: pos(torso).z - stand_height
        norm: {type: smooth_abs, a: 0.2}
        weight: 100
      com_velocity: {residual: subtree_linvel(torso).xy, norm: quadratic, weight: 10}
    # A torso below 0.6 m has fallen (it stands at 1.25 m, walks at 1.15 m, kneels at 0.8 m): the robot hands
    # over to getting up instead of balancing or stepping on. In a cost's first 0.2 s the exit reads the torso
    # up to 0.3 m higher (`torso_height_after_entry`): the get-up hands `stand` a torso still rising from the fold
    # through 0.5 m, which would be taken for fallen at once, while a fold collapsed onto the head (the torso under
    # 0.3 m) is not spared. Each cost's own transitions come first; they fire at most once in 0.1 s, so a fall is
    # caught within a control cycle of the torso's passing 0.6 m, or 0.2 s after entering a cost. It is not predicted:
    # in the horizon `lying` would be cheaper for a fallen robot than the cost it left, which would make a fall
    # look like a way out to the plan; the plan keeps the cost on its feet and fights the fall to the end.
    transitions:
      - to: lying
        when: {residual: torso_height_after_entry, norm: value, below: 0.6}
        predict: false

  standing:
    extends: upright
    abstract: true
    description: Balance over both feet (V-B.1); see stand.yaml for why support_centre stands in for static stability.
    terms:
      static_stability:
        residual: segment_offset_xy(subtree_com(torso), right_foot_centre, left_foot_centre)
        norm: {type: smooth_abs, a: 0.1}
        weight: 0
        dormant: true
      support_centre:
        residual: (subtree_com(torso) - feet_midpoint).xy
        norm: {type: smooth_abs, a: 0.1}
        weight: 50
      face_forward:
        residual: "[axis_x(torso).xy - axis_x(pelvis).xy, axis_x(torso).xy - axis_x(right_foot).xy,
                    axis_x(torso).xy - axis_x(left_foot).xy]"
        norm: {type: smooth_abs, a: 0.1}
        weight: 5

  # Standing + hand reach (V-D): a hand target out of reach forces steps toward it. While the operator weighs a
  # hand's reach and its target is more than 0.65 m from the centre of mass in the ground plane (shoulder to
  # hand is 0.62 m, the shoulder 0.17 m beside the torso), `stand` hands over to the walking cycle with the goal
  # 0.4 m short of the target, on the line from the centre of mass; the walk halts with the centre of mass within
  # 0.3 m of the goal, and `stand` takes over again with the target in reach. A goal at the target carries the
  # body almost under it, and the hand misses by centimetres; a goal much shorter leaves `halt` too little room.
  # The first left_stance holds the left foot where it is.
  # Standing alone never steps: the standing costs have no term that makes a step pay.
  stand:
    extends: standing
    description: Stand still and recover from pushes; step toward a hand target out of reach.
    transitions:
      - to: left_stance
        when: {residual: (right_hand_target - subtree_com(torso)).xy, norm: l2, above: 0.65}
        enabled_by: right_hand_reach
        after: 0.5
        alter: {goal: "right_hand_target - 0.4 * normalize(right_hand_target - subtree_com(torso))", foot_target: left_foot_centre}
      - to: left_stance
        when: {residual: (left_hand_target - subtree_com(torso)).xy, norm: l2, above: 0.65}
        enabled_by: left_hand_reach
        after: 0.5
        alter: {goal: "left_hand_target - 0.4 * normalize(left_hand_target - subtree_com(torso))", foot_target: left_foot_centre}

  single_support:
    extends: upright
    abstract: true
    description: The in-place shuffle (V-B.2); the stance classes below say which foot carries the robot.
    terms:
      # Feet and pelvis turn with the torso, which turns toward the look-at target.
      orientation_to_target:
        residual: heading(torso).xy - to_look_target
        norm: {type: smooth_abs, a: 0.1}
        weight: 2
      feet_forward:
        residual: "[axis_x(torso).xy - axis_x(right_foot).xy, axis_x(torso).xy - axis_x(left_foot).xy]"
        norm: {type: smooth_abs, a: 0.1}
        weight: 5

  l_stance:
    extends: single_support
    description: Stand on the left foot, the right foot lifted 10 cm above it.
    terms:
      single_leg_stability: {residual: (capture_point - left_foot_centre).xy, norm: {type: smooth_abs, a: 0.03}, weight: 150}
      stance_down: {residual: left_foot_centre.z - sole_height, norm: {type: smooth_abs, a: 0.02}, weight: 50}
      # The centre of mass goes over the stance foot, not the foot under the centre of mass.
      stance_still: {residual: linvel(left_foot), norm: {type: smooth_abs, a: 0.05}, weight: 50}
      # Both feet stay down for the first 0.1 s (the centre of mass moves over), the foot rises by 0.3 s, and it
      # is down again by 0.75 s, ready to carry the next stance.
      swing_height:
        residual: right_foot_centre.z - left_foot_centre.z - swing_lift * shuffle_clearance
        norm: {type: smooth_abs, a: 0.05}
        weight: 30
      # The swing foot stays beside the stance foot (the hips' width to its right), ready to land, and ahead of
      # it by shuffle_placement_gain times the capture point's lead along the heading (behind when it lags):
      # the foot lands where balance is heading, and a pull forward (head reach) becomes a creep.
      swing_beside:
        residual: "(right_foot_centre - left_foot_centre + shuffle_width * lateral
                    - shuffle_placement_gain * dot(capture_point - left_foot_centre, heading(torso)) * heading(torso)).xy"
        norm: {type: smooth_abs, a: 0.05}
        weight: 20
    transitions:
      - {to: r_stance, after: 0.8}

  r_stance:
    mirror_of: l_stance
    description: The mirror of l_stance.

  # Both feet down, still and level: what the walk's double-support costs (the stances, the halt) share.
  feet_planted:
    abstract: true
    terms:
      feet_down: {residual: feet_height, norm: {type: smooth_abs, a: 0.02}, weight: 50}
      feet_still: {residual: "[linvel(right_foot), linvel(left_foot)]", norm: {type: smooth_abs, a: 0.05}, weight: 50}
      feet_flat: {residual: "[axis_z(right_foot).xy, axis_z(left_foot).xy]", norm: {type: smooth_abs, a: 0.05}, weight: 30}

  walking:
    extends: upright
    abstract: true
    description: Walking (V-B.3); every state heads for the goal, and a stance near it hands over to standing.
    # The torso walks 10 cm lower than it stands: with straight legs a foot cannot land a step ahead.
    remove: [stand_height]
    terms:
      stand_height:
        residual: pos(torso).z - walk_height
        norm: {type: smooth_abs, a: 0.2}
        weight: 100
      heading_to_goal:
        residual: heading(torso).xy - normalize((goal - pos(torso)).xy)
        norm: {type: smooth_abs, a: 0.1}
        weight: 3
      feet_forward:
        residual: "[axis_x(torso).xy - axis_x(right_foot).xy, axis_x(torso).xy - axis_x(left_foot).xy]"
        norm: {type: smooth_abs, a: 0.1}
        weight: 5

  # A step is a shuffle stance whose swing foot goes to foot_target: the capture point held over the stance foot
  # and drawn step_lead of the way toward the target, the stance foot down and still, the swing foot lifted by a
  # profile that lands it before the step ends, and held firmly on the target as it lands. With that pull the
  # lift's weight is 50: at 30 the plan sometimes slides the foot along the ground to its target instead of
  # lifting it, and the robot stumbles.
  # `feet_flat` keeps the stance foot's sole level and levels the swing foot's as it lands (its z axis upright;
  # the `upright` class asks this at weight 10 together with the torso's): without it some steps land on a toe or
  # an edge, which is how a walk's falls begin. The stances and `halt` keep both soles level the same way.
  right_step:
    extends: walking
    description: Left foot carries the robot; the right foot swings to foot_target and lands there.
    terms:
      stance_stability: {residual: "(capture_point - left_foot_centre - step_lead * (foot_target - left_foot_centre)).xy", norm: {type: smooth_abs, a: 0.03}, weight: 150}
      stance_down: {residual: left_foot_centre.z - sole_height, norm: {type: smooth_abs, a: 0.02}, weight: 50}
      stance_still: {residual: linvel(left_foot), norm: {type: smooth_abs, a: 0.05}, weight: 50}
      swing_height:
        residual: right_foot_centre.z - left_foot_centre.z - step_lift * step_clearance
        norm: {type: smooth_abs, a: 0.05}
        weight: 50
      swing_to_target: {residual: (right_foot_centre - foot_target).xy, norm: {type: smooth_abs, a: 0.05}, weight: 60}
      touchdown: {residual: "landing_phase * (right_foot_centre - foot_target).xy", norm: {type: smooth_abs, a: 0.03}, weight: 100}
      feet_flat: {residual: "[axis_z(left_foot).xy, landing_phase * axis_z(right_foot).xy]", norm: {type: smooth_abs, a: 0.05}, weight: 30}
    transitions:
      - {to: right_stance, after: 0.4}

  # A stance is double support: the capture point moves onto the foot that just landed, which stays on its
  # target (without `landed` the plan lands the foot short, where the transfer is cheaper), both feet down and
  # still. It hands over to the next step when the capture point is over the new stance foot (after 0.02 s at
  # least, 0.4 s at most: after 0.4 s steps the capture point is there almost at once, and a longer minimum only
  # slows the walk), and to `halt` once the centre of mass is within 0.3 m of the goal. Only a stance stops the
  # walk: a step handed to `stand` has a foot in the air, and the robot staggers on.
  right_stance:
    extends: walking
    mixins: [feet_planted]
    description: Both feet down; the centre of mass moves onto the right foot.
    terms:
      transfer: {residual: (capture_point - right_foot_centre).xy, norm: {type: smooth_abs, a: 0.03}, weight: 150}
      landed: {residual: (right_foot_centre - foot_target).xy, norm: {type: smooth_abs, a: 0.05}, weight: 60}
    transitions:
      - to: halt
        when: {residual: (subtree_com(torso) - goal).xy, norm: l2, below: 0.3}
      - to: left_step
        when: {residual: (capture_point - right_foot_centre).xy, norm: l2, below: 0.04}
        after: 0.02
        alter:
          foot_target: right_foot_centre + step_length * heading(torso) + step_width * lateral
      - to: left_step
        after: 0.4
        alter:
          foot_target: right_foot_centre + step_length * heading(torso) + step_width * lateral

  left_step:
    mirror_of: right_step
    description: The mirror of right_step.

  left_stance:
    mirror_of: right_stance
    description: The mirror of right_stance.

  # The walk ends on both feet: the capture point comes over their midpoint while both stay down and still, and
  # only then does `stand` take over. `stand` holds no foot still, and handed a robot still moving at walking
  # speed it swings a foot far aside and falls. It hands over when the capture point is within 3 cm of the
  # midpoint, once 0.3 s have passed, or after 1.5 s in any case. No heading term: at the goal the direction to it
  # turns fast as the robot passes it.
  halt:
    extends: walking
    mixins: [feet_planted]
    description: Stop the walk on both feet, then hand over to standing.
    remove: [heading_to_goal]
    terms:
      settle: {residual: (capture_point - feet_midpoint).xy, norm: {type: smooth_abs, a: 0.03}, weight: 150}
    transitions:
      - to: stand
        when: {residual: (capture_point - feet_midpoint).xy, norm: l2, below: 0.03}
        after: 0.3
      - {to: stand, after: 1.5}

  # Walking starts here: a weight transfer onto the left foot, then the cycle. That first left_stance holds the
  # left foot on foot_target's default (the origin, where the scenarios start the robot, 4 cm from the left
  # foot). Setting foot_target to left_foot_centre on this transition would be the cleaner start; it is left for
  # a change measured over many seeds.
  walk:
    extends: standing
    entry: true
    description: Stand, then start the walking cycle toward the goal by moving onto the left foot.
    transitions:
      - {to: left_stance, after: 0.3}

  getting_up:
    extends: common
    abstract: true
    description: Getting up (V-C.1), from lying on the back or the front.
    terms:
      com_velocity: {residual: subtree_linvel(torso).xy, norm: quadratic, weight: 2}

  # The poses of a get-up, as classes: the front's costs and the back's extend the same poses and differ in what
  # they add.
  #
  # From the front `all_fours` is the push-up onto hands and knees, which lasts its 0.5 s dwell. Its spine term
  # asks the torso's long axis vertical (upright or head-down), not level: that is what the front's robots stand
  # up with. A level spine (`axis_z(torso).z` -> 0) leaves robots from the back on all fours with the torso low,
  # or on a side.
  on_all_fours:
    extends: getting_up
    abstract: true
    description: Hands and knees on the ground, the torso pushed up to 0.55 m.
    terms:
      hands_down: {residual: hands_height, norm: {type: smooth_abs, a: 0.05}, weight: 20}
      knees_down: {residual: "[pos(right_shin).z - 0.08, pos(left_shin).z - 0.08]", norm: {type: smooth_abs, a: 0.05}, weight: 20}
      spine_vertical: {residual: axis_z(torso).xy, norm: {type: smooth_abs, a: 0.1}, weight: 10}
      face_down: {residual: axis_x(torso).z + 1, norm: {type: smooth_abs, a: 0.1}, weight: 0, dormant: true}
      torso_height: {residual: pos(torso).z - 0.55, norm: {type: smooth_abs, a: 0.1}, weight: 30}

  # The seed's kneel and crouch, as this robot manages them. Kneeling upright (torso over the knees at 0.8 m) it
  # topples sideways or stalls on its knees, and from there no plan brings the feet under it. So the kneel is a
  # bear stance, hands and feet down with the pelvis up, which it reaches from all fours within 0.5 s from the
  # front, and the crouch, a fold, brings the capture point over the feet from it.
  bear_stance:
    extends: getting_up
    abstract: true
    description: Bear stance, hands and feet on the ground, pelvis up.
    terms:
      hands_down: {residual: hands_height, norm: {type: smooth_abs, a: 0.05}, weight: 20}
      feet_down: {residual: getup_feet_height, norm: {type: smooth_abs, a: 0.05}, weight: 30}
      pelvis_height: {residual: pos(pelvis).z - 0.75, norm: {type: smooth_abs, a: 0.1}, weight: 40}
      feet_apart: {residual: "dot(left_foot_centre - right_foot_centre, axis_y(torso)) - 0.2", norm: {type: smooth_abs, a: 0.05}, weight: 10}

  over_the_feet:
    extends: getting_up
    abstract: true
    description: Feet down, the centre of mass over them.
    terms:
      feet_down: {residual: getup_feet_height, norm: {type: smooth_abs, a: 0.05}, weight: 30}
      capture_over_feet: {residual: (capture_point - feet_midpoint).xy, norm: {type: smooth_abs, a: 0.05}, weight: 40}

  # From the front's bear stance the centre of mass is 0.2-0.3 m ahead of the feet. A squat (the torso upright at
  # 0.9 m) raises the torso before the weight is over the feet and drops into a kneel, sitting on the heels with
  # the shins down, from which it does not rise. The fold keeps the pelvis up as the bear stance had it and lets
  # the torso hang until the weight is over the feet; `stand` then rises from it.
  fold:
    extends: over_the_feet
    abstract: true
    description: Fold, feet down, centre of mass over them, the pelvis up at 0.75 m, the torso free to hang.
    terms:
      torso_upright: {residual: "axis_z(torso) - [0, 0, 1]", norm: {type: smooth_abs, a: 0.1}, weight: 5}
      pelvis_height: {residual: pos(pelvis).z - 0.75, norm: {type: smooth_abs, a: 0.1}, weight: 40}
    # Balanced over the feet, the fold hands over to `stand` (what that asks and why: before `all_fours`).
    transitions:
      - to: stand
        when: {residual: balance_offset, norm: max_abs, below: 0.08}
        after: 0.3

  # Lying: where a get-up starts. Face down, the front's get-up follows at once; on the back, the back's.
  on_the_ground:
    extends: getting_up
    abstract: true
    description: Lying on the ground, turning face down.
    terms:
      # At weight 30 the robot rolls over within about 1.5 s; at 10 it can stay on its back.
      roll_over: {residual: axis_x(torso).z + 1, norm: {type: smooth_abs, a: 0.1}, weight: 30}

  lying:
    extends: on_the_ground
    entry: true
    description: The first cost of a get-up; face down it hands over to all_fours at once, on the back to roll_over.
    transitions:
      - to: all_fours
        when: {residual: axis_x(torso).z + 1, norm: l2, below: 0.5}
      - to: roll_over
        when: {residual: axis_x(torso).z, norm: value, above: 0.5}

  # The get-up from the front. The plan under `crouch` sees the switch to `stand` coming, so the whole fold
  # depends on what that hand-over asks: `stand` takes over only with the centre of mass within 6 cm of the feet
  # as well as the capture point (on the capture point alone it takes a robot whose centre of mass is still ahead
  # of its feet, and it falls forward). It does not look at the torso's height: a squat that sat down meets it,
  # and so does a fold whose torso hangs low. `stand` rises from a torso as low as 0.5 m; from a fold collapsed
  # onto the head (the torso under 0.3 m) its fall exit starts the get-up again at `lying`. Asking the torso high
  # as well costs robots that would have stood. The get-up scenarios plan an iteration every 5 ms of robot time
  # for this, every knot differentiated (behaviors/scenarios/getup-*.yaml).
  all_fours:
    extends: on_all_fours
    description: Hands and knees on the ground, the torso pushed up to 0.55 m (from the front).
    transitions:
      - to: kneel
        when: {residual: all_fours_offset, norm: max_abs, below: 0.08}
        after: 0.5

  # A bear stance can stall short of its hand-over: a foot behind on its toes at the ankle's limit, or the torso
  # down under a raised pelvis; either can last to the end of a run. After 4 s it folds anyway, and from the fold
  # it stands. With the exit in view, a slow bear stance's plan meets its hand-over sooner.
  kneel:
    extends: bear_stance
    description: Bear stance, hands and feet on the ground, pelvis up (from the front).
    transitions:
      - to: crouch
        when: {residual: bear_stance_offset, norm: max_abs, below: 0.08}
        after: 0.3
      - {to: crouch, after: 4.0}

  crouch:
    extends: fold
    description: Fold, feet down, centre of mass over them, the pelvis up (from the front's bear stance).

  # The get-up from the back. The roll-over arrives moving, twisted, the legs crossed, where the front's starts
  # still with the limbs in the model's reference pose; `prone` settles the first toward the second. All fours
  # entered from the back sits down (pelvis on the ground, feet ahead) where the front's does not, so the back's
  # adds a floor under the pelvis (one-sided, 0.35 m). A back get-up that lands on its back again before the bear
  # stance starts over at `roll_over`: nothing of these costs rolls it, and it would lie still to the end.
  roll_over:
    extends: on_the_ground
    description: On the back, roll over to face down.
    transitions:
      - to: prone
        when: {residual: axis_x(torso).z + 1, norm: l2, below: 0.5}

  prone:
    extends: getting_up
    description: After a roll-over, lie still face down with the limbs straight before the push-up.
    terms:
      face_down: {residual: face_down_axes, norm: {type: smooth_abs, a: 0.1}, weight: 30}
      posture: {residual: "qpos[7:]", norm: {type: smooth_abs, a: 0.1}, weight: 5}
      still: {residual: "qvel[0:6]", norm: quadratic, weight: 1}
    transitions:
      - to: push_up
        when: {residual: "[face_down_axes, 0.3 * qvel[0:6]]", norm: max_abs, below: 0.2}
        after: 0.3
      # The pose rarely meets that hand-over; after 0.7 s the push-up starts anyway (waiting longer stands fewer
      # robots).
      - {to: push_up, after: 0.7}

  # A get-up from the front starts dropped onto the hands with the legs in the air (the torso at 0.40 m, the
  # pelvis at 0.42 m, the feet at 0.45 m), so its all fours is a landing on the knees. Prone lies flat (the pelvis
  # at 0.14 m), and all fours pushed up from there sits back on the heels. So the back pushes up into a plank and
  # raises the hips from it straight into the bear stance, as a burpee does; a push-up that has not risen in
  # 2 s tries all fours.
  push_up:
    extends: getting_up
    description: Face down, push up onto the hands into a plank, the torso and the pelvis at 0.42 m.
    terms:
      face_down: {residual: face_down_axes, norm: {type: smooth_abs, a: 0.1}, weight: 30}
      hands_down: {residual: hands_height, norm: {type: smooth_abs, a: 0.05}, weight: 20}
      plank: {residual: plank_offset, norm: {type: smooth_abs, a: 0.05}, weight: 30}
    transitions:
      - to: kneel_from_back
        when: {residual: plank_offset, norm: max_abs, below: 0.08}
        after: 0.1
      - {to: all_fours_from_back, after: 2.0}
      - to: roll_over
        when: {residual: back_down, norm: value, above: 0}
        predict: false

  all_fours_from_back:
    extends: on_all_fours
    description: Hands and knees on the ground, the torso pushed up to 0.55 m, the pelvis off the floor (from the back).
    terms:
      pelvis_up: {residual: pelvis_below_floor, norm: {type: smooth_abs, a: 0.05}, weight: 30}
    transitions:
      - to: kneel_from_back
        when: {residual: all_fours_offset, norm: max_abs, below: 0.08}
        after: 0.5
      # From the back, all fours stalled in a pike with the head down (torso at 0.28 m) or lying propped on the
      # hands; the bear stance is tried from there after 1.5 s in any case.
      - {to: kneel_from_back, after: 1.5}
      # On the back again (the torso's forward axis up) with the pelvis down: start over.
      - to: roll_over
        when: {residual: back_down, norm: value, above: 0}
        predict: false

  # From the plank the back's get-up takes the front's bear stance and fold. A bear stance reached from the plank
  # meets its hand-over within about a second or stalls, so the back's folds after 2 s. (A bear stance of the
  # back's own handing over to a squat stalls with the feet split, or with the head down.)
  kneel_from_back:
    extends: bear_stance
    description: Bear stance, hands and feet on the ground, pelvis up (from the back's plank).
    transitions:
      - to: crouch_from_back
        when: {residual: bear_stance_offset, norm: max_abs, below: 0.08}
        after: 0.3
      - {to: crouch_from_back, after: 2.0}

  # The back's fold is the front's with a second way to `stand`: a fold that has risen (the torso above 1.05 m)
  # without meeting the balance hand-over. From the back's plank the feet often land far apart (up to 1 m fore
  # and aft); the centre of mass then stays off their midpoint for seconds with the torso up at 1.0-1.2 m, until
  # the fold sinks back. `stand` holds such folds. Lower, at 0.95 m, a fold is handed over still bent and falls
  # in `stand`. The front's fold rises so too and stands without it, and does worse with it. Not predicted: until
  # it fires the plans are the front fold's, which meet the balance hand-over.
  crouch_from_back:
    extends: fold
    description: Fold, feet down, centre of mass over them, the pelvis up (from the back's bear stance); risen, it stands.
    transitions:
      - to: stand
        when: {residual: pos(torso).z, norm: value, above: 1.05}
        after: 0.3
        predict: false
