#!/usr/bin/env bash
# aploop eval end to end: identical trajectories give zero error, a scaled
# copy is recovered by --align sim3, bad input exits 2 with one line.
set -euo pipefail
bin="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# A 40-pose circle-ish ground truth and an estimate at half the scale, shifted.
awk 'BEGIN { for (k = 0; k < 40; k++) { t = k / 10; printf "%.6f %.6f %.6f 1.0 0 0 0 1\n", t, cos(t), sin(t) } }' >"$tmp/gt.tum"
awk 'BEGIN { for (k = 0; k < 40; k++) { t = k / 10; printf "%.6f %.6f %.6f 0.5 0 0 0 1\n", t, 0.5 * cos(t) + 3, 0.5 * sin(t) } }' >"$tmp/est.tum"

"$bin" eval --gt "$tmp/gt.tum" --est "$tmp/gt.tum" --out "$tmp/same" >"$tmp/same.txt"
grep -q "ATE RMSE             0.0000 m" "$tmp/same.txt"
for f in summary.json summary.md top_view.png error_over_distance.png; do test -s "$tmp/same/$f"; done
grep '"ate_rmse_m"' "$tmp/same/summary.json" | tr -d ', ' | awk -F: '{ exit !($2 + 0 < 1e-9) }'

"$bin" eval --gt "$tmp/gt.tum" --est "$tmp/est.tum" --align sim3 --out "$tmp/sim3" >"$tmp/sim3.txt"
grep -q "scale 2.000000" "$tmp/sim3.txt"
grep -q "ATE RMSE             0.0000 m" "$tmp/sim3.txt"
# SE(3) cannot explain the scale: a clearly non-zero error.
"$bin" eval --gt "$tmp/gt.tum" --est "$tmp/est.tum" --align se3 >"$tmp/se3.txt"
! grep -q "ATE RMSE             0.0000 m" "$tmp/se3.txt"

# Bad input: exit 2, one line, no outputs.
set +e
"$bin" eval --gt "$tmp/missing.tum" --est "$tmp/est.tum" --out "$tmp/bad" 2>"$tmp/err.txt"
code=$?
set -e
test "$code" -eq 2
test "$(wc -l <"$tmp/err.txt")" -eq 1
grep -q "no such trajectory file" "$tmp/err.txt"
test ! -e "$tmp/bad"
set +e
"$bin" eval --gt "$tmp/gt.tum" --est "$tmp/est.tum" --align affine 2>"$tmp/err2.txt"
code=$?
set -e
test "$code" -eq 2
grep -q "unknown alignment" "$tmp/err2.txt"
# No overlap in time: an expected negative result, exit 1.
awk 'BEGIN { for (k = 0; k < 40; k++) printf "%.6f 0 0 0 0 0 0 1\n", 100 + k }' >"$tmp/late.tum"
set +e
"$bin" eval --gt "$tmp/gt.tum" --est "$tmp/late.tum" 2>/dev/null
code=$?
set -e
test "$code" -eq 1
echo "eval CLI OK"
