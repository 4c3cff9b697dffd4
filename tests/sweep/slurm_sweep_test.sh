#!/usr/bin/env bash
# A 20-job sweep through a one-node Slurm (scripts/slurm_local.sh: munged, slurmctld, slurmd on
# this machine) with sbatch --array, against the same sweep on the local engine: every job's
# metrics.json (but its wall-clock lines) and the merged sweep.csv and summary.csv
# (--no-wall-clock) the same bytes (docs/sweeps.md). Exit 77 (skipped) when not root: the
# daemons need it.
#   tests/sweep/slurm_sweep_test.sh OMNISIM SOURCE_DIR
set -euo pipefail
omnisim=$1
source_dir=$2
if ((EUID != 0)); then echo "skipped: starting slurmd needs root"; exit 77; fi
work=$(mktemp -d /tmp/omnisim_slurm_test.XXXXXX)
cleanup() {
  "$source_dir/scripts/slurm_local.sh" stop "$work/cluster" || true
  rm -rf "$work"
}
trap cleanup EXIT
"$source_dir/scripts/slurm_local.sh" start "$work/cluster"
export SLURM_CONF="$work/cluster/slurm.conf"

printf 'scenario: waypoint_odometry\nseeds: {from: 1, to: 10}\naxes:\n  duration: [1, 2]\n' > "$work/sweep.yaml"
"$omnisim" sweep "$work/sweep.yaml" --out "$work/slurm" --engine slurm --jobs 4 --submit --no-progress
grep -q -- '--array=0-19%4' "$work/slurm/slurm.sh"
"$omnisim" sweep "$work/sweep.yaml" --out "$work/local" --jobs 2 --no-progress
jobs=0
for job in "$work"/local/jobs/*/; do
  name=$(basename "$job")
  diff <(grep -v -e '"timing\.' -e time_ms "$job/out/metrics.json") \
       <(grep -v -e '"timing\.' -e time_ms "$work/slurm/jobs/$name/out/metrics.json")
  jobs=$((jobs + 1))
done
[[ $jobs == 20 ]] || { echo "expected 20 jobs, found $jobs"; exit 1; }
for dir in local slurm; do "$omnisim" merge "$work/$dir" --no-wall-clock > /dev/null; done
cmp "$work/local/sweep.csv" "$work/slurm/sweep.csv"
cmp "$work/local/summary.csv" "$work/slurm/summary.csv"
[[ $(wc -l < "$work/slurm/sweep.csv") == 21 ]]
# Resumed: nothing left to run, no submission.
"$omnisim" sweep "$work/sweep.yaml" --out "$work/slurm" --engine slurm --jobs 4 --submit --no-progress | grep -q '20 of 20 jobs done (20 before this run)'
# A MaxArraySize of 8: three arrays submitted in turn, the same merged files.
"$omnisim" sweep "$work/sweep.yaml" --out "$work/split" --engine slurm --jobs 4 --max-array-size 8 --submit --no-progress \
  | grep -q '20 of 20 jobs done (0 before this run), 0 failed'
[[ ! -e "$work/split/slurm.sh" ]]
grep -q -- '--array=0-7%4' "$work/split/slurm_001.sh"
grep -q -- '--array=0-7%4' "$work/split/slurm_002.sh"
grep -q -- '--array=0-3%4' "$work/split/slurm_003.sh"
[[ -e "$work/split/slurm/16+3.out" ]]
"$omnisim" merge "$work/split" --no-wall-clock > /dev/null
cmp "$work/local/sweep.csv" "$work/split/sweep.csv"
cmp "$work/local/summary.csv" "$work/split/summary.csv"
echo "20 jobs through sbatch --array: the same metrics and merged files as the local engine, also split into 3 arrays"
