# FlyPi in simulation on POSE FIXES, for comparisons only: the controller
# flies on the complementary filter (IMU + pose fixes = the true pose with
# 1 cm / 0.005 rad noise, no processing delay), a stand-in for EVO + EKF.
# EVO still runs on the rendered images beside it (its CPU counts), but does
# not close the loop. The robot itself flies on EVO: robots/flypi-sim.yaml.
# Run: aploop robot run robots/flypi-sim-posefix.yaml --sim office --duration 40 --out out/flypi-posefix
format: aploop-robot 1
name: flypi-sim-posefix
devices:
  quad: {type: sim_quadrotor, pose_sigma_m: 0.01, pose_sigma_rad: 0.005, seed: 1}
  camera: {type: sim_camera, camera: cata480, vehicle: quad, supersampling: 1}
nodes:
  vehicle: {type: sim_vehicle, device: quad, rate_hz: 1000}
  imu_reader: {type: imu, device: quad, rate_hz: 200, deadline_s: 0.005, timeout_s: 0.1}
  pose_fix: {type: pose_fix, device: quad, rate_hz: 30}
  battery_monitor: {type: battery, device: quad, rate_hz: 10}
  estimator: {type: pose_imu_filter}
  controller: {type: quad_controller, path: world, rate_hz: 400, deadline_s: 0.0025,
               realtime_priority: 80}
  mixer: {type: quad_mixer}
  motor_out: {type: motors, device: quad}
  camera_reader: {type: camera, device: camera, rate_hz: 30, deadline_s: 0.033}
  evo: {type: evo, device: camera}
  truth: {type: trajectory}
  estimate: {type: trajectory}
  intended: {type: trajectory}
  evo_trajectory: {type: trajectory}
connections:
  - {from: imu_reader.imu, to: estimator.imu, policy: fifo, capacity: 64}
  - {from: pose_fix.pose, to: estimator.pose, policy: fifo, capacity: 4}
  - {from: estimator.state, to: controller.state, policy: latest}
  - {from: controller.wrench, to: mixer.wrench, policy: latest}
  - {from: battery_monitor.battery, to: mixer.battery, policy: latest}
  - {from: mixer.throttle, to: motor_out.throttle, policy: latest}
  - {from: vehicle.truth, to: truth.pose, policy: fifo, capacity: 64}
  - {from: estimator.estimate, to: estimate.pose, policy: fifo, capacity: 64}
  - {from: controller.setpoint, to: intended.pose, policy: fifo, capacity: 64}
  - {from: camera_reader.image, to: evo.image, policy: latest}
  - {from: evo.pose, to: evo_trajectory.pose, policy: fifo, capacity: 64}
