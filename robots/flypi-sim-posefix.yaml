# FlyPi in simulation, closed loop: sim's quadrotor model flies the world's
# designed flight under the cascaded controller, which sees only the
# estimate (IMU + pose fixes). The pose fixes stand in for EVO + EKF (the
# true pose with noise); EVO itself runs on the rendered camera images in
# parallel (its CPU and latency count), but its monocular pose does not
# close the loop yet (the EKF node that fixes its scale is not done).
# Run: aploop robot run robots/flypi-sim.yaml --sim office --duration 40 --out out/flypi
format: aploop-robot 1
name: flypi-sim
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
  - {from: camera_reader.image, to: evo.image, policy: latest}
  - {from: evo.pose, to: evo_trajectory.pose, policy: fifo, capacity: 64}
