#!/usr/bin/env bash
# aploop vo run end to end on one short rendered flight: fused and VO-only
# runs write every output with sane content, an image folder works, a run
# that never initialises exits 1, bad input exits 2 with one line naming the
# problem and leaves no output or staging folder. $1 = aploop binary, $2 = source dir.
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
vo() { "$bin" vo run --quiet "$@"; }

# No output folder and no <out>.tmp-<pid> staging folder in $tmp.
clean() { [ ! -e "$tmp/bad" ] && ! ls -a "$tmp" | grep -q '\.tmp-'; }

# expect_error NAME NEEDLE -- args...: exit 2, one stderr line "aploop: error: ..."
# containing NEEDLE, nothing left behind. --out is $tmp/bad unless given.
expect_error() {
  local name="$1" needle="$2"
  shift 3
  "$bin" vo run --quiet "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
  local rc=$?
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2: $(cat "$tmp/err.txt")"; rm -rf "$tmp/bad"; return; fi
  if [ "$(wc -l <"$tmp/err.txt")" -ne 1 ]; then bad "$name: $(wc -l <"$tmp/err.txt") error lines: $(cat "$tmp/err.txt")"; return; fi
  if ! grep -q "^aploop: error: .*$needle" "$tmp/err.txt"; then bad "$name: message lacks '$needle': $(cat "$tmp/err.txt")"; return; fi
  if ! clean; then bad "$name: left $(ls -a "$tmp" | grep -E '^bad|\.tmp-' | tr '\n' ' ')behind"; rm -rf "$tmp"/bad "$tmp"/*.tmp-*; return; fi
  ok "$name"
}

# check_run NAME DIR MIN_POSES: the files of a run with ground truth, sane content.
check_run() {
  local name="$1" dir="$2" min="$3" f
  for f in trajectory.tum points.ply timing.json report.md events.log summary.json top_view.png error_over_distance.png; do
    if [ "$f" = events.log ]; then [ -f "$dir/$f" ]; else [ -s "$dir/$f" ]; fi || { bad "$name: no $f"; return; }
  done
  local poses
  poses=$(grep -vc '^#' "$dir/trajectory.tum")
  [ "$poses" -ge "$min" ] || { bad "$name: $poses poses (< $min)"; return; }
  awk '!/^#/ { if (NF != 8) exit 1; for (i = 1; i <= 8; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) exit 1 }' \
    "$dir/trajectory.tum" || { bad "$name: trajectory.tum not 8 finite numbers a line"; return; }
  jq -e '[.features, .flow, .motion, .depth, .ekf, .total] | all(type == "number" and . >= 0)' \
    "$dir/timing.json" >/dev/null || { bad "$name: timing.json lacks a stage: $(jq -c 'del(.detail)' "$dir/timing.json")"; return; }
  jq -e '.total > 0 and (.detail.total.frames > 0)' "$dir/timing.json" >/dev/null || { bad "$name: timing total"; return; }
  # PLY: ASCII header up to end_header, vertex count equals the reported points.
  local header points
  header=$(head -c 4096 "$dir/points.ply" | tr -d '\0' | sed -n '1,/^end_header$/p')
  points=$(echo "$header" | awk '/^element vertex/ { print $3 }')
  if [ "$(echo "$header" | head -1)" != ply ] || ! echo "$header" | grep -q '^format binary_little_endian 1.0$\|^format ascii 1.0$' \
     || ! echo "$header" | grep -q '^end_header$' || [ -z "$points" ] || [ "$points" -lt 10 ]; then
    bad "$name: PLY header: $header"; return
  fi
  grep -q "points: $points\$" "$dir/report.md" || { bad "$name: report.md does not count $points points"; return; }
  jq -e '(.ate_rmse_m | type == "number" and . >= 0 and . < 1) and .matched_poses >= 10' \
    "$dir/summary.json" >/dev/null || { bad "$name: summary.json: $(jq -c '{ate_rmse_m, matched_poses}' "$dir/summary.json")"; return; }
  grep -q "## Against ground truth" "$dir/report.md" || { bad "$name: report.md has no evaluation"; return; }
  ok "$name: $poses poses, $points points, ATE $(jq .ate_rmse_m "$dir/summary.json") m"
}

# --- help -------------------------------------------------------------------
if "$bin" vo --help | grep -q "Example"; then ok "vo --help example"; else bad "vo --help has no example"; fi
if "$bin" vo run --help | grep -q "Example: .*aploop vo run\|aploop vo run --dataset"; then ok "vo run --help example"; else bad "vo run --help has no example"; fi

# --- one short flight, reused below ----------------------------------------
ds="$tmp/ds"
"$bin" sim --scene indoor --camera cata480 --preset short --duration 2.5 --supersampling 1 --seed 1 \
  --quiet --out "$ds" >/dev/null || { echo "FAIL: sim"; exit 1; }
frames=$(tail -n +2 "$ds/mav0/cam0/data.csv" | wc -l)

if vo --dataset "$ds" --mcap --out "$tmp/fused" >"$tmp/fused.txt" 2>&1; then
  check_run "fused run" "$tmp/fused" $((frames / 2))
  if grep -q "mode: fused" "$tmp/fused/report.md" && grep -q "fused with the IMU" "$tmp/fused.txt" \
     && grep -q "(se3)" "$tmp/fused.txt" && [ -s "$tmp/fused/vo_trajectory.tum" ]; then
    ok "fused run says fused"; else bad "fused run not fused: $(cat "$tmp/fused.txt")"; fi
else
  bad "fused run failed: $(cat "$tmp/fused.txt")"
fi

# --mcap: run.mcap is a ROS 2 recording that our reader checks end to end
# (framing, CRCs, indexes) with one message per pose on /evo/pose and /tf.
mcap="$tmp/fused/run.mcap"
if "$bin" mcap info "$mcap" >"$tmp/info.txt" 2>&1 && grep -q "^profile:   ros2$" "$tmp/info.txt" \
   && grep -q "/evo/pose .* $(grep -vc '^#' "$tmp/fused/trajectory.tum") msgs .*geometry_msgs/msg/PoseStamped (ros2msg) \[cdr\]" "$tmp/info.txt" \
   && grep -q "/imu .*sensor_msgs/msg/Imu" "$tmp/info.txt" && grep -q "/tf .*tf2_msgs/msg/TFMessage" "$tmp/info.txt" \
   && grep -q "/groundtruth/pose " "$tmp/info.txt" && grep -q "/evo/points .* 1 msgs .*sensor_msgs/msg/PointCloud2" "$tmp/info.txt"; then
  ok "vo run --mcap: $(grep '^messages' "$tmp/info.txt")"
else
  bad "vo run --mcap: $(cat "$tmp/info.txt")"
fi
# A damaged recording: exit 2, one line naming the file and the byte.
mcap_error() {
  local name="$1" needle="$2" file="$3"
  "$bin" mcap info "$file" >/dev/null 2>"$tmp/err.txt"
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err.txt")" -eq 1 ] && grep -q "^aploop: error: $file: .*$needle" "$tmp/err.txt"; then
    ok "$name"; else bad "$name: exit $rc: $(cat "$tmp/err.txt")"; fi
}
size=$(stat -c %s "$mcap")
head -c $((size / 2)) "$mcap" >"$tmp/half.mcap"
mcap_error "truncated mcap" "byte [0-9]*: the trailing magic is missing" "$tmp/half.mcap"
cp "$mcap" "$tmp/flip.mcap"
printf '\x5a' | dd of="$tmp/flip.mcap" bs=1 seek=$((size / 3)) conv=notrunc 2>/dev/null
mcap_error "corrupt mcap" "byte [0-9]*: " "$tmp/flip.mcap"
mcap_error "not an mcap" "not an MCAP file" "$tmp/fused/report.md"
mcap_error "missing mcap" "cannot open" "$tmp/none.mcap"

if vo --dataset "$ds" --imu off --out "$tmp/vo" >"$tmp/vo.txt" 2>&1; then
  check_run "VO-only run" "$tmp/vo" $((frames / 2))
  if grep -q "mode: VO only" "$tmp/vo/report.md" && grep -q "VO only" "$tmp/vo.txt" && [ ! -e "$tmp/vo/vo_trajectory.tum" ]; then
    ok "VO-only run says VO only"; else bad "VO-only run mode: $(cat "$tmp/vo.txt")"; fi
else
  bad "VO-only run failed: $(cat "$tmp/vo.txt")"
fi

# --overwrite replaces; a trailing slash names the same folder.
if vo --dataset "$ds" --imu off --max-features 150 --out "$tmp/vo/" --overwrite >/dev/null 2>&1 \
   && [ -s "$tmp/vo/trajectory.tum" ] && clean; then ok "--overwrite"; else bad "--overwrite"; fi

# An image folder with the dataset's calibration: VO only, no ground truth.
if vo --images "$ds/mav0/cam0/data" --camera "$ds/mav0/cam0/camera.yaml" --out "$tmp/img" >"$tmp/img.txt" 2>&1 \
   && [ "$(grep -vc '^#' "$tmp/img/trajectory.tum")" -ge $((frames / 2)) ] && [ -s "$tmp/img/points.ply" ] \
   && jq -e '.total > 0' "$tmp/img/timing.json" >/dev/null && [ -s "$tmp/img/report.md" ] && [ -e "$tmp/img/events.log" ]; then
  ok "image folder run"
else
  bad "image folder run: $(cat "$tmp/img.txt")"
fi

# Too few frames to initialise: a negative result, exit 1, outputs still written.
mkdir -p "$tmp/few/mav0/cam0"
cp "$ds/mav0/cam0/camera.yaml" "$ds/mav0/cam0/sensor.yaml" "$tmp/few/mav0/cam0/"
ln -s "$ds/mav0/cam0/data" "$tmp/few/mav0/cam0/data"
head -6 "$ds/mav0/cam0/data.csv" >"$tmp/few/mav0/cam0/data.csv"
vo --dataset "$tmp/few" --out "$tmp/fewout" >/dev/null 2>"$tmp/few.txt"
rc=$?
if [ $rc -eq 1 ] && grep -q "never initialised" "$tmp/few.txt" && [ -e "$tmp/fewout/trajectory.tum" ]; then
  ok "never initialised: exit 1"; else bad "never initialised: exit $rc: $(cat "$tmp/few.txt")"; fi

# --- bad input ----------------------------------------------------------------
expect_error "missing dataset" "$tmp/none: no such dataset" -- --dataset "$tmp/none" --out "$tmp/bad"
mkdir -p "$tmp/nocsv/mav0/cam0/data"
expect_error "no data.csv" "mav0/cam0/data.csv" -- --dataset "$tmp/nocsv" --out "$tmp/bad"
printf '%%YAML:1.0\n---\nmodel: [unclosed\n' >"$tmp/corrupt.yaml"
expect_error "corrupt calibration" "corrupt.yaml" -- --dataset "$ds" --camera "$tmp/corrupt.yaml" --out "$tmp/bad"
printf '%%YAML:1.0\n---\nformat: aploop-camera-1\nmodel: pinhole\nimage_width: 640\nimage_height: 480\nfx: 300\nfy: 300\ncx: 319.5\ncy: 239.5\n' >"$tmp/pinhole640.yaml"
expect_error "pinhole 640x480 on 480x480" "480x480 but the calibration is 640x480" -- --dataset "$ds" --camera "$tmp/pinhole640.yaml" --out "$tmp/bad"
expect_error "poly640 on 480x480" "480x480 but the calibration is 640x480" -- --dataset "$ds" --camera "$src/data/camera/poly640_calib_results.txt" --out "$tmp/bad"
expect_error "--imu maybe" "--imu must be on or off" -- --dataset "$ds" --imu maybe --out "$tmp/bad"
expect_error "--estimator kalman" "--estimator must be ekf or window" -- --dataset "$ds" --estimator kalman --out "$tmp/bad"
expect_error "two sources" "exactly one of --dataset, --images, --video" -- --dataset "$ds" --images "$ds/mav0/cam0/data" --out "$tmp/bad"
expect_error "no source" "exactly one of" -- --out "$tmp/bad"
expect_error "--images without --camera" "need --camera" -- --images "$ds/mav0/cam0/data" --out "$tmp/bad"
expect_error "--out exists" "use --overwrite" -- --dataset "$ds" --out "$tmp/fused"
# --overwrite must never delete the input: --out equal to or containing the dataset.
expect_error "--out is the dataset" "is the input" -- --dataset "$ds" --out "$ds/" --overwrite
expect_error "--out contains the dataset" "is the input" -- --dataset "$ds" --out "$(dirname "$ds")" --overwrite
[ -s "$ds/mav0/cam0/data.csv" ] && ok "dataset intact after refused --out" || bad "dataset damaged by --out"

[ -s "$tmp/fused/trajectory.tum" ] || bad "--out exists: the existing folder was touched"
# Missing parents of --out are created like mkdir -p and removed again when
# the run fails (core/output.hpp; unit-tested in src/core/output_test.cpp).
# --out . --overwrite must not replace the working folder (run inside a scratch one).
mkdir -p "$tmp/cwd" && touch "$tmp/cwd/keep"
cd "$tmp/cwd" || exit 1
expect_error "--out ." "refusing to write the current folder" -- --dataset "$ds" --out . --overwrite
cd - >/dev/null || exit 1
[ -e "$tmp/cwd/keep" ] || bad "--out . --overwrite emptied the working folder"

cp -r "$ds" "$tmp/deleted"
victim=$(ls "$tmp/deleted/mav0/cam0/data" | sed -n 10p)
rm "$tmp/deleted/mav0/cam0/data/$victim"
expect_error "deleted image" "data.csv:11: image file .*$victim does not exist" -- --dataset "$tmp/deleted" --out "$tmp/bad"
cp -r "$ds" "$tmp/truncated"
head -c 2000 "$ds/mav0/cam0/data/$victim" >"$tmp/truncated/mav0/cam0/data/$victim"
expect_error "truncated PNG" "data.csv:11: .*$victim: cannot decode (truncated PNG)" -- --dataset "$tmp/truncated" --out "$tmp/bad"
echo "not a png" >"$tmp/truncated/mav0/cam0/data/$victim"
expect_error "text as PNG" "data.csv:11: .*$victim: cannot decode" -- --dataset "$tmp/truncated" --out "$tmp/bad"

# --- --video -----------------------------------------------------------------
# The video is an input like the dataset: --out its folder with --overwrite
# must refuse and leave the video and its neighbours alone.
cam="$ds/mav0/cam0/camera.yaml"
mkdir -p "$tmp/clips"
head -c 5000 /dev/urandom >"$tmp/clips/clip.avi"
echo "keep me" >"$tmp/clips/notes.txt"
expect_error "--out holds the --video" "is the input" -- --video "$tmp/clips/clip.avi" --camera "$cam" --out "$tmp/clips" --overwrite
if [ -s "$tmp/clips/clip.avi" ] && [ "$(cat "$tmp/clips/notes.txt")" = "keep me" ]; then
  ok "video and its neighbours survive a refused --out"; else bad "--out deleted the video folder: $(ls -a "$tmp/clips")"; fi
# Garbage, a missing device and a refused URL: one line (no FFmpeg/V4L2 chatter).
expect_error "--video garbage" "clip.avi': cannot open" -- --video "$tmp/clips/clip.avi" --camera "$cam" --out "$tmp/bad"
expect_error "--video missing device" "/dev/video9: no such video file or device" -- --video /dev/video9 --camera "$cam" --out "$tmp/bad"
expect_error "--video refused URL" "http://127.0.0.1:9/x.mjpg': cannot open" -- --video http://127.0.0.1:9/x.mjpg --camera "$cam" --out "$tmp/bad"

# A pinhole calibration of the right size is the wrong model for the mirror,
# which the CLI cannot know: it must still finish cleanly (0 or 1), no crash.
sed 's/640/480/; s/319.5/239.5/' "$tmp/pinhole640.yaml" >"$tmp/pinhole480.yaml"
vo --dataset "$ds" --camera "$tmp/pinhole480.yaml" --out "$tmp/pin" >/dev/null 2>"$tmp/pin.txt"
rc=$?
if { [ $rc -eq 0 ] || [ $rc -eq 1 ]; } && [ -s "$tmp/pin/trajectory.tum" ]; then
  ok "pinhole 480x480 on the mirror camera: exit $rc"; else bad "pinhole 480x480: exit $rc: $(cat "$tmp/pin.txt")"; fi

echo "$fails failed"
[ "$fails" -eq 0 ]
