#!/usr/bin/env bash
# aploop robot end to end: check (one line per device, exit 1 when hardware
# is absent, 2 on a bad file with every problem on one line), graph --dot,
# a short simulated run with its summary and TUM files, faults while running
# (the simulated IMU stops, or turns NaN in flight; the pose fixes stop),
# handled, named and counted in the summary, exit 1; faults injected with
# --faults named with their detection and safe reaction, bad --faults text
# one line, exit 2, nothing written; hardware that does not answer stops
# `run` with one line (exit 2).
set -euo pipefail
bin="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Hardware absent on the build machine: one failed line per device, exit 1.
set +e
"$bin" robot check "$src/robots/flypi.yaml" >"$tmp/check.txt" 2>&1
code=$?
set -e
test "$code" -eq 1 || { echo "check flypi exited $code"; cat "$tmp/check.txt"; exit 1; }
test "$(wc -l <"$tmp/check.txt")" -eq 6
grep -q "^imu (mpu6050): failed: /dev/i2c-1" "$tmp/check.txt"

# The simulated variant answers everywhere.
"$bin" robot check "$src/robots/flypi-sim.yaml" --sim office >"$tmp/check-sim.txt"
test "$(grep -c ': ok: ' "$tmp/check-sim.txt")" -eq 2
"$bin" robot check "$src/robots/wheelpi-sim.yaml" --sim indoor >/dev/null

# A bad file: exit 2, one line naming file, line and key of every problem.
cat >"$tmp/bad.yaml" <<'YAML'
format: aploop-robot 1
name: bad
devices:
  imu: {type: sim_imu, rate: 200}
nodes:
  imu_reader: {type: imu, device: gyro}
YAML
set +e
"$bin" robot check "$tmp/bad.yaml" 2>"$tmp/err.txt" >/dev/null
code=$?
set -e
test "$code" -eq 2
test "$(wc -l <"$tmp/err.txt")" -eq 1
grep -q "bad.yaml:4: devices.imu.rate: unknown key" "$tmp/err.txt"
grep -q "bad.yaml:6: nodes.imu_reader.device: unknown device 'gyro'" "$tmp/err.txt"

# The graph, without opening devices.
"$bin" robot graph "$src/robots/flypi.yaml" --dot >"$tmp/flypi.dot"
grep -q '"camera_reader" -> "epf" \[label="image -> image\\nlatest"\]' "$tmp/flypi.dot"
grep -q '"epf" -> "evo" \[label="denoised -> image\\nlatest"\]' "$tmp/flypi.dot"

# A short simulated closed-loop run: summary and trajectories. It flies on
# the pose fixes: flypi-sim.yaml flies on EVO in real time, and under the
# sanitizers EVO is too slow for that, so its controller lands on "no fresh
# pose" as designed (exit 1). The flight on EVO is tested in lockstep by
# SimFlight.FliesAShortFlightOnEvoAndLandsAtItsStart.
"$bin" robot run "$src/robots/flypi-sim-posefix.yaml" --sim office --duration 1.5 --out "$tmp/run" >"$tmp/run.txt"
for f in summary.txt summary.json evo_trajectory.tum truth.tum estimate.tum intended.tum path.tum flight.txt .aploop-output; do
  test -e "$tmp/run/$f" || { echo "missing $f"; exit 1; }
done
grep -q '"stop_reason": "duration"' "$tmp/run/summary.json"
grep -q "^imu_reader" "$tmp/run/summary.txt"
grep -Eq "^motor_out +motors .*[0-9]ms +[0-9.]+ms$" "$tmp/run/summary.txt"  # latency at the motors
# An existing output is not replaced without --overwrite.
set +e
"$bin" robot run "$src/robots/flypi-sim.yaml" --sim office --duration 0.5 --out "$tmp/run" 2>"$tmp/err.txt" >/dev/null
code=$?
set -e
test "$code" -eq 2

# A fault while running: an open-loop robot whose simulated IMU follows the
# short flight (3.2 s) stops getting samples; the IMU node reports it once
# as a handled fault (IMU lost), the run goes on to its end and exits 1, the
# summary names and counts it.
cat >"$tmp/imu-only.yaml" <<'YAML'
format: aploop-robot 1
name: imu-only
devices:
  imu: {type: sim_imu, rate_hz: 200}
  motors: {type: sim_motors, count: 4}
nodes:
  imu_reader: {type: imu, device: imu, rate_hz: 200, timeout_s: 0.1}
  motor_out: {type: motors, device: motors}
YAML
set +e
"$bin" robot run "$tmp/imu-only.yaml" --sim office --preset short --duration 4 --clock lockstep \
  --out "$tmp/fault" >"$tmp/fault.txt" 2>/dev/null
code=$?
set -e
test "$code" -eq 1 || { echo "fault run exited $code"; cat "$tmp/fault.txt"; exit 1; }
grep -q '"stop_reason": "duration"' "$tmp/fault/summary.json"
grep -q '"fault_count": 1' "$tmp/fault/summary.json"
grep -q "fault (handled): imu_reader at .*: simulated IMU at 200 Hz: no sample for .* s (stopped): IMU lost" "$tmp/fault/summary.txt"
grep -q "^faults: 1 (1 handled, 0 fatal); first: imu_reader: " "$tmp/fault/summary.txt"

# refused OUT PATTERN ARGS...: `robot run ARGS --out $tmp/OUT` exits 2 with
# one line on stderr ($tmp/OUT.err) matching PATTERN and writes nothing.
refused() {
  local out="$1" pattern="$2"
  shift 2
  set +e
  "$bin" robot run "$@" --out "$tmp/$out" >/dev/null 2>"$tmp/$out.err"
  local code=$?
  set -e
  test "$code" -eq 2 || { echo "robot run $* exited $code"; cat "$tmp/$out.err"; exit 1; }
  test "$(wc -l <"$tmp/$out.err")" -eq 1 || { cat "$tmp/$out.err"; exit 1; }
  grep -q -- "$pattern" "$tmp/$out.err" || { cat "$tmp/$out.err"; exit 1; }
  test ! -e "$tmp/$out"
}

# A device that does not answer: run refuses to start, one line naming
# every such device, exit 2, nothing written.
refused hw "^aploop: error: .*flypi.yaml: [0-9]* devices do not answer: imu: /dev/i2c-1" \
  "$src/robots/flypi.yaml"

# run_with_handled_fault NAME SECONDS [ARGS...]: runs $tmp/NAME.yaml in the
# office for SECONDS into $tmp/NAME, in lockstep (simulated time: the fault
# times do not depend on the machine's load, and it takes less than real
# time); a handled fault lets it run to its end, exit 1.
run_with_handled_fault() {
  local name="$1" seconds="$2"
  shift 2
  set +e
  "$bin" robot run "$tmp/$name.yaml" --sim office --duration "$seconds" --clock lockstep \
    --out "$tmp/$name" "$@" \
    >"$tmp/$name.txt" 2>/dev/null
  local code=$?
  set -e
  test "$code" -eq 1 || { echo "$name run exited $code"; cat "$tmp/$name.txt"; exit 1; }
  grep -q '"stop_reason": "duration"' "$tmp/$name/summary.json"
}

# The IMU turning NaN 4 s into the FlyPi's flight, injected from the command
# line (pose-fix variant, no renderer): a handled fault; the controller
# hovers on its motor-model observer corrected by the pose fixes, lands and
# stops the motors. The summary and flight.txt name the injection, the
# detection and the safe reaction. (The robot file's own keys,
# imu_nan_after_s and friends, are tested in fault_flight_test.cpp.)
sed -e '/camera/d' -e '/evo/d' "$src/robots/flypi-sim-posefix.yaml" >"$tmp/nan.yaml"
run_with_handled_fault nan 10 --faults imu-nan@4s
grep -q "fault (handled): imu_reader at .*: simulated quadrotor IMU: non-finite sample at t = 4.* s: IMU lost" "$tmp/nan/summary.txt"
grep -q "fault (handled): controller at .*: IMU lost (estimate .* s old): hovering" "$tmp/nan/summary.txt"
grep -q "fault (handled): controller at .*: landed: motors off" "$tmp/nan/summary.txt"
grep -q "^faults: 3 (3 handled, 0 fatal); first: imu_reader: " "$tmp/nan/flight.txt"
for f in summary.txt flight.txt; do
  grep -q "^injected: imu-nan at 4 s -> imu_reader at 4.0.* s: .*IMU lost; controller at 4\.[0-9]* s: IMU lost .*hovering on the motor model and vision poses, then landing; controller at .* s: landed: motors off$" "$tmp/nan/$f" \
    || { echo "injection not named in $f"; cat "$tmp/nan/$f"; exit 1; }
done
grep -q '"fault": "imu-nan"' "$tmp/nan/summary.json"
grep -q '"clock": "lockstep"' "$tmp/nan/summary.json"
grep -q "^clock: simulated, in lockstep" "$tmp/nan/summary.txt"
# Lockstep is deterministic: the same flight again, pose for pose.
mv "$tmp/nan" "$tmp/nan-first"
run_with_handled_fault nan 10 --faults imu-nan@4s
for f in truth.tum estimate.tum flight.txt; do
  cmp -s "$tmp/nan-first/$f" "$tmp/nan/$f" || { echo "lockstep runs differ in $f"; exit 1; }
done
# Lockstep without a duration, or without a simulated world: one line, exit 2,
# nothing written.
for args in "--sim office" "--duration 2"; do
  # shellcheck disable=SC2086 # the words of $args are separate options
  refused badclock "^aploop: error: --clock lockstep: needs " "$tmp/nan.yaml" $args --clock lockstep
done

# A camera that stops (injected at 1 s): the camera node with timeout_s
# names it; nothing else of this open-loop robot reacts.
cat >"$tmp/cam.yaml" <<'YAML'
format: aploop-robot 1
name: cam
devices:
  camera: {type: sim_camera, camera: cata480}
nodes:
  camera_reader: {type: camera, device: camera, rate_hz: 10, timeout_s: 0.3}
YAML
run_with_handled_fault cam 2 --faults camera-stop@1s
grep -q "^injected: camera-stop at 1 s -> camera_reader at 1\..* s: simulated camera: no frame for 0\..* s (stopped)$" "$tmp/cam/summary.txt"

# Bad fault text, or a fault the robot has no node for: one line, exit 2,
# nothing written.
for faults in "imu-nun@5s" "imu-nan" "imu-nan@-1s" "imu-nan@1,imu-nan@2" "camera-stop@1s"; do
  refused badfault "^aploop: error: --faults" "$tmp/imu-only.yaml" --sim office --preset short \
    --duration 2 --faults "$faults"
done
grep -q "camera-stop@1s: .*imu-only.yaml has no camera node to inject it into" "$tmp/badfault.err"

# A handled fault: the FlyPi (the pose-fix variant, no renderer: fast) loses
# its pose fixes 6 s into the flight; the controller lands where it is and
# stops the motors, the run goes on and the summary names both events (exit
# 1: the mission did not complete).
sed -e 's/  pose_fix: {type: pose_fix, device: quad, rate_hz: 30}/  pose_fix: {type: pose_fix, device: quad, rate_hz: 30, dropout_s: 6}/' \
    -e '/camera/d' -e '/evo/d' "$src/robots/flypi-sim-posefix.yaml" >"$tmp/lost.yaml"
grep -q "dropout_s: 6" "$tmp/lost.yaml"
run_with_handled_fault lost 12
grep -q "fault (handled): controller at .*: no fresh pose for .* s: landing where it is" "$tmp/lost/summary.txt"
grep -q "fault (handled): controller at .*: landed: motors off" "$tmp/lost/summary.txt"

# Ctrl-C: SIGINT stops the run cleanly, the summary says so (exit 0). The
# run logs "started" at info level once the handler is in place.
"$bin" robot run "$src/robots/wheelpi-sim.yaml" --sim indoor --out "$tmp/sigint" \
  --log-level info >"$tmp/sigint.txt" 2>"$tmp/sigint.err" &
pid=$!
for _ in $(seq 1 600); do
  grep -q "robot run: started" "$tmp/sigint.err" && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
grep -q '"stop_reason": "stop requested"' "$tmp/sigint/summary.json"
echo "robot CLI ok"
