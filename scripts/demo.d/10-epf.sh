#!/usr/bin/env bash
# Demo of EPF: a photograph shipped by Debian (opencv-doc) gets the thesis's
# noise (sigma 5 + 4 % one-channel impulses) and is denoised in both modes;
# a generated 1-D IMU-like log is filtered as a CSV.
set -euo pipefail
out="$APLOOP_DEMO_OUT/epf"
mkdir -p "$out"
photo=/usr/share/doc/opencv-doc/examples/data/fruits.jpg
"$APLOOP_BIN" noise "$photo" "$out/fruits_noisy.png" --seed 7
echo "default (improved) EPF:"
"$APLOOP_BIN" denoise image "$out/fruits_noisy.png" "$out/fruits_epf.png" --reference "$photo"
echo "reference EPF (thesis settings, window 10x10, tau 10):"
"$APLOOP_BIN" denoise image "$out/fruits_noisy.png" "$out/fruits_reference.png" --mode reference --window 10 --tau 10 --reference "$photo"

# A 6-axis IMU log at 200 Hz: slow motion, white noise, a few spikes.
awk 'BEGIN { srand(3); print "#timestamp [ns],gx,gy,gz,ax,ay,az";
  for (i = 0; i < 2000; i++) {
    t = 1403636579758555392 + i * 5000000; printf "%d", t;
    for (k = 0; k < 6; k++) {
      v = sin(i / (40 + 7 * k)) + ((k < 3) ? 0 : 9.81 * (k == 5));
      n = 0; for (j = 0; j < 12; j++) n += rand(); v += 0.05 * (n - 6);
      if (rand() < 0.01) v += (rand() < 0.5 ? -3 : 3);
      printf ",%.5f", v } printf "\n" } }' > "$out/imu.csv"
"$APLOOP_BIN" denoise signal "$out/imu.csv" "$out/imu_epf.csv"
cat > "$out/report.md" <<REPORT
# EPF demo
- input photo: $photo (opencv-doc), noise: sigma 5 + 4 % impulses (seed 7)
- noisy: fruits_noisy.png, default EPF: fruits_epf.png, reference EPF: fruits_reference.png
- IMU log: imu.csv (2000 samples, 6 channels, spikes), filtered: imu_epf.csv
REPORT
echo "EPF outputs: $out (report.md, PNG images, CSV logs)"
