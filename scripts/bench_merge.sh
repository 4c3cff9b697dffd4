#!/usr/bin/env bash
# omnisim merge over many job folders (docs/benchmarks.md, "Sweeps"): runs one real job of
# waypoint_odometry, copies its folder to N jobs (default 10000) of a two-axis sweep (jobs.csv
# as omnisim sweep writes it), and times `omnisim merge` on them twice (the first run reads the
# files from the page cache as written, like a merge right after a sweep).
# With METRICS.json, that file is copied instead (a run of a scenario with more metrics).
#   scripts/bench_merge.sh [build/omnisim] [N] [METRICS.json]
set -euo pipefail
cd "$(dirname "$0")/.."
omnisim=${1:-build/omnisim}
n=${2:-10000}
work=$(mktemp -d /tmp/omnisim_bench_merge.XXXXXX)
trap 'rm -rf "$work"' EXIT

if (($# >= 3)); then
  metrics=$3
else
  printf 'scenario: waypoint_odometry\nseeds: [1]\n' > "$work/one.yaml"
  "$omnisim" sweep "$work/one.yaml" --out "$work/one" --jobs 1 --no-progress > /dev/null
  metrics="$work/one/jobs/00000/out/metrics.json"
fi
echo "metrics.json of one job: $(grep -c '": ' "$metrics") lines, $(wc -c < "$metrics") bytes"

sweep="$work/sweep"
mkdir -p "$sweep/jobs"
{
  echo "job,cell,seed,robots.r1.controller.speed,robots.r1.odometry.translation_variance_per_metre"
  for ((j = 0; j < n; ++j)); do
    printf '%05d,%d,%d,%s,%s\n' "$j" $((j / 10)) $((j % 10 + 1)) "0.$((j / 100 % 10 + 1))" "0.000$((j / 10 % 10 + 1))"
  done
} > "$sweep/jobs.csv"
for ((j = 0; j < n; ++j)); do
  d=$(printf '%s/jobs/%05d/out' "$sweep" "$j")
  mkdir -p "$d"
  cp "$metrics" "$d/metrics.json"
done
for run in 1 2; do
  start=$(date +%s%N)
  "$omnisim" merge "$sweep" > /dev/null
  end=$(date +%s%N)
  echo "merge of $n job folders, run $run: $(((end - start) / 1000000)) ms"
done
echo "sweep.csv $(wc -l < "$sweep/sweep.csv") lines, summary.csv $(wc -l < "$sweep/summary.csv") lines"
