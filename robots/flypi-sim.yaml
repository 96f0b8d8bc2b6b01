# FlyPi in simulation, closed loop on EVO: sim's quadrotor model flies the
# world's designed flight under the cascaded controller, which sees only the
# EKF's estimate from EVO + IMU. The camera renders the office at the
# vehicle's true pose; EVO's relative motions (VO units) and the IMU go into
# the EKF (vo::Ekf, metric scale from the IMU; the vision latency handled by
# buffering and replaying the IMU from each frame's exposure time, see
# include/aploop/robot/evo_ekf.hpp). No truth-derived pose reaches the
# controller; `truth` only records the run. The pose-fix variant, for
# comparisons: robots/flypi-sim-posefix.yaml.
# realtime_priority (SCHED_FIFO; needs root or an rtprio limit): the chain
# from the camera to the motors above every normal process, so a shared
# machine's other work does not starve the renderer (which stands in for
# the camera hardware) or the 1 kHz physics; the control chain above the
# perception chain.
# Run: aploop robot run robots/flypi-sim.yaml --sim office --duration 40 --out out/flypi
format: aploop-robot 1
name: flypi-sim
devices:
  quad: {type: sim_quadrotor, seed: 1}
  # threads: the renderer stands in for the camera hardware; on 2 threads it
  # makes a frame in 26 ms p50 / 30 ms p99 (one thread: 54 / 62 ms, which
  # alone missed the 40 ms exposure -> motor goal; a real camera such as the
  # Pi Camera v2's IMX219 reads a 640x480 frame out in at most 1/90 s).
  camera: {type: sim_camera, camera: cata480, vehicle: quad, supersampling: 1, threads: 2}
nodes:
  vehicle: {type: sim_vehicle, device: quad, rate_hz: 1000, realtime_priority: 70}
  imu_reader: {type: imu, device: quad, rate_hz: 200, deadline_s: 0.005, timeout_s: 0.1,
               realtime_priority: 70}
  battery_monitor: {type: battery, device: quad, rate_hz: 10}
  camera_reader: {type: camera, device: camera, rate_hz: 30, deadline_s: 0.033,
                  realtime_priority: 40}
  # The optional EPF stage (camera -> EPF -> EVO): off, frames pass through;
  # `enabled: true` denoises each frame (epf options: mode, window, tau, ...).
  epf: {type: epf, enabled: false, realtime_priority: 50}
  evo: {type: evo, device: camera, realtime_priority: 50}
  ekf: {type: evo_ekf, start: world, realtime_priority: 60}
  # fix_timeout_s: EVO's results reach the EKF 45-60 ms after exposure with
  # the priorities, at 23-24 frames/s here, and up to ~0.2 s late at 8
  # frames/s without them; the default 0.3 s (tuned for undelayed 30 Hz pose
  # fixes) landed the robot at 1.7 s on a late initialisation frame.
  controller: {type: quad_controller, path: world, rate_hz: 400, deadline_s: 0.0025,
               realtime_priority: 80, fix_timeout_s: 0.6}
  mixer: {type: quad_mixer, realtime_priority: 80}
  motor_out: {type: motors, device: quad, realtime_priority: 80}
  truth: {type: trajectory}
  estimate: {type: trajectory}
  intended: {type: trajectory}
  evo_trajectory: {type: trajectory}
connections:
  - {from: imu_reader.imu, to: ekf.imu, policy: fifo, capacity: 64}
  - {from: camera_reader.image, to: epf.image, policy: latest}
  - {from: epf.denoised, to: evo.image, policy: latest}
  - {from: evo.motion, to: ekf.evo, policy: fifo, capacity: 8}
  - {from: ekf.state, to: controller.state, policy: latest}
  # The touch-down back to the EKF (motors off; gated motions on the floor
  # are no divergence): the one intended loop.
  - {from: controller.landed, to: ekf.landed, policy: latest, feedback: true}
  - {from: controller.wrench, to: mixer.wrench, policy: latest}
  - {from: battery_monitor.battery, to: mixer.battery, policy: latest}
  - {from: mixer.throttle, to: motor_out.throttle, policy: latest}
  - {from: vehicle.truth, to: truth.pose, policy: fifo, capacity: 64}
  - {from: ekf.estimate, to: estimate.pose, policy: fifo, capacity: 64}
  - {from: controller.setpoint, to: intended.pose, policy: fifo, capacity: 64}
  - {from: evo.pose, to: evo_trajectory.pose, policy: fifo, capacity: 64}
