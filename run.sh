#!/usr/bin/env bash
# Installs what is missing, builds omnisim and runs the main job: the default closed-loop
# scenario (scenarios/default.yaml) with every camera frame rendered. Its outputs go to
# out/default/ (truth.csv, estimates.csv, metrics.json, world.json); the metrics are printed,
# then its report (out/default.html, docs/reports.md) is written and its path printed.
set -euo pipefail
cd "$(dirname "$0")"
scripts/setup.sh omnisim
# A missed expect: threshold (exit 1) still gets its report; the exit code is kept.
code=0
build/omnisim run default --out out/default || code=$?
if ((code > 1)); then exit "$code"; fi
build/omnisim report out/default --out out/default.html
echo
echo "Outputs in out/default/ (the report draws the run over the field map)."
echo "Report: $(pwd)/out/default.html"
echo "Other scenarios: build/omnisim list. Camera models: build/omnisim camera CAMERA.yaml --out grid.png"
exit "$code"
