#!/usr/bin/env bash
# Demo step (robot): the FlyPi's node graph flies the office flight in
# simulation on its own estimate (EVO fused with the IMU, cascaded PID,
# mixer, motors), then `aploop eval` draws the true path against the
# estimate the controller flew on. Runs in lockstep (simulated time, the
# same flight on every machine, about 40 s on 2 idle cores). The EKF's
# divergence at touch-down (the simulated IMU felt no floor) is fixed, but
# lockstep seed 5 still diverges 1.45 s after it (docs/benchmarks.md,
# "After the touch-down fix"), and a steady-clock run on a loaded machine
# can lose its pose; this step would report either as a failure.
set -euo pipefail
: "${APLOOP_BIN:?}" "${APLOOP_DEMO_OUT:?}" "${APLOOP_ROOT:?}"
out="$APLOOP_DEMO_OUT/robot"
mkdir -p "$out"
echo "robot demo: flying robots/flypi-sim.yaml in the office world for 40 s ..."
"$APLOOP_BIN" robot run "$APLOOP_ROOT/robots/flypi-sim.yaml" --sim office --duration 40 \
  --clock lockstep --out "$out/flypi" --overwrite >"$out/flypi.log"
"$APLOOP_BIN" eval --gt "$out/flypi/truth.tum" --est "$out/flypi/estimate.tum" --align none \
  --overwrite --out "$out/flypi-eval" >/dev/null
cp "$out/flypi-eval/top_view.png" "$out/flight.png"
sed 's/^/  /' "$out/flypi/flight.txt"
echo "robot demo: outputs        $out/flypi (summary.txt, TUM paths), $out/flight.png (true path vs estimate)"
