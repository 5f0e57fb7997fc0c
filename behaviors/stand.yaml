# Standing (section V-B.1 of the seed) on MuJoCo's humanoid, with the common terms of section V-A.
# Weights are the seed's, adapted to this robot (see spec/cost-model.md for the measurements behind them).
robot: humanoid/humanoid.xml
default_cost: stand
description: Stand still on both feet and recover from pushes.

parameters:
  # Atlas stood its torso at 1.2 m; this humanoid's torso stands at about 1.28 m with straight legs, so the
  # target leaves the knees slightly bent.
  stand_height: {value: 1.25, unit: m, min: 0.5, max: 1.6}

residuals:
  # The foot's centre lies 3.5 cm ahead of the foot body's origin along its x axis (its capsules run from
  # -0.07 to 0.14 m).
  right_foot_centre: pos(right_foot) + 0.035 * axis_x(right_foot)
  left_foot_centre: pos(left_foot) + 0.035 * axis_x(left_foot)

classes:
  common:
    abstract: true
    description: Regularizers every behavior has (V-A).
    terms:
      joint_torques: {residual: ctrl, norm: quadratic, weight: 0.1}
      joint_velocities: {residual: "qvel[6:]", norm: quadratic, weight: 0.02}
      pelvis_angular_velocity: {residual: angvel(pelvis), norm: quadratic, weight: 0.5}
      head_acceleration: {residual: linacc(head), norm: quadratic, weight: 0.005}

  standing:
    extends: common
    abstract: true
    description: Balance over both feet (V-B.1).
    terms:
      # The seed's static stability (CoM to the segment between the feet) is kept at weight 0: it costs
      # nothing for lateral CoM motion between the feet, so pushes carry the CoM to the edge of the support;
      # support_centre, the CoM to the segment's midpoint, holds it over the middle.
      static_stability:
        residual: segment_offset_xy(subtree_com(torso), right_foot_centre, left_foot_centre)
        norm: {type: smooth_abs, a: 0.1}
        weight: 0
        dormant: true
      support_centre:
        residual: (subtree_com(torso) - 0.5 * (right_foot_centre + left_foot_centre)).xy
        norm: {type: smooth_abs, a: 0.1}
        weight: 50
      # The torso's forward axis against those of the pelvis and both feet, in the ground plane.
      face_forward:
        residual: "[axis_x(torso).xy - axis_x(pelvis).xy, axis_x(torso).xy - axis_x(right_foot).xy,
                    axis_x(torso).xy - axis_x(left_foot).xy]"
        norm: {type: smooth_abs, a: 0.1}
        weight: 5
      stand_upright:
        residual: "[axis_z(torso) - [0, 0, 1], axis_z(right_foot) - [0, 0, 1], axis_z(left_foot) - [0, 0, 1]]"
        norm: {type: smooth_abs, a: 0.1}
        weight: 10
      stand_height:
        residual: pos(torso).z - stand_height
        norm: {type: smooth_abs, a: 0.2}
        weight: 100
      com_velocity: {residual: subtree_linvel(torso).xy, norm: quadratic, weight: 10}

  stand:
    extends: standing
