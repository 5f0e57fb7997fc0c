# The planning description of MuJoCo's humanoid (spec/robot.md): what the planner's model adds to the robot
# file. The simulated robot always keeps MuJoCo's own contacts.
model: humanoid/humanoid.xml
# The scenarios are tuned with MuJoCo's contacts; `--planning-contacts smooth` plans with the contacts below.
planning_contacts: mujoco
smooth_contacts:
  # Every geom the behaviors touch the ground with: the soles (two capsules a foot), the knees and shins, the
  # hips, the back, the head, the elbows and the hands. A capsule gives a contact sphere at each end.
  geoms: [right_right_foot, left_right_foot, left_left_foot, right_left_foot,
          right_shin, left_shin, right_thigh, left_thigh, butt, lower_waist, upper_waist, torso, head,
          right_upper_arm, left_upper_arm, right_lower_arm, left_lower_arm, right_hand, left_hand]
  # Standing, each of the eight sole spheres carries 50 N and sinks about 16 mm (ground_height below lifts the
  # plan's ground by as much, so that the planned robot stands as high as the real one). Stiffer soles make
  # the ankles' contact modes faster than the planner's knots resolve, and the line search stalls.
  stiffness: 3000
  # Hunt-Crossley damping: the normal force grows by 5 % per 1 cm/s of approach.
  dissipation: 5
  smoothing: 0.005
  friction: 1
  # Sliding at 0.1 m/s reaches 71 % of the friction cone; a slower onset stiffens the foot's tangential
  # modes the same way.
  slip_speed: 0.1
  ground_height: 0.016
  # The straight knee rests on its limit when standing: a softer limit gives under the body's weight, and the
  # plan's torso sags (hmpc bench fidelity: torso after 0.5 s 8 cm off the robot's at 100 N m/rad, 4.5 cm at
  # 1000; MuJoCo's contacts 3 cm).
  joint_limits: {stiffness: 1000, dissipation: 1, smoothing: 0.02}
# The simulated robot's sensors (spec/robot.md): the seed's set, an IMU on the pelvis with drift-free
# orientation and angular velocity and a noisy, biased accelerometer; noise-free joint encoders; the normal
# contact force under each foot.
sensors:
  imu_body: pelvis
  accel_noise: 0.05
  accel_bias: 0.1
  feet: [right_foot, left_foot]
