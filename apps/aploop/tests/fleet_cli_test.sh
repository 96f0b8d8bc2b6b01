#!/usr/bin/env bash
# aploop fleet merge / replay / compare on a DDS domain of their own, in one
# host (no namespaces, no root): two replayed robots are merged within the
# bounds and `compare` says so (exit 0), and says otherwise (exit 1) when
# the bounds are tighter than any estimate can be; bad input exits 2 with
# one line and writes nothing. $1 = aploop, $2 = source.
set -u
bin="$1"
tmp="$(mktemp -d)"
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))

for sub in merge replay compare truth; do
  "$bin" fleet "$sub" --help | grep -q "Example:" && ok "fleet $sub --help example" \
    || bad "fleet $sub --help has no example"
done

# Bad input: exit 2, one line, nothing written.
expect_2() {  # expect_2 WHAT ARGS...
  local what="$1"
  shift
  "$bin" "$@" >"$tmp/out.txt" 2>"$tmp/err.txt"
  local code=$?
  if [ "$code" -eq 2 ] && [ "$(wc -l <"$tmp/err.txt")" -eq 1 ]; then ok "$what: exit 2, one line"
  else bad "$what: exit $code, stderr: $(cat "$tmp/err.txt")"; fi
}
expect_2 "unknown robot" fleet replay --robot nobody --truth "$tmp/t.json" --wait-matching 0
test -e "$tmp/t.json" && bad "unknown robot: truth file written" || ok "unknown robot: nothing written"
expect_2 "unknown world" fleet replay --robot wheelpi1 --world moon --wait-matching 0
expect_2 "negative duration" fleet merge --duration -1
echo '{}' >"$tmp/exists.json"
expect_2 "existing summary" fleet merge --duration 1 --out "$tmp/exists.json"
grep -qx '{}' "$tmp/exists.json" && ok "existing summary kept" || bad "existing summary replaced"
expect_2 "missing summary" fleet compare "$tmp/none.json" "$tmp/none2.json"
expect_2 "missing trajectory" fleet truth --robot w1 --gt "$tmp/none.tum" --est "$tmp/none.tum" \
  --out "$tmp/truth.json"
test -e "$tmp/truth.json" && bad "missing trajectory: truth file written" \
  || ok "missing trajectory: nothing written"

# fleet truth: an estimate that is the truth seen from a frame turned by 90
# degrees and scaled by 1/2 gives scale 2 and a zero alignment error.
printf '%s\n' '0 0 0 0 0 0 0 1' '1 1 0 0 0 0 0 1' '2 1 1 0 0 0 0 1' '3 0 1 0.5 0 0 0 1' \
  '4 2 1 1 0 0 0 1' >"$tmp/gt.tum"
printf '%s\n' '0 0 0 0 0 0 0 1' '1 0 -0.5 0 0 0 0 1' '2 0.5 -0.5 0 0 0 0 1' \
  '3 0.5 0 0.25 0 0 0 1' '4 0.5 -1 0.5 0 0 0 1' >"$tmp/est.tum"
if "$bin" fleet truth --robot w1 --gt "$tmp/gt.tum" --est "$tmp/est.tum" --out "$tmp/truth.json" \
  >"$tmp/truth.out" && grep -q "5 poses, .*alignment rms 0.000 m, scale 2.0000" "$tmp/truth.out" \
  && grep -q '"travelled_m"' "$tmp/truth.json"; then
  ok "fleet truth: scale 2, exact alignment"
else
  bad "fleet truth: $(cat "$tmp/truth.out")"
fi
expect_2 "no poses from --from on" fleet truth --robot w1 --gt "$tmp/gt.tum" --est "$tmp/est.tum" \
  --from 10 --out "$tmp/truth2.json"

# Two robots at 4x real time (14 s of scenario, about 3.5 s), merged.
"$bin" fleet merge --duration 10 --out "$tmp/merge.json" --quiet >"$tmp/merge.out" 2>&1 &
merge=$!
pids+=($merge)
for r in wheelpi1 wheelpi2; do
  "$bin" fleet replay --robot $r --world indoor --seed 4 --duration 14 --rate 4 --quiet \
    --truth "$tmp/$r.json" >"$tmp/$r.out" 2>&1 &
  pids+=($!)
done
wait $merge
if "$bin" fleet compare "$tmp/merge.json" "$tmp/wheelpi1.json" "$tmp/wheelpi2.json" >"$tmp/cmp.txt"; then
  ok "two robots merged within 1 deg, 2 % travelled, 2 % scale"
else
  bad "compare: $(cat "$tmp/cmp.txt" "$tmp/merge.out")"
fi
# No estimate is exact: a zero bound must fail, with exit 1.
"$bin" fleet compare "$tmp/merge.json" "$tmp/wheelpi1.json" "$tmp/wheelpi2.json" \
  --max-rotation-deg 0 >"$tmp/cmp0.txt"
code=$?
[ "$code" -eq 1 ] && grep -q "NOT within bounds" "$tmp/cmp0.txt" && ok "zero bound: exit 1" \
  || bad "zero bound: exit $code: $(cat "$tmp/cmp0.txt")"
[ "$(jq '[.sessions[] | select(.merged)] | length' "$tmp/merge.json")" -eq 2 ] \
  && ok "summary: 2 sessions merged" || bad "summary: $(jq -c .sessions "$tmp/merge.json")"

[ "$fails" -eq 0 ] && echo "fleet cli ok" || { echo "$fails failures"; exit 1; }
