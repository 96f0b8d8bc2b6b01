#!/usr/bin/env bash
# The bad-input audit of issue 9, one case each: bad input must end with exit
# code 2, exactly one line on stderr naming the culprit, nothing written and
# nothing the user did not name touched. $1 = aploop binary, $2 = source dir.
set -u
bin="$(realpath "$1")"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
photo=/usr/share/doc/opencv-doc/examples/data/fruits.jpg
sc="$src/data/scenarios"

ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }

# expect_error NAME NEEDLE -- command...: exit 2 and one stderr line holding NEEDLE.
expect_error() {
  local name="$1" needle="$2"
  shift 3
  timeout 120 "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
  local rc=$?
  local lines
  lines=$(wc -l <"$tmp/err.txt")
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2: $(head -c 300 "$tmp/err.txt")"; return 1; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines error lines: $(head -c 600 "$tmp/err.txt")"; return 1; fi
  if ! grep -qF -- "$needle" "$tmp/err.txt"; then bad "$name: message lacks '$needle': $(cat "$tmp/err.txt")"; return 1; fi
  ok "$name"
}
# absent NAME PATH...: none of the paths exists.
absent() {
  local name="$1"
  shift
  for p in "$@"; do
    if [ -e "$p" ]; then bad "$name: left $p behind"; return 1; fi
  done
}
# no_staging NAME DIR: no staging or temporary files left in DIR.
no_staging() {
  if ls -a "$2" | grep -q 'aploop-\(staging\|tmp\|old\)'; then bad "$1: left staging files in $2: $(ls -a "$2")"; fi
}
# fingerprint DIR: a listing with checksums, to see that nothing changed.
fingerprint() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 md5sum); }

simargs=(sim --no-images --duration 0.3 --quiet)
sim() { "$bin" "${simargs[@]}" "$@"; }

# --- data loss: sim --out ------------------------------------------------------
mkdir -p "$tmp/work/sub"
echo keep >"$tmp/work/precious.txt"
echo keep >"$tmp/work/sub/precious.txt"
before=$(fingerprint "$tmp/work")
expect_error "sim --out . --overwrite" "current folder" -- env -C "$tmp/work" "$bin" "${simargs[@]}" --out . --overwrite
expect_error "sim --out .. --overwrite" "current folder" -- env -C "$tmp/work/sub" "$bin" "${simargs[@]}" --out .. --overwrite
expect_error "sim --out ./ --overwrite" "current folder" -- env -C "$tmp/work/sub" "$bin" "${simargs[@]}" --out ./ --overwrite
[ "$(fingerprint "$tmp/work")" = "$before" ] || bad "sim --out . / .. touched the working folder"
no_staging "sim --out ." "$tmp/work"
expect_error "sim --out foreign/ (no --overwrite)" "use --overwrite" -- "$bin" "${simargs[@]}" --out "$tmp/work/"
expect_error "sim --out foreign/ --overwrite" "not a folder aploop wrote" -- "$bin" "${simargs[@]}" --out "$tmp/work/" --overwrite
expect_error "sim --out foreign --overwrite" "not a folder aploop wrote" -- "$bin" "${simargs[@]}" --out "$tmp/work" --overwrite
[ "$(fingerprint "$tmp/work")" = "$before" ] || bad "sim --out foreign folder touched it"
no_staging "sim --out foreign" "$tmp"
expect_error "sim --out /" "root folder" -- "$bin" "${simargs[@]}" --out / --overwrite
if sim --out "$tmp/ds" >/dev/null && [ -f "$tmp/ds/.aploop-output" ] \
   && sim --out "$tmp/ds" --overwrite >/dev/null && sim --out "$tmp/ds/" --overwrite >/dev/null \
   && [ -s "$tmp/ds/mav0/state_groundtruth_estimate0/data.csv" ]; then
  ok "sim: a second --overwrite run replaces its own output (also with a trailing slash)"
else
  bad "sim: --overwrite over its own output"
fi
no_staging "sim --overwrite" "$tmp"
expect_error "sim --out own output, no --overwrite" "use --overwrite" -- "$bin" "${simargs[@]}" --out "$tmp/ds"
expect_error "sim --scene unknown" "--scene 'nowhere': unknown scene (known: " -- "$bin" "${simargs[@]}" --scene nowhere --out "$tmp/s1"
absent "sim --scene unknown" "$tmp/s1"

# --- data loss: denoise rewrites its input ---------------------------------------
"$bin" noise "$photo" "$tmp/clean.png" --sigma 0 --impulses 0 2>/dev/null
cp "$tmp/clean.png" "$tmp/in.png"
sum=$(md5sum <"$tmp/in.png")
expect_error "denoise image in in" "is also an input" -- "$bin" denoise image "$tmp/in.png" "$tmp/in.png" -q
expect_error "denoise image in ./in" "is also an input" -- "$bin" denoise image "$tmp/in.png" "$tmp/./in.png" -q
[ "$(md5sum <"$tmp/in.png")" = "$sum" ] || bad "denoise image in in: the input changed"
expect_error "denoise --reference is the output" "is also an input" -- "$bin" denoise image "$tmp/in.png" "$tmp/clean.png" --reference "$tmp/clean.png" -q

# --- partial output: denoise --reference ---------------------------------------
expect_error "--reference missing" "ref.png" -- "$bin" denoise image "$tmp/in.png" "$tmp/out.png" --reference "$tmp/ref.png" -q
absent "--reference missing" "$tmp/out.png"
: >"$tmp/zero.png"
expect_error "--reference zero bytes" "zero.png: empty file" -- "$bin" denoise image "$tmp/in.png" "$tmp/out.png" --reference "$tmp/zero.png" -q
absent "--reference zero bytes" "$tmp/out.png"
"$bin" denoise image "$tmp/in.png" "$tmp/half.png" --window 3 -q
"$bin" noise "$photo" "$tmp/small.bmp" 2>/dev/null
python3 - "$tmp/in.png" "$tmp/grey.pgm" <<'PY'
import struct, sys
# A grey image of the input's size: same size, another type.
w, h = struct.unpack('>II', open(sys.argv[1], 'rb').read()[16:24])
open(sys.argv[2], 'wb').write(b'P5\n%d %d\n255\n' % (w, h) + bytes(w * h))
PY
expect_error "--reference of another type" "grey.pgm: differs in size or type" -- "$bin" denoise image "$tmp/in.png" "$tmp/out.png" --reference "$tmp/grey.pgm" -q
absent "--reference of another type" "$tmp/out.png"
printf 'P5\n4 4\n255\n' >"$tmp/tiny.pgm"; head -c 16 /dev/zero >>"$tmp/tiny.pgm"
expect_error "--reference of another size" "tiny.pgm: differs in size or type" -- "$bin" denoise image "$tmp/in.png" "$tmp/out.png" --reference "$tmp/tiny.pgm" -q
absent "--reference of another size" "$tmp/out.png"
if "$bin" denoise image "$tmp/in.png" "$tmp/out.png" --reference "$tmp/clean.png" -q | grep -q "PSNR against"; then
  ok "--reference valid"; else bad "--reference valid"; fi
rm -f "$tmp/out.png"

# --- partial output: a folder with one corrupt image -------------------------------
mkdir -p "$tmp/frames"
cp "$tmp/clean.png" "$tmp/frames/1.png"
cp "$tmp/clean.png" "$tmp/frames/2.png"
head -c 2000 "$tmp/clean.png" >"$tmp/frames/3.png"
expect_error "denoise folder with a truncated image" "3.png: cannot decode (truncated PNG)" -- "$bin" denoise image "$tmp/frames" "$tmp/frames_out" -q
absent "denoise folder with a truncated image" "$tmp/frames_out"
no_staging "denoise folder" "$tmp"
rm "$tmp/frames/3.png"
if "$bin" denoise image "$tmp/frames" "$tmp/frames_out" -q && [ -s "$tmp/frames_out/2.png" ] \
   && "$bin" denoise image "$tmp/frames" "$tmp/frames_out" -q --overwrite; then
  ok "denoise folder, and --overwrite of its own output"; else bad "denoise folder"; fi
expect_error "denoise folder into its input" "is the input" -- "$bin" denoise image "$tmp/frames" "$tmp/frames" -q --overwrite

# --- one line per corrupt image ---------------------------------------------------
"$bin" noise "$photo" "$tmp/p.jpg" 2>/dev/null
"$bin" noise "$photo" "$tmp/p.tiff" 2>/dev/null
head -c 3000 "$tmp/p.jpg" >"$tmp/trunc.jpg"
head -c 3000 "$tmp/clean.png" >"$tmp/trunc.png"
head -c 3000 "$tmp/small.bmp" >"$tmp/trunc.bmp"
head -c 3000 "$tmp/p.tiff" >"$tmp/trunc.tiff"
{ head -c 200 "$tmp/clean.png"; head -c 5000 /dev/urandom; tail -c 12 "$tmp/clean.png"; } >"$tmp/corrupt.png"
{ head -c 600 "$tmp/p.jpg"; head -c 5000 /dev/zero | tr '\0' 'x'; printf '\xff\xd9'; } >"$tmp/corrupt.jpg"
{ head -c 2 "$tmp/p.tiff"; head -c 4000 /dev/urandom; } >"$tmp/corrupt.tiff"
python3 - "$tmp/five.tiff" <<'PY'
import struct, sys
# A 2x2 uncompressed TIFF with 5 samples per pixel (RGB + 2 extra).
w, h, spp = 2, 2, 5
pixels = bytes(range(w * h * spp))
entries = []
bits_offset = 8
data_offset = bits_offset + 2 * spp
extra_offset = data_offset + len(pixels)
ifd_offset = extra_offset + 4
def e(tag, typ, count, value): entries.append(struct.pack('<HHII', tag, typ, count, value))
e(256, 3, 1, w); e(257, 3, 1, h); e(258, 3, spp, bits_offset); e(259, 3, 1, 1); e(262, 3, 1, 2)
e(273, 4, 1, data_offset); e(277, 3, 1, spp); e(278, 3, 1, h); e(279, 4, 1, len(pixels)); e(284, 3, 1, 1)
e(338, 3, 2, extra_offset)
out = b'II*\x00' + struct.pack('<I', ifd_offset) + struct.pack('<' + 'H' * spp, *([8] * spp)) + pixels
out += struct.pack('<HH', 0, 0)
out += struct.pack('<H', len(entries)) + b''.join(entries) + struct.pack('<I', 0)
open(sys.argv[1], 'wb').write(out)
PY
for f in trunc.jpg trunc.png trunc.bmp trunc.tiff corrupt.png corrupt.jpg corrupt.tiff five.tiff; do
  if expect_error "denoise $f" "$f" -- "$bin" denoise image "$tmp/$f" "$tmp/x_$f.png" -q; then absent "$f" "$tmp/x_$f.png"; fi
  expect_error "noise $f" "$f" -- "$bin" noise "$tmp/$f" "$tmp/y_$f.png"
  absent "noise $f" "$tmp/y_$f.png"
done

# --- CSV: overflow, BOM, wide integers ----------------------------------------------
{ echo "t,x"; for i in $(seq 0 40); do echo "$i,$((i % 3))"; done; echo "41,1e39"; } >"$tmp/big.csv"
expect_error "CSV 1e39 beyond float" "big.csv:43: column 2 ('x'): 1e39 is beyond the filter's float range" -- "$bin" denoise signal "$tmp/big.csv" "$tmp/big_out.csv" -q
absent "CSV 1e39" "$tmp/big_out.csv"
{ echo "t,x"; echo "0,1e400"; } >"$tmp/huge.csv"
expect_error "CSV 1e400 out of double range" "huge.csv:2: column 2: number out of range" -- "$bin" denoise signal "$tmp/huge.csv" "$tmp/huge_out.csv" -q
{ printf '1e400,2\n'; for i in $(seq 0 40); do echo "$i,$((i % 3))"; done; } >"$tmp/huge1.csv"
expect_error "CSV 1e400 in the first row is not a header" "huge1.csv:1: column 1: number out of range" -- "$bin" denoise signal "$tmp/huge1.csv" "$tmp/huge_out.csv" -q
{ printf '\xef\xbb\xbf'; for i in $(seq 0 49); do echo "$((i % 4)),$((i % 3))"; done; } >"$tmp/bom.csv"
if "$bin" denoise signal "$tmp/bom.csv" "$tmp/bom_out.csv" 2>"$tmp/bom.txt" && grep -q "50 rows, 2 columns filtered" "$tmp/bom.txt" \
   && [ "$(wc -l <"$tmp/bom_out.csv")" -eq 50 ] && ! head -c 3 "$tmp/bom_out.csv" | grep -q $'\xef\xbb\xbf'; then
  ok "CSV with a BOM and no header: every row is data"; else bad "CSV BOM: $(cat "$tmp/bom.txt")"; fi
{ echo "gx,t,gy"; for i in $(seq 0 99); do echo "$((i % 7)).5,14036365797585553$((10 + i % 90)),$((i % 5))"; done; } >"$tmp/wide.csv"
if "$bin" denoise signal "$tmp/wide.csv" "$tmp/wide_out.csv" 2>"$tmp/wide.txt" && grep -q "2 columns filtered" "$tmp/wide.txt" \
   && diff <(cut -d, -f2 "$tmp/wide.csv") <(cut -d, -f2 "$tmp/wide_out.csv") >/dev/null; then
  ok "CSV: a 19-digit column that is not the first is kept exact"; else bad "CSV wide integers: $(cat "$tmp/wide.txt")"; fi
expect_error "CSV: filtering a 19-digit column is refused" "wide.csv:2: column 2 ('t') holds the integer 1403636579758555310" -- "$bin" denoise signal "$tmp/wide.csv" "$tmp/wide_t.csv" --columns t -q
absent "CSV wide --columns" "$tmp/wide_t.csv"
expect_error "stream: a 19-digit column is refused" "stdin:2: column 2 holds the integer" -- "$bin" denoise stream --tau 1 --columns 1 <"$tmp/wide.csv"
expect_error "stream: 1e39 beyond float" "stdin:43: column 2" -- "$bin" denoise stream --tau 1 <"$tmp/big.csv"

# --- scene: deep nesting, ids, size limit ---------------------------------------------
deep=$(python3 -c 'print("[" * 100000 + "]" * 100000)')
head='{"format": "aploop.scene/1", "objects": [{"id": 0, "name": "table", "kinds": ["support"]'
printf '%s, "properties": {"p": %s}}]}' "$head" "$deep" >"$tmp/deep_property.json"
printf '%s, "on": %s}]}' "$head" "$deep" >"$tmp/deep_on.json"
printf '%s}], "sem": [[%s]]}' "$head" "$deep" >"$tmp/deep_sem.json"
printf '%s}], "touching": [%s]}' "$head" "$deep" >"$tmp/deep_touching.json"
for f in deep_property deep_on deep_sem deep_touching; do
  expect_error "scene $f" "$f.json: JSON nested deeper than 64 levels" -- "$bin" scene "$tmp/$f.json" --dot "$tmp/$f.dot"
  absent "scene $f" "$tmp/$f.dot"
done
printf '{"format": "aploop.scene/1", "objects": [{"id": 4294967296, "name": "table"}]}' >"$tmp/id.json"
expect_error "scene id 2^32" "id.json: objects[0]: 'id': must be an integer in [0, 2147483647], got 4294967296" -- "$bin" scene "$tmp/id.json"
python3 -c '
import json, sys
objs = [{"id": 0, "name": "table", "kinds": ["support"]}] + [{"id": k, "name": "o%d" % k, "on": "table"} for k in range(1, 3000)]
json.dump({"format": "aploop.scene/1", "objects": objs, "touching": [["table", "o%d" % k] for k in range(1, 3000)]}, open(sys.argv[1], "w"))
' "$tmp/many.json"
expect_error "scene with 3000 objects" "many.json: 3000 objects; a scene holds at most 64" -- "$bin" scene "$tmp/many.json"
expect_error "plan with 3000 objects" "many.json: 3000 objects" -- "$bin" plan "$tmp/many.json" --action "put on top" --main o1 --secondary o2

# --- plan: unbounded --max-plans, partial outputs, --emit-pddl with a recipe -------------
expect_error "plan --max-plans -1" "--max-plans -1: must be in 1..10000" -- "$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate --all --max-plans -1
expect_error "plan --max-expansions -1" "--max-expansions -1" -- "$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate --max-expansions -1
echo "a file" >"$tmp/afile"
expect_error "plan --emit-pddl onto a file" "afile: exists and is not a folder" -- "$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate --output "$tmp/plan.txt" --emit-pddl "$tmp/afile"
absent "plan --emit-pddl onto a file" "$tmp/plan.txt"
[ "$(cat "$tmp/afile")" = "a file" ] || bad "plan --emit-pddl changed the file"
no_staging "plan --emit-pddl" "$tmp"
expect_error "plan --emit-pddl with a recipe" "--recipe 'slice the cucumber' plans several targets" -- "$bin" plan "$sc/scenario4.json" --rules "$src/data/rules/kitchen.json" --recipe 'slice the cucumber' --emit-pddl "$tmp/pddl_recipe" --output "$tmp/plan.txt"
absent "plan --emit-pddl with a recipe" "$tmp/pddl_recipe" "$tmp/plan.txt"
cp "$sc/scenario2.json" "$tmp/s2.json"
expect_error "plan --output onto the scene" "is also an input" -- "$bin" plan "$tmp/s2.json" --action "put on top" --main "cutting board" --secondary plate --output "$tmp/s2.json"
cmp -s "$sc/scenario2.json" "$tmp/s2.json" || bad "plan --output changed the scene"
if "$bin" plan "$sc/scenario2.json" --action "put on top" --main "cutting board" --secondary plate --output "$tmp/plan.txt" --emit-pddl "$tmp/pddl" 2>/dev/null \
   && [ -s "$tmp/plan.txt" ] && [ -s "$tmp/pddl/domain.pddl" ] && [ -s "$tmp/pddl/plan.txt" ]; then
  ok "plan --output with --emit-pddl"; else bad "plan --output with --emit-pddl"; fi

# --- eval: far from the origin, identical poses, foreign --out ------------------------------
awk 'BEGIN { for (k = 0; k < 40; k++) { t = k / 10; printf "%.6f %.6f %.6f 1.0 0 0 0 1\n", t, 1e9 + cos(t), -1e9 + sin(t) } }' >"$tmp/far.tum"
if timeout 60 "$bin" eval --gt "$tmp/far.tum" --est "$tmp/far.tum" --out "$tmp/far" >/dev/null && [ -s "$tmp/far/top_view.png" ]; then
  ok "eval far from the origin finishes"; else bad "eval far from the origin"; fi
awk 'BEGIN { for (k = 0; k < 40; k++) printf "%.6f 1e12 0 0 0 0 0 1\n", k / 10 }' >"$tmp/flat.tum"
if timeout 60 "$bin" eval --gt "$tmp/flat.tum" --est "$tmp/flat.tum" --out "$tmp/flat" >/dev/null && [ -s "$tmp/flat/top_view.png" ]; then
  ok "eval of a standing trajectory far away finishes"; else bad "eval of a standing trajectory"; fi
awk 'BEGIN { for (k = 0; k < 40; k++) printf "%.6f 2 3 4 0 0 0 1\n", k / 10 }' >"$tmp/same.tum"
expect_error "eval sim3 on identical poses" "same.tum: sim3 alignment: the estimate's matched positions are all the same point" -- "$bin" eval --gt "$tmp/far.tum" --est "$tmp/same.tum" --align sim3 --out "$tmp/same_out"
absent "eval identical" "$tmp/same_out"
before=$(fingerprint "$tmp/work")
expect_error "eval --out foreign folder" "use --overwrite" -- "$bin" eval --gt "$tmp/far.tum" --est "$tmp/far.tum" --out "$tmp/work"
expect_error "eval --out foreign folder --overwrite" "not a folder aploop wrote" -- "$bin" eval --gt "$tmp/far.tum" --est "$tmp/far.tum" --out "$tmp/work" --overwrite
[ "$(fingerprint "$tmp/work")" = "$before" ] || bad "eval touched a foreign folder"
if "$bin" eval --gt "$tmp/far.tum" --est "$tmp/far.tum" --out "$tmp/far" --overwrite >/dev/null; then
  ok "eval --overwrite of its own output"; else bad "eval --overwrite"; fi
no_staging "eval" "$tmp"

# --- the CLI itself ---------------------------------------------------------------------
expect_error "unknown option" "--no-such-flag" -- "$bin" scene "$sc/scenario1.json" --no-such-flag
expect_error "bad --log-level" "log level 'loud'" -- "$bin" --log-level loud scene "$sc/scenario1.json"
if "$bin" -v scene "$sc/scenario1.json" >/dev/null && "$bin" --log-level error scene "$sc/scenario1.json" >/dev/null; then
  ok "--verbose and --log-level"; else bad "--verbose and --log-level"; fi
"$bin" --help | grep -q "3 an internal error" && ok "--help lists the exit codes" || bad "--help exit codes"

echo "$fails failed"
[ "$fails" -eq 0 ]
