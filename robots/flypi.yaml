# FlyPi, the thesis's quadcopter: a Raspberry Pi with an MPU-6050 and a
# PCA9685 ESC board on I2C bus 1, a catadioptric camera on /dev/video0, a
# downward HC-SR04 on GPIO 23/24, an INA219 battery monitor at 0x41.
# Check: aploop robot check robots/flypi.yaml
format: aploop-robot 1
name: flypi
devices:
  imu: {type: mpu6050, bus: /dev/i2c-1, address: 0x68, dlpf: 3, sample_rate_divider: 4,
        gyro_range_dps: 500, accel_range_g: 4}
  pwm: {type: pca9685, bus: /dev/i2c-1, address: 0x40, frequency_hz: 400}
  motors: {type: esc, pwm: pwm, channels: [0, 1, 2, 3], min_pulse_us: 1000, max_pulse_us: 2000}
  camera: {type: v4l2, device: /dev/video0, calibration: cata480}
  sonar: {type: hc_sr04, chip: gpiochip0, trigger: 23, echo: 24}
  battery: {type: ina219, bus: /dev/i2c-1, address: 0x41, shunt_ohm: 0.1, cells: 3}
calibrations:
  cata480: {file: ../data/camera/cata480.yaml}
nodes:
  imu_reader: {type: imu, device: imu, rate_hz: 200, deadline_s: 0.005, timeout_s: 0.1}
  camera_reader: {type: camera, device: camera, rate_hz: 30, deadline_s: 0.033}
  altitude: {type: sonar, device: sonar, rate_hz: 10}
  battery_monitor: {type: battery, device: battery, rate_hz: 10}
  # The optional EPF stage (camera -> EPF -> EVO): off, frames pass through;
  # `enabled: true` denoises each frame (epf options: mode, window, tau, ...).
  epf: {type: epf, enabled: false}
  evo: {type: evo, device: camera}
  evo_trajectory: {type: trajectory}
connections:
  - {from: camera_reader.image, to: epf.image, policy: latest}
  - {from: epf.denoised, to: evo.image, policy: latest}
  - {from: evo.pose, to: evo_trajectory.pose, policy: fifo, capacity: 64}
