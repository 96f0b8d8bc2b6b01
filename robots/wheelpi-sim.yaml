# WheelPi in simulation, closed loop: sim's differential-drive model drives
# a square of waypoints through the indoor room on wheel odometry from its
# quantised encoders; the camera (rendered at the robot's true pose, 0.3 m
# up) feeds EVO in parallel. The waypoint follower sees only the odometry.
# Run: aploop robot run robots/wheelpi-sim.yaml --sim indoor --duration 40 --out out/wheelpi
format: aploop-robot 1
name: wheelpi_sim
devices:
  base: {type: sim_diff_drive, wheel_radius_m: 0.033, wheel_base_m: 0.14,
         counts_per_revolution: 1440}
  camera: {type: sim_camera, camera: cata480, vehicle: base, height_m: 0.3}
nodes:
  base_sim: {type: sim_ground_vehicle, device: base, rate_hz: 200}
  # Starts where the indoor world puts the robot: (1.5, 0), facing +y.
  odometry: {type: wheel_odometry, wheel_base_m: 0.14, start: [1.5, 0.0, 1.5707963]}
  follower: {type: waypoint_follower, rate_hz: 50, deadline_s: 0.02, cruise_speed: 0.3,
             wheel_radius_m: 0.033, wheel_base_m: 0.14,
             waypoints: [1.5, 1.0, -1.0, 1.0, -1.0, -1.0, 1.5, -1.0, 1.5, 0.0]}
  motor_out: {type: motors, device: base}
  camera_reader: {type: camera, device: camera, rate_hz: 10}
  evo: {type: evo, device: camera}
  truth: {type: trajectory}
  odometry_trajectory: {type: trajectory}
  evo_trajectory: {type: trajectory}
  # The poses as ROS 2 topics on ROS_DOMAIN_ID (aploop topic echo /wheelpi_sim/odom_pose):
  odom_out: {type: ros_publish, message: pose, topic: odom_pose, frame_id: odom}
  evo_out: {type: ros_publish, message: pose, topic: evo/pose, frame_id: evo_world}
  # EVO's keyframes for map merging on /wheelpi_sim/keyframes (aploop fleet merge):
  keyframes_out: {type: keyframe_publish}
connections:
  - {from: base_sim.left, to: odometry.left, policy: latest}
  - {from: base_sim.right, to: odometry.right, policy: latest}
  - {from: odometry.pose, to: follower.pose, policy: latest}
  - {from: follower.throttle, to: motor_out.throttle, policy: latest}
  - {from: base_sim.truth, to: truth.pose, policy: fifo, capacity: 64}
  - {from: odometry.pose, to: odometry_trajectory.pose, policy: fifo, capacity: 64}
  - {from: camera_reader.image, to: evo.image, policy: latest}
  - {from: evo.pose, to: evo_trajectory.pose, policy: fifo, capacity: 64}
  - {from: odometry.pose, to: odom_out.in, policy: fifo, capacity: 64}
  - {from: evo.pose, to: evo_out.in, policy: fifo, capacity: 64}
  - {from: evo.frame, to: keyframes_out.frame, policy: fifo, capacity: 16}
