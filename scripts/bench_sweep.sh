#!/usr/bin/env bash
# The local engine's speed-up and overhead (docs/benchmarks.md, "Sweeps"): N jobs (default
# 1000) of waypoint_odometry cut to DURATION s (default 1; `full`: the scenario's own 12 s),
# run with 1 worker and with 2, each then merged. Prints
# the wall times, the speed-up, and the overhead: the wall time of planning, scheduling and
# merging beyond the jobs' own (the sum of their processes' run times, DIR/local.joblog, over
# the workers), as a share of the latter. Then the CPU time (user + sys, /usr/bin/time) of the
# plan alone (--engine slurm without --submit: the folder and the script, nothing run), of the
# sweep with its forked jobs, and of the merge: on a shared machine the wall times measure the
# other load, the CPU times the work.
#   scripts/bench_sweep.sh [build/omnisim] [N] [DURATION|full]
set -euo pipefail
cd "$(dirname "$0")/.."
omnisim=$(realpath "${1:-build/omnisim}")
n=${2:-1000}
duration=${3:-1}
work=$(mktemp -d /tmp/omnisim_bench_sweep.XXXXXX)
trap 'rm -rf "$work"' EXIT
if [ "$duration" = full ]; then
  printf 'scenario: waypoint_odometry\nseeds: {from: 1, to: %d}\n' "$n" > "$work/sweep.yaml"
else
  printf 'scenario: waypoint_odometry\nseeds: {from: 1, to: %d}\naxes:\n  duration: [%s]\n' "$n" "$duration" > "$work/sweep.yaml"
fi
cpu_ms() { awk '{ printf "%d", ($1 + $2) * 1000 }' "$1"; }
declare -A wall
for workers in 1 2; do
  start=$(date +%s%N)
  /usr/bin/time -f '%U %S' -o "$work/sweep$workers.cpu" \
    "$omnisim" sweep "$work/sweep.yaml" --out "$work/w$workers" --jobs "$workers" --no-progress > /dev/null
  /usr/bin/time -f '%U %S' -o "$work/merge$workers.cpu" "$omnisim" merge "$work/w$workers" > /dev/null
  end=$(date +%s%N)
  wall[$workers]=$(((end - start) / 1000000))
  # The jobs' own time: the sum of their run times (JobRuntime, s), in ms.
  own=$(awk -F'\t' 'NR > 1 { s += $4 } END { printf "%d", s * 1000 }' "$work/w$workers/local.joblog")
  echo "$n jobs ($duration s), $workers worker(s): sweep + merge $((wall[$workers])) ms; the jobs' own time $own ms" \
       "($((own / workers)) ms per worker); overhead $(((wall[$workers] - own / workers) * 100 / (own / workers))) %"
  echo "  CPU (user + sys): sweep with its jobs $(cpu_ms "$work/sweep$workers.cpu") ms, merge $(cpu_ms "$work/merge$workers.cpu") ms"
done
echo "speed-up of 2 workers over 1: $((wall[1] * 100 / wall[2]))/100"
/usr/bin/time -f '%U %S' -o "$work/plan.cpu" \
  "$omnisim" sweep "$work/sweep.yaml" --out "$work/plan" --engine slurm --no-progress > /dev/null
echo "CPU (user + sys) of the plan alone: $(cpu_ms "$work/plan.cpu") ms for $n jobs"
