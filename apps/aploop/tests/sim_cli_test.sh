#!/usr/bin/env bash
# aploop sim end to end: EuRoC layout, determinism per seed, the ground truth
# evaluates to zero error against itself, bad input exits 2 with one line
# and leaves nothing behind.
set -euo pipefail
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
run() { "$bin" sim --scene indoor --camera cata480 --duration 0.3 --supersampling 1 --quiet "$@"; }

run --seed 3 --out "$tmp/a" >"$tmp/a.txt"
grep -q "wrote $tmp/a: 10 frames, 61 IMU samples" "$tmp/a.txt"
for f in mav0/cam0/data.csv mav0/cam0/sensor.yaml mav0/cam0/camera.yaml mav0/imu0/data.csv \
         mav0/imu0/sensor.yaml mav0/state_groundtruth_estimate0/data.csv groundtruth.tum sim.json; do
  test -s "$tmp/a/$f" || { echo "missing $f"; exit 1; }
done
test "$(ls "$tmp/a/mav0/cam0/data" | wc -l)" -eq 10
test "$(tail -n +2 "$tmp/a/mav0/cam0/data.csv" | wc -l)" -eq 10
grep -q '"scene": "indoor"' "$tmp/a/sim.json"

# Same seed: identical bytes; another seed: different IMU noise.
run --seed 3 --out "$tmp/b" >/dev/null
cmp "$tmp/a/mav0/imu0/data.csv" "$tmp/b/mav0/imu0/data.csv"
first=$(ls "$tmp/a/mav0/cam0/data" | head -1)
cmp "$tmp/a/mav0/cam0/data/$first" "$tmp/b/mav0/cam0/data/$first"
run --seed 4 --out "$tmp/c" >/dev/null
! cmp -s "$tmp/a/mav0/imu0/data.csv" "$tmp/c/mav0/imu0/data.csv"

# The TUM ground truth and the EuRoC ground truth describe the same flight.
"$bin" eval --gt "$tmp/a" --est "$tmp/a/groundtruth.tum" >"$tmp/eval.txt"
grep -q "ATE RMSE             0.0000 m" "$tmp/eval.txt"

# Existing output is not replaced without --overwrite.
set +e
run --seed 3 --out "$tmp/a" 2>"$tmp/err0.txt"
code=$?
set -e
test "$code" -eq 2
grep -q "use --overwrite" "$tmp/err0.txt"

# Bad input: exit 2, one line, no output folder.
for args in "--scene moon" "--camera potato" "--preset long" "--noise loud" "--supersampling 0" "--motion-blur 5"; do
  set +e
  # shellcheck disable=SC2086
  "$bin" sim $args --out "$tmp/bad" 2>"$tmp/err.txt" >/dev/null
  code=$?
  set -e
  test "$code" -eq 2 || { echo "'$args' exited $code"; exit 1; }
  test "$(wc -l <"$tmp/err.txt")" -eq 1 || { echo "'$args':"; cat "$tmp/err.txt"; exit 1; }
  test ! -e "$tmp/bad"
done
"$bin" sim --list | grep -q "scene  urban-canyon"

# One frame only, and ground truth + IMU only.
"$bin" sim --scene office --camera poly640 --preset full --snapshot 12 --supersampling 1 --out "$tmp/office.png" >/dev/null
test -s "$tmp/office.png"
"$bin" sim --scene urban-canyon --preset full --no-images --quiet --out "$tmp/gt" >"$tmp/gt.txt"
grep -q "0 frames, 17205 IMU samples" "$tmp/gt.txt"
test "$(ls "$tmp/gt/mav0/cam0/data" | wc -l)" -eq 0
test "$(grep -vc '^#' "$tmp/gt/groundtruth.tum")" -eq 2581
echo "sim CLI OK"
