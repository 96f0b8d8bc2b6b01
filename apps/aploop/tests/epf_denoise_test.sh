#!/usr/bin/env bash
# End-to-end checks of `aploop denoise`: results are written, bad input gives
# a one-line error naming what and where, exit code 2, and no output file.
set -u
bin="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
photo=/usr/share/doc/opencv-doc/examples/data/fruits.jpg

ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }

# expect_error NAME NEEDLE OUTPUT -- command...: exit 2, one stderr line containing NEEDLE, OUTPUT absent.
expect_error() {
  local name="$1" needle="$2" output="$3"
  shift 4
  "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
  local rc=$?
  local lines
  lines=$(wc -l <"$tmp/err.txt")
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines error lines: $(cat "$tmp/err.txt")"; return; fi
  if ! grep -q -- "$needle" "$tmp/err.txt"; then bad "$name: message lacks '$needle': $(cat "$tmp/err.txt")"; return; fi
  if [ -n "$output" ] && [ -e "$output" ]; then bad "$name: left $output behind"; return; fi
  if ls -a "$tmp" | grep -q '\.tmp'; then bad "$name: left a temporary file"; return; fi
  ok "$name"
}

# --- images -----------------------------------------------------------------
if "$bin" denoise image "$photo" "$tmp/a.png" -q && [ -s "$tmp/a.png" ]; then ok "image written"; else bad "image"; fi
if "$bin" denoise image "$photo" "$tmp/r.png" --mode reference --window 10 --tau 10 -q && [ -s "$tmp/r.png" ]; then
  ok "reference mode"; else bad "reference mode"; fi
if "$bin" denoise image "$photo" "$tmp/w.png" --window 5x7 -q; then ok "rectangular window"; else bad "rectangular window"; fi
mkdir -p "$tmp/in"
cp "$photo" "$tmp/in/1.jpg"
cp "$tmp/a.png" "$tmp/in/2.png"
if "$bin" denoise image "$tmp/in" "$tmp/outdir" 2>"$tmp/progress.txt" && [ -s "$tmp/outdir/1.jpg" ] && [ -s "$tmp/outdir/2.png" ] \
   && grep -q "denoise: 2/2" "$tmp/progress.txt"; then ok "folder with progress"; else bad "folder: $(cat "$tmp/progress.txt")"; fi

expect_error "missing input" "no such file" "$tmp/x.png" -- "$bin" denoise image "$tmp/none.png" "$tmp/x.png"
echo "not an image" >"$tmp/fake.png"
expect_error "not an image" "fake.png: cannot decode" "$tmp/x.png" -- "$bin" denoise image "$tmp/fake.png" "$tmp/x.png"
: >"$tmp/empty.png"
expect_error "empty file" "empty.png" "$tmp/x.png" -- "$bin" denoise image "$tmp/empty.png" "$tmp/x.png"
expect_error "window 0" "--window" "$tmp/x.png" -- "$bin" denoise image "$photo" "$tmp/x.png" --window 0
expect_error "window too large" "must be <= the data's size" "$tmp/x.png" -- "$bin" denoise image "$photo" "$tmp/x.png" --window 5000
expect_error "tau negative" "--tau" "$tmp/x.png" -- "$bin" denoise image "$photo" "$tmp/x.png" --tau -1
expect_error "tau NaN" "--tau" "$tmp/x.png" -- "$bin" denoise image "$photo" "$tmp/x.png" --tau nan
expect_error "bad window text" "--window" "$tmp/x.png" -- "$bin" denoise image "$photo" "$tmp/x.png" --window 3xz
expect_error "output folder missing" "does not exist" "$tmp/nodir/x.png" -- "$bin" denoise image "$photo" "$tmp/nodir/x.png"

# --- signals ----------------------------------------------------------------
{
  echo "#timestamp [ns],gx,gy"
  for i in $(seq 0 199); do echo "14036365797585553$((10 + i % 90)),$((i % 7)).5,$((i % 5))"; done
} >"$tmp/imu.csv"
if "$bin" denoise signal "$tmp/imu.csv" "$tmp/imu_out.csv" -q && [ "$(wc -l <"$tmp/imu_out.csv")" -eq 201 ] \
   && head -1 "$tmp/imu_out.csv" | grep -q "^#timestamp \[ns\],gx,gy$" \
   && diff <(cut -d, -f1 "$tmp/imu.csv") <(cut -d, -f1 "$tmp/imu_out.csv") >/dev/null; then
  ok "signal: header and 19-digit timestamps kept"
else
  bad "signal"
fi
if "$bin" denoise signal "$tmp/imu.csv" "$tmp/imu_gx.csv" --columns gx -q \
   && diff <(cut -d, -f3 "$tmp/imu.csv") <(cut -d, -f3 "$tmp/imu_gx.csv") >/dev/null; then
  ok "signal: unselected column passed through"; else bad "signal --columns"; fi
printf 't,x\n0,1\n1,nan\n2,3\n' >"$tmp/nan.csv"
expect_error "CSV NaN" "nan.csv:3" "$tmp/o.csv" -- "$bin" denoise signal "$tmp/nan.csv" "$tmp/o.csv"
printf 't,x\n0,1\n1,inf\n' >"$tmp/inf.csv"
expect_error "CSV Inf" "inf.csv:3" "$tmp/o.csv" -- "$bin" denoise signal "$tmp/inf.csv" "$tmp/o.csv"
printf 't,x\n0,1\n1,2,3\n' >"$tmp/ragged.csv"
expect_error "CSV ragged" "ragged.csv:3: ragged" "$tmp/o.csv" -- "$bin" denoise signal "$tmp/ragged.csv" "$tmp/o.csv"
printf 't,x\n0,1\n1,abc\n' >"$tmp/text.csv"
expect_error "CSV non-numeric" "text.csv:3" "$tmp/o.csv" -- "$bin" denoise signal "$tmp/text.csv" "$tmp/o.csv"
expect_error "CSV unknown column" "no column 'gz'" "$tmp/o.csv" -- "$bin" denoise signal "$tmp/imu.csv" "$tmp/o.csv" --columns gz
expect_error "signal shorter than window" "must be <= the data's size" "$tmp/o.csv" -- "$bin" denoise signal "$tmp/imu.csv" "$tmp/o.csv" --window 500

# --- stream -----------------------------------------------------------------
"$bin" denoise stream --noise-sigma 0.5 <"$tmp/imu.csv" >"$tmp/stream.csv"
"$bin" denoise signal "$tmp/imu.csv" "$tmp/batch.csv" --noise-sigma 0.5 -q
if [ $? -eq 0 ] && [ "$(wc -l <"$tmp/stream.csv")" -eq 201 ]; then ok "stream: one line per sample"; else bad "stream"; fi
expect_error "stream without noise level" "--noise-sigma" "" -- "$bin" denoise stream </dev/null
printf 't,x\n0,1\n1,nan\n' >"$tmp/s.csv"
expect_error "stream NaN" "stdin:3" "" -- "$bin" denoise stream --tau 3 <"$tmp/s.csv"

# --- help -------------------------------------------------------------------
for sub in image signal stream; do
  if "$bin" denoise "$sub" --help | grep -q "Example"; then ok "help $sub"; else bad "help $sub"; fi
done

echo "$fails failed"
[ "$fails" -eq 0 ]
