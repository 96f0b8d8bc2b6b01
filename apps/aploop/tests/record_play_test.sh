#!/usr/bin/env bash
# aploop record and play on a DDS domain of their own: a recording of a
# publisher holds what was published; playing it back and recording again
# gives the same messages, byte for byte; bad input exits 2 with one line and
# leaves nothing (a damaged file is refused before anything is published, an
# existing file is never replaced without --overwrite). $1 = aploop, $2 = source.
set -u
bin="$1"
tmp="$(mktemp -d)"
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; rm -rf "$tmp"' EXIT
fails=0
ok() { echo "ok: $1"; }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
export ROS_DOMAIN_ID=$(( ($$ % 200) + 1 ))
ns="/rec$$"

for sub in record play; do
  "$bin" "$sub" --help | grep -q "Example:" && ok "$sub --help example" || bad "$sub --help has no example"
done

# 1. Record a publisher of 40 poses at 40 Hz.
"$bin" record "$ns/pose" "$ns/missing" --duration 4 --quiet --out "$tmp/a.mcap" >"$tmp/rec_a.txt" 2>&1 &
rec=$!
sleep 1
"$bin" topic pub "$ns/pose" geometry_msgs/msg/PoseStamped '{header: {frame_id: map}, pose: {position: {x: 2.5}}}' \
  --rate 40 --count 40 --wait-matching 1 >/dev/null 2>&1
wait $rec
if grep -q "^  $ns/pose \[geometry_msgs/msg/PoseStamped\]: 40$" "$tmp/rec_a.txt" && grep -q "$ns/missing: no publisher seen" "$tmp/rec_a.txt" \
   && "$bin" mcap info "$tmp/a.mcap" | grep -q "$ns/pose .* 40 msgs"; then
  ok "record: 40 of 40 poses"
else
  bad "record: $(cat "$tmp/rec_a.txt")"
fi

# 2. Play it back (rate 2) while recording again: the same 40 samples.
"$bin" record --all --duration 5 --quiet --out "$tmp/b.mcap" >"$tmp/rec_b.txt" 2>&1 &
rec=$!
sleep 1.5
"$bin" play "$tmp/a.mcap" --rate 2 --delay 1 --quiet >"$tmp/play.txt" 2>&1
wait $rec
bytes() { "$bin" mcap info "$1" | grep "$ns/pose" | awk '{print $3, $7}'; }
if grep -q "played 40 of 40 messages" "$tmp/play.txt" && [ -n "$(bytes "$tmp/a.mcap")" ] \
   && [ "$(bytes "$tmp/a.mcap")" = "$(bytes "$tmp/b.mcap")" ]; then
  ok "play -> record: $(bytes "$tmp/b.mcap") (messages, bytes) as recorded"
else
  bad "play -> record: $(cat "$tmp/play.txt") / a: $(bytes "$tmp/a.mcap") b: $(bytes "$tmp/b.mcap")"
fi

# 3. Bad input.
expect_bad() {
  local name="$1" needle="$2"
  shift 2
  "$@" >/dev/null 2>"$tmp/err.txt"
  local rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err.txt")" -eq 1 ] && grep -q "^aploop: error: .*$needle" "$tmp/err.txt"; then
    ok "$name"; else bad "$name: exit $rc: $(cat "$tmp/err.txt")"; fi
}
size=$(stat -c %s "$tmp/a.mcap")
head -c $((size - 20)) "$tmp/a.mcap" >"$tmp/cut.mcap"
expect_bad "play a truncated file" "cut.mcap: byte [0-9]*: the trailing magic is missing" "$bin" play "$tmp/cut.mcap" --quiet
expect_bad "play an unknown topic" "has no topic /nope" "$bin" play "$tmp/a.mcap" --topics /nope --quiet
expect_bad "record without topics" "give topics to record, or --all" "$bin" record --out "$tmp/c.mcap" --quiet
expect_bad "record a bad name" "must not contain" "$bin" record 'a//b' --out "$tmp/c.mcap" --quiet
[ ! -e "$tmp/c.mcap" ] && ok "nothing written on bad input" || bad "bad input wrote $tmp/c.mcap"
sum=$(md5sum <"$tmp/a.mcap")
expect_bad "record over an existing file" "exists (--overwrite replaces it)" "$bin" record --all --duration 1 --out "$tmp/a.mcap" --quiet
[ "$(md5sum <"$tmp/a.mcap")" = "$sum" ] && ok "existing file untouched" || bad "existing file changed"

echo "$fails failed"
[ "$fails" -eq 0 ]
